# yaml-language-server: $schema=schema.json
# Complete shaking-force balancing of an in-line four-bar by two counterweights.
# Link data of Briot & Arakelian (2016), section 2.3.1 (links 1-3 only). The paper does
# not print the base length OC nor the input speed: we choose OC = 300 mm (a Grashof
# crank-rocker with these links) and 10 rev/s.
spec_version: 1
name: fourbar_force
description: In-line four-bar of Briot & Arakelian section 2.3.1, force-balanced by counterweights.
mechanism:
  kind: planar-linkage
  bodies:
    ground:
      points:
        O: [0, 0]
        C: [300 mm, 0]
    crank:            # link 1, l1 = OA
      mass: 1 kg
      com: [100 mm, 0]
      radius_of_gyration: 56 mm
      points:
        O: [0, 0]
        A: [200 mm, 0]
    coupler:          # link 2, l2 = AB
      mass: 1 kg
      com: [135 mm, 0]
      radius_of_gyration: 135 mm
      points:
        A: [0, 0]
        B: [270 mm, 0]
    rocker:           # link 3, l3 = CB
      mass: 1 kg
      com: [125 mm, 0]
      radius_of_gyration: 86 mm
      points:
        C: [0, 0]
        B: [250 mm, 0]
  joints:
    O: {type: revolute, connects: [ground.O, crank.O]}
    A: {type: revolute, connects: [crank.A, coupler.A]}
    B: {type: revolute, connects: [coupler.B, rocker.B]}
    C: {type: revolute, connects: [ground.C, rocker.C]}
  assembly:
    B: {left_of: [A, C]}    # the coupler-rocker joint above the line A -> C
  input:
    joint: O
    angle: 0 deg
    speed: 10 rev/s
balance:
  strategy: counterweights
  counterweights:
    crank: {radius: 100 mm}    # r_cw1 = -0.1 m in the paper: 100 mm from O, opposite A
    rocker: {radius: 250 mm}
verify:
  cycles: 1
  samples: 360
