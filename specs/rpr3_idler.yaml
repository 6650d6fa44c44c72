# yaml-language-server: $schema=schema.json
# A planar parallel robot with three prismatic legs (RPR), made reactionless by an RRR
# idler loop E-F-P (the structural rule idler_dyad), eight counterweights and six
# counter-rotations (discs geared to their joints with ratio -1), all solved by strategy
# momentum: Briot & Arakelian 2016, section 3.1.2 (docs/papers.md; the comparison with the
# printed values: docs/robots.md). Two choices the printed numbers force: r1 = 0.5 (the
# printed m_cw1 = 0.75 kg implies it; the cylinder's centre of mass 25 mm from A_i) and
# the rod's counterweight beyond C_i (25 mm; the printed r_cw2 = -0.5 needs a negative
# mass); the rotation runs 15 -> 45 deg because at 0 deg the legs of this robot are
# singular (similar base and platform triangles with parallel sides). Each leg's
# counterweights are unknowns of their own; the solution gives the three legs the same
# values.
spec_version: 1
name: rpr3_idler
description: Planar parallel robot with prismatic legs and an idler loop, counterweights and six counter-rotations.
mechanism:
  kind: planar-linkage
  bodies:
    ground:
      points: {E: [0 mm, 0 mm]}    # the idler's pivot E = O
    platform:
      mass: 1 kg
      com: [0 mm, 0 mm]
      inertia: 0.00436 kg m^2
      points: {P: [0 mm, 0 mm]}
  legs:
    repeat: {count: 3, about: [0, 0], angles: [-90 deg, 30 deg, 150 deg]}
    points:                        # in the frame of the leg at 0 deg
      ground: {A: [350 mm, 0]}     # base radius 350 mm
      platform: {C: [100 mm, 0]}   # platform radius 100 mm
    bodies:
      cylinder:                    # frame at A_i, x along the leg towards C_i
        mass: 0.75 kg
        com: [25 mm, 0 mm]         # r1 l from A_i
        inertia: 0.00344 kg m^2
        points: {A: [0 mm, 0 mm]}
      rod:                         # frame at C_i, x along the leg (away from A_i)
        mass: 0.37 kg
        com: [-25 mm, 0 mm]        # (r2 - 1) l from C_i
        inertia: 0.00025 kg m^2
        points: {C: [0 mm, 0 mm]}
    joints:
      A: {type: revolute, connects: [ground.A, cylinder.A]}
      slide: {type: prismatic, connects: [cylinder.A, rod.C], axis: 0 deg, range: [50 mm, 500 mm]}
      C: {type: revolute, connects: [rod.C, platform.C]}
    assembly:
      slide: {along_guide: ahead}  # each rod's pin C_i ahead of A_i along its leg
  drive:
    actuated: [slide1, slide2, slide3]
    output: platform
    point: P
    samples: 101
    waypoints:                     # the fifth-order law between them
      - {t: 0 s, x: 50 mm, y: 0 mm, phi: 15 deg}
      - {t: 0.25 s, x: 200 mm, y: 0 mm, phi: 45 deg}
balance:
  strategy: momentum
  claims: [shaking_force, shaking_moment_any_motion]
  rules:
    - idler_dyad:
        pivot: E
        to: platform.P
        elbow: right
        links:
          - {name: link5, length: 150 mm, mass: 0.42 kg, com: 75 mm, inertia: 0.00122 kg m^2}
          - {name: link6, length: 158.1 mm, mass: 0.47 kg, com: 79.05 mm, inertia: 0.00146 kg m^2}
  references:
    printed: briot-arakelian-2016/3.1.2   # the printed values, compared in the derivation (docs/robots.md)
  counterweights:
    cylinder1: {at: [-25 mm, 0 mm], mass: solve}   # r_cw1 l from A_i
    cylinder2: {at: [-25 mm, 0 mm], mass: solve}
    cylinder3: {at: [-25 mm, 0 mm], mass: solve}
    rod1: {at: [25 mm, 0 mm], mass: solve}         # beyond C_i
    rod2: {at: [25 mm, 0 mm], mass: solve}
    rod3: {at: [25 mm, 0 mm], mass: solve}
    link5: {at: [-75 mm, 0 mm], mass: solve}       # r_cw5 = -0.5
    link6: {at: [-79.05 mm, 0 mm], mass: solve}    # r_cw6 = -0.5
  discs:                                           # housings of 0.1 kg each
    cr1_1: {carrier: ground, at: A1, drive: {joint: A1, ratio: -1}, inertia: solve, mass: 0.1 kg}
    cr1_2: {carrier: ground, at: A2, drive: {joint: A2, ratio: -1}, inertia: solve, mass: 0.1 kg}
    cr1_3: {carrier: ground, at: A3, drive: {joint: A3, ratio: -1}, inertia: solve, mass: 0.1 kg}
    cr2: {carrier: link6, at: link6_platform, drive: {joint: link6_platform, ratio: -1}, inertia: solve, mass: 0.1 kg}
    cr3: {carrier: link5, at: link5_link6, drive: {joint: link5_link6, ratio: -1}, inertia: solve, mass: 0.1 kg}
    cr4: {carrier: ground, at: E, drive: {joint: link5_E, ratio: -1}, inertia: solve, mass: 0.1 kg}
verify:
  random_states:       # 64 draws, each leg moved by up to 8 % of its travel (8 to 12.5 mm)
    draws: 64
    spread: 0.08
    seed: 1
