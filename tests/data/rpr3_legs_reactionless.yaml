# yaml-language-server: $schema=../../specs/schema.json
# specs/rpr3_idler.yaml (Briot & Arakelian 2016, section 3.1.2) in the linkage format:
# one leg repeated at -90, 30 and 150 deg (the legs shorthand), the idler dyad E-F-P as a
# structural rule, the platform driven along the trajectory, and the momentum synthesis of
# the eight counterweights and six counter-rotations of the robot spec for the reactionless
# claims. Solved values as design.json of generated/rpr3_idler (m_cw = 0.75, 0.37, 22.42,
# 7.11 kg; I_cr = 0.00509, 0.02656, 0.184932, 0.747059 kg m^2).
spec_version: 1
name: rpr3_legs_reactionless
description: The reactionless 3-RPR with an idler loop, in the linkage format (legs shorthand, idler dyad rule, momentum synthesis).
mechanism:
  kind: planar-linkage
  bodies:
    ground:
      points: {E: [0 mm, 0 mm]}
    platform:
      mass: 1 kg
      com: [0 mm, 0 mm]
      inertia: 0.00436 kg m^2
      points: {P: [0 mm, 0 mm]}
  legs:
    repeat: {count: 3, about: [0, 0], angles: [-90 deg, 30 deg, 150 deg]}
    points:
      ground: {A: [350 mm, 0]}
      platform: {C: [100 mm, 0]}
    bodies:
      cylinder: {mass: 0.75 kg, com: [25 mm, 0 mm], inertia: 0.00344 kg m^2, points: {A: [0, 0]}}
      rod: {mass: 0.37 kg, com: [-25 mm, 0 mm], inertia: 0.00025 kg m^2, points: {C: [0, 0]}}
    joints:
      A: {type: revolute, connects: [ground.A, cylinder.A]}
      slide: {type: prismatic, connects: [cylinder.A, rod.C], axis: 0 deg, range: [50 mm, 500 mm]}
      C: {type: revolute, connects: [rod.C, platform.C]}
    assembly:
      slide: {along_guide: ahead}
  drive:
    actuated: [slide1, slide2, slide3]
    output: platform
    point: P
    samples: 101
    waypoints:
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
  counterweights:
    cylinder1: {at: [-25 mm, 0], mass: solve}
    cylinder2: {at: [-25 mm, 0], mass: solve}
    cylinder3: {at: [-25 mm, 0], mass: solve}
    rod1: {at: [25 mm, 0], mass: solve}
    rod2: {at: [25 mm, 0], mass: solve}
    rod3: {at: [25 mm, 0], mass: solve}
    link5: {at: [-75 mm, 0], mass: solve}
    link6: {at: [-79.05 mm, 0], mass: solve}
  discs:
    cr_A1: {carrier: ground, at: A1, drive: {joint: A1, ratio: -1}, inertia: solve, mass: 0.1 kg}
    cr_A2: {carrier: ground, at: A2, drive: {joint: A2, ratio: -1}, inertia: solve, mass: 0.1 kg}
    cr_A3: {carrier: ground, at: A3, drive: {joint: A3, ratio: -1}, inertia: solve, mass: 0.1 kg}
    cr_P: {carrier: link6, at: link6_platform, drive: {joint: link6_platform, ratio: -1}, inertia: solve, mass: 0.1 kg}
    cr_F: {carrier: link5, at: link5_link6, drive: {joint: link5_link6, ratio: -1}, inertia: solve, mass: 0.1 kg}
    cr_E: {carrier: ground, at: E, drive: {joint: link5_E, ratio: -1}, inertia: solve, mass: 0.1 kg}
