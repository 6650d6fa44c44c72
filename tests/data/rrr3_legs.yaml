# A 3-RRR robot written with the legs shorthand (docs/spec.md, "Legs"); tests/data/rrr3_written_out.yaml
# is the same robot written out by hand.
spec_version: 1
name: rrr3_legs
description: A 3-RRR planar parallel robot written with one leg repeated about the base centre.
mechanism:
  kind: planar-linkage
  bodies:
    ground:
      points: {O: [0, 0]}
    platform:
      mass: 1 kg
      com: [0, 0]
      inertia: 0.01 kg m^2
      points: {P: [0, 0]}
  legs:
    repeat: {count: 3, about: [0, 0], angles: [-90 deg, 30 deg, 150 deg]}
    points:
      ground: {A: [350 mm, 0]}
      platform: {C: [100 mm, 0]}
    bodies:
      crank:
        mass: 0.5 kg
        com: [100 mm, 0]
        radius_of_gyration: 60 mm
        points: {A: [0, 0], B: [200 mm, 0]}
      distal:
        mass: 0.4 kg
        com: [100 mm, 0]
        radius_of_gyration: 60 mm
        points: {B: [0, 0], C: [200 mm, 0]}
    joints:
      A: {type: revolute, connects: [ground.A, crank.A]}
      B: {type: revolute, connects: [crank.B, distal.B]}
      C: {type: revolute, connects: [distal.C, platform.C]}
    overrides:
      2: {distal: {mass: 0.45 kg}}
  inputs:
    - {joint: A1, angle: 60 deg, speed: 1 rev/s}
    - {joint: A2, angle: 180 deg, speed: 1 rev/s}
    - {joint: A3, angle: 300 deg, speed: 1 rev/s}
balance:
  strategy: given
verify:
  cycles: 1
  samples: 36
