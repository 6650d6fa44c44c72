# yaml-language-server: $schema=schema.json
# Complete shaking force AND shaking moment balancing of the in-line four-bar of
# Briot & Arakelian (2016), section 2.3.1, the conventional way: counterweights on the
# crank and the rocker, then counter-rotating discs geared to the links (the method the
# paper's Assur groups avoid). The same four-bar, base length and speed as
# fourbar_rrr.yaml (OC = 300 mm, 10 rev/s). No discs are given: the compiler places its
# default arrangement (a disc on the frame geared to each link pivoted to ground, ratio -1;
# the coupler needs none: k2^2 = r2 (l2 - r2), a physical pendulum) and solves the inertias.
# `compare` compiles the two Assur-group solutions of the paper (the balance sections of
# fourbar_rrr.yaml and fourbar_rrp.yaml) from the same four-bar, side by side.
spec_version: 1
name: fourbar_counter_rotation
description: Four-bar of Briot & Arakelian 2.3.1 balanced by counterweights and counter-rotations.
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
  strategy: counter-rotations
  counterweights:
    crank: {radius: 100 mm}     # as in fourbar_force.yaml
    rocker: {radius: 250 mm}
  disc_mass: 1 kg              # each disc; its radius of gyration follows from the solved inertia
  compare:
    rrr:
      strategy: assur-rrr
      group:
        attach_to: rocker
        alpha: 164 deg
        coupler: {name: link4, length: 800 mm, com: 400 mm, mass: 1.5 kg}   # l4, r4, m4
        rocker: {name: link5, length: 250 mm, com: 125 mm, mass: 1 kg}      # l5, r5, m5
      counterweights:
        crank: {radius: 100 mm}     # r_cw1 = -0.1 m: 100 mm from O, direction solved
        rocker: {radius: 250 mm}    # r_cw2 = 0.25 m, direction gamma solved
        link5: {radius: 125 mm}     # r_cw3 = -0.125 m
    rrp:
      strategy: assur-rrp
      group:
        attach_to: rocker
        alpha: {optimize: peak-input-torque}
        guide_angle: 0 deg
        link: {name: link4, length: 250 mm, com: 125 mm, mass: 0.35 kg}   # l4 = l3', r4, m4
        slider: {name: slider5, mass: 0.1 kg}                              # m5
      counterweights:
        crank: {radius: 100 mm}     # r_cw1 = -0.1 m
        rocker: {radius: 250 mm}    # r_cw2 = 0.25 m, direction gamma solved
        link4: {radius: 125 mm}     # r_cw3 = -0.125 m
verify:
  cycles: 1
  samples: 360
  tolerances: {moment_ratio: 1.0e-9}
