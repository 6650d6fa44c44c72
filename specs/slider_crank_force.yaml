# yaml-language-server: $schema=schema.json
# Complete shaking-force balancing of an in-line slider-crank by two counterweights
# (Briot & Arakelian 2016, eqs. 72-75): one on the crank, one on the connecting rod.
spec_version: 1
name: slider_crank_force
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
