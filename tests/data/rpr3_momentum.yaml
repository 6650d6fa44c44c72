# yaml-language-server: $schema=../../specs/schema.json
# The robot of specs/rpr3_idler.yaml (Briot & Arakelian 2016, section 3.1.2) written as
# bodies and joints (tests/data/rpr3_plain.yaml), with its idler loop E-F-P added by the
# structural rule idler_dyad, and its eight counterweights and six counter-rotations
# (discs geared to the joints with ratio -1) solved by strategy momentum for
# shaking_force and shaking_moment_any_motion. Each leg's counterweights are unknowns of
# their own; the solution gives the three legs the same values.
spec_version: 1
name: rpr3_momentum
description: 3-RPR robot with an idler loop made reactionless by the momentum synthesis.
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
    cylinder1: {at: [-25 mm, 0 mm], mass: solve}
    cylinder2: {at: [-25 mm, 0 mm], mass: solve}
    cylinder3: {at: [-25 mm, 0 mm], mass: solve}
    rod1: {at: [25 mm, 0 mm], mass: solve}
    rod2: {at: [25 mm, 0 mm], mass: solve}
    rod3: {at: [25 mm, 0 mm], mass: solve}
    link5: {at: [-75 mm, 0 mm], mass: solve}
    link6: {at: [-79.05 mm, 0 mm], mass: solve}
  discs:
    cr1_1: {carrier: ground, at: A1, drive: {joint: A1, ratio: -1}, inertia: solve, mass: 0.1 kg}
    cr1_2: {carrier: ground, at: A2, drive: {joint: A2, ratio: -1}, inertia: solve, mass: 0.1 kg}
    cr1_3: {carrier: ground, at: A3, drive: {joint: A3, ratio: -1}, inertia: solve, mass: 0.1 kg}
    cr2: {carrier: link6, at: link6_platform, drive: {joint: link6_platform, ratio: -1}, inertia: solve, mass: 0.1 kg}
    cr3: {carrier: link5, at: link5_link6, drive: {joint: link5_link6, ratio: -1}, inertia: solve, mass: 0.1 kg}
    cr4: {carrier: ground, at: E, drive: {joint: link5_E, ratio: -1}, inertia: solve, mass: 0.1 kg}
