# yaml-language-server: $schema=../../specs/schema.json
# The 3-RPR robot of tests/data/rpr3_plain.yaml (specs/rpr3_idler.yaml's dimensions, as
# bodies and joints, driven by a platform trajectory) force-balanced by the generic momentum
# synthesis: an idler dyad E-F-P between the base and the platform (structural rule
# idler_dyad, links of specs/rpr3_idler.yaml), counterweights on every leg link and on the
# idler's links at the positions of specs/rpr3_idler.yaml, their masses solved so that the
# linear momentum vanishes at sampled poses and twists (one mass given: the conditions have
# rank 7 for 8 masses). No counter-rotations: the shaking moment is not balanced.
spec_version: 1
name: rpr3_idler_plain
description: 3-RPR robot as bodies and joints with an idler dyad, force-balanced by momentum synthesis.
mechanism:
  kind: planar-linkage
  bodies:
    ground:
      points:
        A1: [0 mm, -350 mm]
        A2: [303.10889132455354 mm, 175 mm]
        A3: [-303.10889132455354 mm, 175 mm]
        E: [0 mm, 0 mm]
    platform:
      mass: 1 kg
      com: [0 mm, 0 mm]
      inertia: 0.00436 kg m^2
      points:
        P: [0 mm, 0 mm]
        C1: [0 mm, -100 mm]
        C2: [86.60254037844388 mm, 50 mm]
        C3: [-86.60254037844388 mm, 50 mm]
    cylinder1: &cylinder       # frame at A_i, x along the leg towards C_i
      mass: 0.75 kg
      com: [25 mm, 0 mm]
      inertia: 0.00344 kg m^2
      points: {A: [0 mm, 0 mm]}
    rod1: &rod                 # frame at C_i, x along the leg (away from A_i)
      mass: 0.37 kg
      com: [-25 mm, 0 mm]
      inertia: 0.00025 kg m^2
      points: {C: [0 mm, 0 mm]}
    cylinder2: *cylinder
    rod2: *rod
    cylinder3: *cylinder
    rod3: *rod
  joints:
    A1: {type: revolute, connects: [ground.A1, cylinder1.A]}
    slide1: {type: prismatic, connects: [cylinder1.A, rod1.C], axis: 0 deg, range: [50 mm, 500 mm]}
    C1: {type: revolute, connects: [rod1.C, platform.C1]}
    A2: {type: revolute, connects: [ground.A2, cylinder2.A]}
    slide2: {type: prismatic, connects: [cylinder2.A, rod2.C], axis: 0 deg, range: [50 mm, 500 mm]}
    C2: {type: revolute, connects: [rod2.C, platform.C2]}
    A3: {type: revolute, connects: [ground.A3, cylinder3.A]}
    slide3: {type: prismatic, connects: [cylinder3.A, rod3.C], axis: 0 deg, range: [50 mm, 500 mm]}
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
  claims: [shaking_force]
  counterweights:
    cylinder1: {at: [-25 mm, 0], mass: solve}
    rod1: {at: [25 mm, 0], mass: solve}
    cylinder2: {at: [-25 mm, 0], mass: solve}
    rod2: {at: [25 mm, 0], mass: solve}
    cylinder3: {at: [-25 mm, 0], mass: solve}
    rod3: {at: [25 mm, 0], mass: solve}
    link5: {at: [-75 mm, 0], mass: solve}
    link6: {at: [-79.05 mm, 0], mass: 7.11 kg}
  rules:
    - idler_dyad:
        pivot: E
        to: platform.P
        elbow: right
        links:
          - {name: link5, length: 150 mm, mass: 0.42 kg, com: 75 mm, inertia: 0.00122 kg m^2}
          - {name: link6, length: 158.1 mm, mass: 0.47 kg, com: 79.05 mm, inertia: 0.00146 kg m^2}
