# The Scott-Russell block's slider-crank (crank 250 mm, masses of Briot & Arakelian
# section 3.2.4) with the guide offset a = 30 mm and a 300 mm rod (a != 0: no Scott-Russell
# geometry; the crank must still turn: rod > crank + a), balanced the conventional way:
# two counterweights and counter-rotations (strategy counter-rotations). Test data: the
# comparison with the Scott-Russell block (tests/test_scott_russell_block.py).
spec_version: 1
name: slider_crank_offset_conventional
description: Offset slider-crank balanced by counterweights and counter-rotating discs.
mechanism:
  kind: planar-linkage
  bodies:
    ground:
      points:
        O: [0, 0]
        G: [0, 30 mm]
    crank:
      mass: 1.09 kg
      com: [125 mm, 0]
      inertia: 0.00738 kg m^2
      points:
        O: [0, 0]
        A: [250 mm, 0]
    rod:
      mass: 1.1 kg
      com: [150 mm, 0]
      inertia: 0.01 kg m^2
      points:
        A: [0, 0]
        B: [300 mm, 0]
    slider:
      mass: 0.37 kg
      com: [0, 0]
      inertia: 0.00344 kg m^2
      points:
        B: [0, 0]
  joints:
    O: {type: revolute, connects: [ground.O, crank.O]}
    A: {type: revolute, connects: [crank.A, rod.A]}
    B: {type: revolute, connects: [rod.B, slider.B]}
    guide: {type: prismatic, connects: [ground.G, slider.B], axis: 0 deg}
  assembly:
    B: {along_guide: ahead}
  input:
    joint: O
    angle: 30 deg
    speed: 2 rev/s
balance:
  strategy: counter-rotations
  disc_mass: 0.1 kg
  counterweights:
    crank: {radius: 125 mm}
    rod: {radius: 300 mm}
verify:
  cycles: 1
  samples: 360
