# yaml-language-server: $schema=../../specs/schema.json
# specs/slider_crank_force.yaml with a Scott-Russell dyad added on its guide by the
# structural rule scott_russell_dyad (docs/spec.md, "Structural rules").
spec_version: 1
name: slider_crank_scott_russell
description: In-line slider-crank with Scott-Russell links added on its slider guide (a structural rule).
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
    sr_crank: {radius: 100 mm}
  rules:
    - scott_russell_dyad:
        legs: [guide]
        length: 250 mm
        elbow: left
        links:
          - {name: sr_crank, mass: 0.4 kg, com: 125 mm, radius_of_gyration: 72 mm}
          - {name: sr_rod, mass: 0.4 kg, com: 125 mm, radius_of_gyration: 72 mm}
verify:
  cycles: 1
  samples: 360
