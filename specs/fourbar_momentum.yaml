# yaml-language-server: $schema=schema.json
# The four-bar of fourbar_counter_rotation.yaml (Briot & Arakelian 2016, section 2.3.1)
# balanced by strategy momentum: the same elements as that design (a counterweight on the
# crank and on the rocker, a disc on the frame geared to each link pivoted to ground,
# ratio -1) with their masses and inertias solved so that the linear and the angular
# momentum vanish in every state (shaking force and moment balanced for every motion).
spec_version: 1
name: fourbar_momentum
description: Four-bar of Briot & Arakelian 2.3.1 made reactionless by the momentum synthesis.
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
  strategy: momentum
  claims: [shaking_force, shaking_moment_any_motion]
  counterweights:
    crank: {at: [-100 mm, 0], mass: solve}
    rocker: {at: [-250 mm, 0], mass: solve}
  discs:
    disc_crank: {carrier: ground, at: O, drive: {joint: O, ratio: -1}, inertia: solve, mass: 1 kg}
    disc_rocker: {carrier: ground, at: C, drive: {joint: C, ratio: -1}, inertia: solve, mass: 1 kg}
verify:
  cycles: 1
  samples: 360
  tolerances: {moment_ratio: 1.0e-9}
