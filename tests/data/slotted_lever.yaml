spec_version: 1
name: lever
mechanism:
  kind: planar-linkage
  bodies:
    ground:
      points: {O: [0, 0], C: [250 mm, 0]}
    crank:
      mass: 0.8 kg
      com: [40 mm, 0]
      radius_of_gyration: 35 mm
      points: {O: [0, 0], A: [100 mm, 0]}
    sleeve:
      mass: 0.4 kg
      com: [0, 0]
      radius_of_gyration: 30 mm
      points: {A: [0, 0], S: [0, 0]}
    lever:
      mass: 0.9 kg
      com: [150 mm, 0]
      radius_of_gyration: 110 mm
      points: {C: [0, 0], G: [0, 0]}
  joints:
    O: {type: revolute, connects: [ground.O, crank.O]}
    A: {type: revolute, connects: [crank.A, sleeve.A]}
    slide: {type: prismatic, connects: [lever.G, sleeve.S], axis: 0 deg}
    C: {type: revolute, connects: [ground.C, lever.C]}
  assembly:
    slide: {along_guide: ahead}
  input: {joint: O, speed: 5 rev/s}
balance:
  strategy: counterweights
  counterweights:
    crank: {radius: 50 mm}
    lever: {radius: 50 mm}
