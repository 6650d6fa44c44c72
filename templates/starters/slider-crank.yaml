__SCHEMA__# A starter spec written by `balance new slider-crank NAME`: it compiles and verifies as written.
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
# Complete shaking-force balancing of an in-line slider-crank by two counterweights
# (Briot & Arakelian 2016, eqs. 72-75): one on the crank, one on the connecting rod.
spec_version: 1
name: __NAME__
description: In-line slider-crank force-balanced by counterweights on crank and connecting rod.
mechanism:
  kind: planar-linkage
  bodies:
    ground:
      points:
        O: [0, 0]
        G: [0, 0]       # a point of the slider guide
    crank:
      mass: 0.8 kg
      com: [40 mm, 0]
      radius_of_gyration: 35 mm
      points:
        O: [0, 0]
        A: [100 mm, 0]
    rod:
      mass: 0.6 kg
      com: [120 mm, 0]
      radius_of_gyration: 100 mm
      points:
        A: [0, 0]
        B: [350 mm, 0]
    slider:
      mass: 0.5 kg
      com: [0, 0]
      inertia: 0.0004 kg m^2
      points:
        B: [0, 0]
  joints:
    O: {type: revolute, connects: [ground.O, crank.O]}
    A: {type: revolute, connects: [crank.A, rod.A]}
    B: {type: revolute, connects: [rod.B, slider.B]}
    guide: {type: prismatic, connects: [ground.G, slider.B], axis: 0 deg}
  assembly:
    B: {along_guide: ahead}  # the slider on the +x side of the crank pin
  input:
    joint: O
    angle: 30 deg
    speed: 20 rev/s
balance:
  strategy: counterweights
  counterweights:
    crank: {radius: 80 mm}
    rod: {radius: 100 mm}
verify:
  cycles: 1
  samples: 360
