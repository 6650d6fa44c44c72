# yaml-language-server: $schema=schema.json
# A planar parallel robot with three prismatic legs (RPR), each leg made a Scott-Russell
# mechanism by the structural rule scott_russell_dyad (links sr_a and sr_b of 250 mm),
# made reactionless by four counterweights per leg, the inertia of each sr_b (the inertia
# condition) and one counter-rotation per leg, three in all, solved by strategy momentum:
# Briot & Arakelian 2016, sections 3.2.2-3.2.4 (docs/papers.md; the comparison with the
# printed values: docs/robots.md). With r4 = 0.5 (the printed m_cw4 = 0.75 kg implies it;
# the cylinder's centre of mass 12.5 mm from A_i, l3 = 25 mm) and the same trajectory as
# rpr3_idler.yaml (rotation 15 -> 45 deg: 0 deg is singular). The platform is three
# point masses m_p/3 at the C_i: I_p = m_p l_CP^2 (eq. 87).
spec_version: 1
name: rpr3_scott_russell
description: Planar parallel robot with Scott-Russell legs, counterweights and three counter-rotations.
mechanism:
  kind: planar-linkage
  bodies:
    ground:
      points: {O: [0 mm, 0 mm]}
    platform:
      mass: 1 kg
      com: [0 mm, 0 mm]
      inertia: 0.01 kg m^2
      points: {P: [0 mm, 0 mm]}
  legs:
    repeat: {count: 3, about: [0, 0], angles: [-90 deg, 30 deg, 150 deg]}
    points:                        # in the frame of the leg at 0 deg
      ground: {A: [350 mm, 0]}     # base radius 350 mm
      platform: {C: [100 mm, 0]}   # platform radius 100 mm
    bodies:
      cylinder:                    # link 4, frame at A_i, x along the leg towards C_i
        mass: 0.75 kg
        com: [12.5 mm, 0 mm]       # r4 l3 from A_i
        inertia: 0.00025 kg m^2
        points: {A: [0 mm, 0 mm]}
      rod:                         # link 3 (the piston), frame at C_i: r3 = 0
        mass: 0.37 kg
        com: [0 mm, 0 mm]
        inertia: 0.00344 kg m^2
        points: {C: [0 mm, 0 mm]}
    joints:
      A: {type: revolute, connects: [ground.A, cylinder.A]}
      slide: {type: prismatic, connects: [cylinder.A, rod.C], axis: 0 deg, range: [50 mm, 480 mm]}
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
    - scott_russell_dyad:
        legs: [slide1, slide2, slide3]
        length: 250 mm             # l_AB = l_BC
        elbow: left
        links:                     # link 1 and link 2; sr_b's inertia is solved
          - {name: sr_a, mass: 1.09 kg, com: 125 mm, inertia: 0.00738 kg m^2}
          - {name: sr_b, mass: 1.1 kg, com: 125 mm, inertia: 0 kg m^2}
  references:
    printed: briot-arakelian-2016/3.2.4   # the printed values, compared in the derivation (docs/robots.md)
  counterweights:
    cylinder1: {at: [-12.5 mm, 0 mm], mass: solve}   # r_cw4 l3 from A_i
    rod1: {at: [-12.5 mm, 0 mm], mass: solve}        # r_cw3 l3 from C_i
    sr_a1: {at: [-125 mm, 0 mm], mass: solve}        # r_cw1 = -0.5
    sr_b1: {at: [-250 mm, 0 mm], mass: solve}        # r_cw2 = -1
    cylinder2: {at: [-12.5 mm, 0 mm], mass: solve}
    rod2: {at: [-12.5 mm, 0 mm], mass: solve}
    sr_a2: {at: [-125 mm, 0 mm], mass: solve}
    sr_b2: {at: [-250 mm, 0 mm], mass: solve}
    cylinder3: {at: [-12.5 mm, 0 mm], mass: solve}
    rod3: {at: [-12.5 mm, 0 mm], mass: solve}
    sr_a3: {at: [-125 mm, 0 mm], mass: solve}
    sr_b3: {at: [-250 mm, 0 mm], mass: solve}
  inertias: {sr_b1: solve, sr_b2: solve, sr_b3: solve}
  discs:                                             # housings of 0.1 kg each
    cr1: {carrier: ground, at: A1, drive: {joint: A1, ratio: -1}, inertia: solve, mass: 0.1 kg}
    cr2: {carrier: ground, at: A2, drive: {joint: A2, ratio: -1}, inertia: solve, mass: 0.1 kg}
    cr3: {carrier: ground, at: A3, drive: {joint: A3, ratio: -1}, inertia: solve, mass: 0.1 kg}
verify:
  random_states:       # 64 draws, each leg moved by up to 8 % of its travel (8 to 12.5 mm)
    draws: 64
    spread: 0.08
    seed: 1
