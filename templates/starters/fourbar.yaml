__SCHEMA__# A starter spec written by `balance new fourbar NAME`: it compiles and verifies as written.
# Edit it into your design, then:
#   balance check NAME.yaml      # located errors, nothing written
#   balance compile NAME.yaml    # models, plant.py, derivation, design.json
#   balance verify NAME.yaml     # Drake: is the shaking force gone?
# Write every value with a dimension with its unit (250 mm, 1 kg, 10 rev/s): a bare number
# is read in SI (m, kg, rad, s) with a warning; 0 may stay bare. The spec format:
# docs/spec.md of balance-compiler.
#
# Sections: mechanism.bodies (each body's points in its own frame, mass, centre of mass,
# radius of gyration about it), mechanism.joints (which points coincide), mechanism.assembly
# (which of the two closures of each loop), mechanism.input (the driven joint), balance (the
# strategy and what it may add), verify (how densely Drake samples one cycle).
#
# Complete shaking-force balancing of an in-line four-bar by two counterweights.
# Link data of Briot & Arakelian (2016), section 2.3.1 (links 1-3 only). The paper does
# not print the base length OC nor the input speed: we choose OC = 300 mm (a Grashof
# crank-rocker with these links) and 10 rev/s.
spec_version: 1
name: __NAME__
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
