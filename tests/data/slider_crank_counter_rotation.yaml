# A general slider-crank (guide offset a = 30 mm from the crank pivot) balanced completely,
# force and moment, the conventional way (Briot & Arakelian 2016, section 3.2.1: two
# counterweights and two pairs of counter-rotations). Test data, not a shipped spec.
spec_version: 1
name: slider_crank_counter_rotation
description: Offset slider-crank balanced by counterweights and counter-rotating discs.
mechanism:
  kind: planar-linkage
  bodies:
    ground:
      points:
        O: [0, 0]
        G: [0, 30 mm]   # a point of the slider guide: offset a = 30 mm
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
  strategy: counter-rotations
  disc_mass: 0.5 kg
  counterweights:
    crank: {radius: 80 mm}
    rod: {radius: 100 mm}
verify:
  cycles: 1
  samples: 360
  tolerances: {moment_ratio: 1.0e-9}
