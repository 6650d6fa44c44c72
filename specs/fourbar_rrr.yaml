# yaml-language-server: $schema=schema.json
# Complete shaking force AND shaking moment balancing of the in-line four-bar of
# Briot & Arakelian (2016), section 2.3.1, by an added RRR Assur group (section 2.1),
# without counter-rotations. The paper prints neither the base length OC nor the input
# speed: we choose OC = 300 mm and 10 rev/s (the same four-bar as fourbar_force.yaml).
# alpha = 164 deg is the paper's optimum; `balance sweep specs/fourbar_rrr.yaml alpha`
# shows our own optimum for this base length.
spec_version: 1
name: fourbar_rrr
description: Four-bar of Briot & Arakelian 2.3.1 balanced by an added RRR Assur group.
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
  strategy: assur-rrr
  group:
    attach_to: rocker
    alpha: 164 deg
    coupler: {name: link4, length: 800 mm, com: 400 mm, mass: 1.5 kg}   # l4, r4, m4
    rocker: {name: link5, length: 250 mm, com: 125 mm, mass: 1 kg}      # l5, r5, m5
  counterweights:
    crank: {radius: 100 mm}     # r_cw1 = -0.1 m: 100 mm from O, direction solved
    rocker: {radius: 250 mm}    # r_cw2 = 0.25 m, direction gamma solved
    link5: {radius: 125 mm}     # r_cw3 = -0.125 m
  references:                   # printed in section 2.3.1
    counterweights: {crank: 2 kg, link5: 2.5 kg}
    alpha_optimum: 164 deg        # Fig. 7: lowest peak input torque (1010 N m)
    peak_torque_ratio: 2.1188     # Fig. 7: 2140 N m at alpha = 0 over 1010 N m
verify:
  cycles: 1
  samples: 360
  tolerances: {moment_ratio: 1.0e-9}
