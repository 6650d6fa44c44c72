# tests/data/rrr3_legs.yaml written out leg by leg by hand (base points at 350 mm,
# platform points at 100 mm, at -90, 30 and 150 deg; the distal link of leg 2 heavier).
spec_version: 1
name: rrr3_legs
description: A 3-RRR planar parallel robot written with one leg repeated about the base centre.
mechanism:
  kind: planar-linkage
  bodies:
    ground:
      points:
        O: [0, 0]
        A1: [0, -350 mm]
        A2: [0.3031088913245535 m, 175 mm]
        A3: [-0.3031088913245535 m, 175 mm]
    platform:
      mass: 1 kg
      com: [0, 0]
      inertia: 0.01 kg m^2
      points:
        P: [0, 0]
        C1: [0, -100 mm]
        C2: [0.08660254037844387 m, 50 mm]
        C3: [-0.08660254037844387 m, 50 mm]
    crank1: {mass: 0.5 kg, com: [100 mm, 0], radius_of_gyration: 60 mm, points: {A: [0, 0], B: [200 mm, 0]}}
    distal1: {mass: 0.4 kg, com: [100 mm, 0], radius_of_gyration: 60 mm, points: {B: [0, 0], C: [200 mm, 0]}}
    crank2: {mass: 0.5 kg, com: [100 mm, 0], radius_of_gyration: 60 mm, points: {A: [0, 0], B: [200 mm, 0]}}
    distal2: {mass: 0.45 kg, com: [100 mm, 0], radius_of_gyration: 60 mm, points: {B: [0, 0], C: [200 mm, 0]}}
    crank3: {mass: 0.5 kg, com: [100 mm, 0], radius_of_gyration: 60 mm, points: {A: [0, 0], B: [200 mm, 0]}}
    distal3: {mass: 0.4 kg, com: [100 mm, 0], radius_of_gyration: 60 mm, points: {B: [0, 0], C: [200 mm, 0]}}
  joints:
    A1: {type: revolute, connects: [ground.A1, crank1.A]}
    B1: {type: revolute, connects: [crank1.B, distal1.B]}
    C1: {type: revolute, connects: [distal1.C, platform.C1]}
    A2: {type: revolute, connects: [ground.A2, crank2.A]}
    B2: {type: revolute, connects: [crank2.B, distal2.B]}
    C2: {type: revolute, connects: [distal2.C, platform.C2]}
    A3: {type: revolute, connects: [ground.A3, crank3.A]}
    B3: {type: revolute, connects: [crank3.B, distal3.B]}
    C3: {type: revolute, connects: [distal3.C, platform.C3]}
  inputs:
    - {joint: A1, angle: 60 deg, speed: 1 rev/s}
    - {joint: A2, angle: 180 deg, speed: 1 rev/s}
    - {joint: A3, angle: 300 deg, speed: 1 rev/s}
balance:
  strategy: given
verify:
  cycles: 1
  samples: 36
