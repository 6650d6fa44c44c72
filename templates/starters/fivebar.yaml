__SCHEMA__# A starter spec written by `balance new fivebar NAME`: it compiles and verifies as written.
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
# Complete shaking-force balancing of a planar five-bar driven by two cranks at different
# speeds (2 rev/s and 3 rev/s: the motion repeats every second), by counterweights on the
# two cranks and the two couplers (method of linearly independent vectors, one loop).
# A force-balanced mechanism keeps its centre of mass still for every motion: verify also
# checks the linear momentum at random configurations and input velocities.
spec_version: 1
name: __NAME__
description: Planar five-bar driven by two cranks (2 and 3 rev/s), force-balanced by counterweights.
mechanism:
  kind: planar-linkage
  bodies:
    ground:
      points:
        O1: [0, 0]
        O2: [200 mm, 0]
    crank1:           # O1-A1
      mass: 0.5 kg
      com: [25 mm, 0]
      radius_of_gyration: 25 mm
      points:
        O1: [0, 0]
        A1: [60 mm, 0]
    crank2:           # O2-A2
      mass: 0.4 kg
      com: [20 mm, 0]
      radius_of_gyration: 20 mm
      points:
        O2: [0, 0]
        A2: [50 mm, 0]
    link1:            # A1-P
      mass: 0.7 kg
      com: [100 mm, 0]
      radius_of_gyration: 60 mm
      points:
        A1: [0, 0]
        P: [200 mm, 0]
    link2:            # A2-P
      mass: 0.6 kg
      com: [90 mm, 0]
      radius_of_gyration: 55 mm
      points:
        A2: [0, 0]
        P: [190 mm, 0]
  joints:
    O1: {type: revolute, connects: [ground.O1, crank1.O1]}
    O2: {type: revolute, connects: [ground.O2, crank2.O2]}
    A1: {type: revolute, connects: [crank1.A1, link1.A1]}
    A2: {type: revolute, connects: [crank2.A2, link2.A2]}
    P: {type: revolute, connects: [link1.P, link2.P]}
  assembly:
    P: {left_of: [A2, A1]}    # the output joint P above the cranks
  inputs:
    - {joint: O1, angle: 0 deg, speed: 2 rev/s}
    - {joint: O2, angle: 60 deg, speed: 3 rev/s}
balance:
  strategy: counterweights
  counterweights:
    crank1: {radius: 50 mm}
    crank2: {radius: 50 mm}
    link1: {radius: 60 mm}
verify:
  cycles: 1
  samples: 720
