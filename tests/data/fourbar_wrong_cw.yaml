# A deliberately wrong design: balance verify must fail on it (exit 1).
# Link data of Briot & Arakelian (2016), section 2.3.1 (links 1-3 only). The paper does
# not print the base length OC nor the input speed: we choose OC = 300 mm (a Grashof
# crank-rocker with these links) and 10 rev/s.
spec_version: 1
name: fourbar_wrong_cw
description: The four-bar of fourbar_force with a crank counterweight 10 percent too heavy.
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
  strategy: given
  counterweights:
    crank: {position: [-100 mm, 0], mass: 2.2 kg}   # the synthesis gives 2 kg
    rocker: {position: [-250 mm, 0], mass: 1 kg}
verify:
  cycles: 1
  samples: 360
