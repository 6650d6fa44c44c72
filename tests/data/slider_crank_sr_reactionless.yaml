# yaml-language-server: $schema=../../specs/schema.json
# specs/slider_crank_force.yaml with a Scott-Russell dyad added on its guide by the
# structural rule scott_russell_dyad (docs/spec.md, "Structural rules"), made reactionless
# (L = H = 0 for every motion) by the momentum synthesis: three counterweights and three
# discs, one of them geared to the joint the rule adds at G. A disc geared to the dyad's
# middle joint as well would not be determined: the Scott-Russell links turn at opposite
# rates relative to the guide, so that disc's rate (3 beta') is a multiple of the one at G
# (-beta') and they change the momentum alike.
spec_version: 1
name: slider_crank_sr_reactionless
description: Slider-crank with Scott-Russell links on its guide, reactionless by the momentum synthesis.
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
  strategy: momentum
  claims: [shaking_force, shaking_moment_any_motion]
  rules:
    - scott_russell_dyad:
        legs: [guide]
        length: 250 mm
        elbow: left
        links:
          - {name: sr_crank, mass: 0.4 kg, com: 125 mm, radius_of_gyration: 72 mm}
          - {name: sr_rod, mass: 0.4 kg, com: 125 mm, radius_of_gyration: 72 mm}
  counterweights:
    crank: {at: [-80 mm, 0], mass: solve}
    rod: {at: [-100 mm, 0], mass: solve}
    sr_crank: {at: [-100 mm, 0], mass: solve}
  discs:
    d_crank: {carrier: ground, at: O, drive: {joint: O, ratio: -1}, inertia: solve, mass: 0.1 kg}
    d_rod: {carrier: crank, at: A, drive: {joint: A, ratio: -1}, inertia: solve, mass: 0.1 kg}
    d_g: {carrier: ground, at: G, drive: {joint: sr_crank_G, ratio: -1}, inertia: solve, mass: 0.1 kg}
verify:
  cycles: 1
  samples: 360
