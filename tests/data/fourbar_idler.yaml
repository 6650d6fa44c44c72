# yaml-language-server: $schema=../../specs/schema.json
# specs/fourbar_force.yaml with an idler dyad from the ground point E to the coupler's
# point M (structural rule idler_dyad, docs/spec.md), force-balanced by counterweights.
spec_version: 1
name: fourbar_idler
description: In-line four-bar with an idler dyad from ground to its coupler, force-balanced by counterweights.
mechanism:
  kind: planar-linkage
  bodies:
    ground:
      points:
        O: [0, 0]
        C: [300 mm, 0]
        E: [150 mm, -150 mm]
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
        M: [135 mm, 0]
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
    i1: {radius: 100 mm}
  rules:
    - idler_dyad:
        pivot: E
        to: coupler.M
        elbow: right
        links:
          - {name: i1, length: 200 mm, mass: 0.3 kg, com: 100 mm, radius_of_gyration: 58 mm}
          - {name: i2, length: 250 mm, mass: 0.3 kg, com: 125 mm, radius_of_gyration: 72 mm}
verify:
  cycles: 1
  samples: 360
