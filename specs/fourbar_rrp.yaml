# yaml-language-server: $schema=schema.json
# Complete shaking force AND shaking moment balancing of the in-line four-bar of
# Briot & Arakelian (2016), section 2.3.2, by an added RRP Assur group forming a
# Scott-Russell mechanism with the rocker (section 2.2). Base length OC = 300 mm and
# 10 rev/s as in fourbar_rrr.yaml (not printed in the paper). The slider guide runs
# through C along O->C (guide_angle 0 deg): with it the admissible alpha comes out as
# 27.1-100.3 or 207.1-280.3 deg before the singularity margin, the paper's "25-100 or
# 205-280 deg"; reading the paper's "alpha = -90 deg" as the guide's direction
# (docs/papers.md) gives 117-190 or 297-10 deg. alpha is optimised for the lowest peak
# input torque (the paper: 205 deg, at the band's edge; here the band's edge keeps the
# default 10 deg singularity margin, so the optimum is 217.13 deg).
spec_version: 1
name: fourbar_rrp
description: Four-bar of Briot & Arakelian 2.3.2 balanced by an added RRP (Scott-Russell) group.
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
  references:                   # printed in section 2.3.2
    counterweights: {crank: 2 kg, link4: 0.55 kg}
    alpha_optimum: 205 deg        # Fig. 9: lowest peak input torque (1380 N m)
    peak_torque_ratio: 1.6667     # Fig. 9: 2300 N m at 25 deg over 1380 N m
verify:
  cycles: 1
  samples: 360
  tolerances: {moment_ratio: 1.0e-9}
