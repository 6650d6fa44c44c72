# yaml-language-server: $schema=../../specs/schema.json
# specs/rpr3_scott_russell.yaml (Briot & Arakelian 2016, section 3.2.4) in the linkage
# format: one prismatic leg repeated at -90, 30 and 150 deg (the legs shorthand), the
# Scott-Russell links A-B-C added on each leg by the structural rule scott_russell_dyad,
# and the momentum synthesis of the robot spec's counterweights, the inertia of each leg's
# link 2 (the inertia condition, eq. 79) and one counter-rotation per leg, for the
# reactionless claims. Solved values as design.json of generated/rpr3_scott_russell.
spec_version: 1
name: rpr3_sr_legs_reactionless
description: The reactionless 3-RPR with Scott-Russell legs, in the linkage format (legs shorthand, Scott-Russell dyad rule, momentum synthesis).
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
    points:
      ground: {A: [350 mm, 0]}
      platform: {C: [100 mm, 0]}
    bodies:
      cylinder: {mass: 0.75 kg, com: [12.5 mm, 0 mm], inertia: 0.00025 kg m^2, points: {A: [0, 0]}}
      rod: {mass: 0.37 kg, com: [0 mm, 0 mm], inertia: 0.00344 kg m^2, points: {C: [0, 0]}}
    joints:
      A: {type: revolute, connects: [ground.A, cylinder.A]}
      slide: {type: prismatic, connects: [cylinder.A, rod.C], axis: 0 deg, range: [50 mm, 480 mm]}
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
    - scott_russell_dyad:
        legs: [slide1, slide2, slide3]
        length: 250 mm
        elbow: left
        links:
          - {name: sr_crank, mass: 1.09 kg, com: 125 mm, inertia: 0.00738 kg m^2}
          - {name: sr_rod, mass: 1.1 kg, com: 125 mm, inertia: 0 kg m^2}
  counterweights:
    cylinder1: {at: [-12.5 mm, 0], mass: solve}
    cylinder2: {at: [-12.5 mm, 0], mass: solve}
    cylinder3: {at: [-12.5 mm, 0], mass: solve}
    rod1: {at: [-12.5 mm, 0], mass: solve}
    rod2: {at: [-12.5 mm, 0], mass: solve}
    rod3: {at: [-12.5 mm, 0], mass: solve}
    sr_crank1: {at: [-125 mm, 0], mass: solve}
    sr_crank2: {at: [-125 mm, 0], mass: solve}
    sr_crank3: {at: [-125 mm, 0], mass: solve}
    sr_rod1: {at: [-250 mm, 0], mass: solve}
    sr_rod2: {at: [-250 mm, 0], mass: solve}
    sr_rod3: {at: [-250 mm, 0], mass: solve}
  inertias: {sr_rod1: solve, sr_rod2: solve, sr_rod3: solve}
  discs:
    cr1: {carrier: ground, at: A1, drive: {joint: A1, ratio: -1}, inertia: solve, mass: 0.1 kg}
    cr2: {carrier: ground, at: A2, drive: {joint: A2, ratio: -1}, inertia: solve, mass: 0.1 kg}
    cr3: {carrier: ground, at: A3, drive: {joint: A3, ratio: -1}, inertia: solve, mass: 0.1 kg}
