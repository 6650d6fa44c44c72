# Two four-bars on one ground written as one leg repeated at 0 and 180 deg (the legs
# shorthand, docs/spec.md); leg 2 has a heavier coupler. Compiles (strategy given).
spec_version: 1
name: twin_fourbars
description: Two four-bars on one ground, written as one leg repeated at 0 and 180 deg.
mechanism:
  kind: planar-linkage
  bodies:
    ground: {points: {Z: [0, 0]}}
  legs:
    repeat: {step: 180 deg, count: 2}
    points:
      ground: {O: [50 mm, 0], C: [350 mm, 0]}
    bodies:
      crank: {mass: 1 kg, com: [50 mm, 0], radius_of_gyration: 30 mm, points: {O: [0, 0], A: [100 mm, 0]}}
      coupler: {mass: 1 kg, com: [150 mm, 0], radius_of_gyration: 90 mm, points: {A: [0, 0], B: [300 mm, 0]}}
      rocker: {mass: 1 kg, com: [125 mm, 0], radius_of_gyration: 80 mm, points: {C: [0, 0], B: [250 mm, 0]}}
    joints:
      O: {type: revolute, connects: [ground.O, crank.O]}
      A: {type: revolute, connects: [crank.A, coupler.A]}
      B: {type: revolute, connects: [coupler.B, rocker.B]}
      C: {type: revolute, connects: [ground.C, rocker.C]}
    assembly:
      B: {left_of: [A, C]}
    overrides:
      2: {coupler: {mass: 1.2 kg}}
  inputs:
    - {joint: O1, angle: 0 deg, speed: 2 rev/s}
    - {joint: O2, angle: 0 deg, speed: 3 rev/s}
balance:
  strategy: given
