# yaml-language-server: $schema=schema.json
# The shipped RRR-balanced four-bar (fourbar_rrr.yaml) under a servo law: the crank speed
# varies by +-20 % within a turn (speed ratio 1 + 0.2 cos x, x the crank angle travelled).
# Balanced by its added RRR group it keeps H = c * crank speed (c = 0.0531 kg m^2), so the
# frame would receive c * crank acceleration; `any_motion` adds one disc on the ground,
# geared to the crank at ratio -1, whose inertia I = c cancels it: H = 0 for any motion.
# tests/data/fourbar_rrr_servo_no_disc.yaml is the same without the disc (verify exits 1).
spec_version: 1
name: fourbar_rrr_servo
description: The RRR-balanced four-bar under a +-20 % servo law, reactionless for any motion.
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
    law:
      servo:
        harmonics:
          - {order: 1, amplitude: 0.2}
balance:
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
  any_motion:
    disc: {ratio: -1}           # on the ground at O, geared to the crank; inertia solved
verify:
  cycles: 1
  samples: 360
  tolerances: {moment_ratio: 1.0e-9}
