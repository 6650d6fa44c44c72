# yaml-language-server: $schema=../../specs/schema.json
# The robot of specs/rpr3_scott_russell.yaml (Briot & Arakelian 2016, section 3.2.4)
# written as bodies and joints: each prismatic leg made a Scott-Russell mechanism by the
# structural rule scott_russell_dyad, its four counterweights, the inertia of its link 2
# (the inertia condition) and one disc on the base geared to its pivot solved by strategy
# momentum for shaking_force and shaking_moment_any_motion, one unknown per leg.
spec_version: 1
name: rpr3_sr_momentum
description: 3-RPR robot with Scott-Russell legs made reactionless by the momentum synthesis.
mechanism:
  kind: planar-linkage
  bodies:
    ground:
      points:
        A1: [0 mm, -350 mm]
        A2: [303.10889132455354 mm, 175 mm]
        A3: [-303.10889132455354 mm, 175 mm]
    platform:
      mass: 1 kg
      com: [0 mm, 0 mm]
      inertia: 0.01 kg m^2
      points:
        P: [0 mm, 0 mm]
        C1: [0 mm, -100 mm]
        C2: [86.60254037844388 mm, 50 mm]
        C3: [-86.60254037844388 mm, 50 mm]
    cylinder1: &cylinder       # frame at A_i, x along the leg towards C_i
      mass: 0.75 kg
      com: [12.5 mm, 0 mm]
      inertia: 0.00025 kg m^2
      points: {A: [0 mm, 0 mm]}
    rod1: &rod                 # frame at C_i, x along the leg (away from A_i)
      mass: 0.37 kg
      com: [0 mm, 0 mm]
      inertia: 0.00344 kg m^2
      points: {C: [0 mm, 0 mm]}
    cylinder2: *cylinder
    rod2: *rod
    cylinder3: *cylinder
    rod3: *rod
  joints:
    A1: {type: revolute, connects: [ground.A1, cylinder1.A]}
    slide1: {type: prismatic, connects: [cylinder1.A, rod1.C], axis: 0 deg, range: [50 mm, 480 mm]}
    C1: {type: revolute, connects: [rod1.C, platform.C1]}
    A2: {type: revolute, connects: [ground.A2, cylinder2.A]}
    slide2: {type: prismatic, connects: [cylinder2.A, rod2.C], axis: 0 deg, range: [50 mm, 480 mm]}
    C2: {type: revolute, connects: [rod2.C, platform.C2]}
    A3: {type: revolute, connects: [ground.A3, cylinder3.A]}
    slide3: {type: prismatic, connects: [cylinder3.A, rod3.C], axis: 0 deg, range: [50 mm, 480 mm]}
    C3: {type: revolute, connects: [rod3.C, platform.C3]}
  assembly:                    # each rod's pin C_i ahead of A_i along its leg
    slide1: {along_guide: ahead}
    slide2: {along_guide: ahead}
    slide3: {along_guide: ahead}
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
          - {name: sr_a, mass: 1.09 kg, com: 125 mm, inertia: 0.00738 kg m^2}
          - {name: sr_b, mass: 1.1 kg, com: 125 mm, inertia: 0 kg m^2}
  counterweights:
    cylinder1: {at: [-12.5 mm, 0 mm], mass: solve}
    rod1: {at: [-12.5 mm, 0 mm], mass: solve}
    sr_a1: {at: [-125 mm, 0 mm], mass: solve}
    sr_b1: {at: [-250 mm, 0 mm], mass: solve}
    cylinder2: {at: [-12.5 mm, 0 mm], mass: solve}
    rod2: {at: [-12.5 mm, 0 mm], mass: solve}
    sr_a2: {at: [-125 mm, 0 mm], mass: solve}
    sr_b2: {at: [-250 mm, 0 mm], mass: solve}
    cylinder3: {at: [-12.5 mm, 0 mm], mass: solve}
    rod3: {at: [-12.5 mm, 0 mm], mass: solve}
    sr_a3: {at: [-125 mm, 0 mm], mass: solve}
    sr_b3: {at: [-250 mm, 0 mm], mass: solve}
  inertias: {sr_b1: solve, sr_b2: solve, sr_b3: solve}
  discs:
    cr1: {carrier: ground, at: A1, drive: {joint: A1, ratio: -1}, inertia: solve, mass: 0.1 kg}
    cr2: {carrier: ground, at: A2, drive: {joint: A2, ratio: -1}, inertia: solve, mass: 0.1 kg}
    cr3: {carrier: ground, at: A3, drive: {joint: A3, ratio: -1}, inertia: solve, mass: 0.1 kg}
