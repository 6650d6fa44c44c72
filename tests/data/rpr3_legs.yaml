# yaml-language-server: $schema=../../specs/schema.json
# tests/data/rpr3_plain.yaml (a 3-RPR robot driven by a platform trajectory) written with
# the legs shorthand: one leg (a cylinder pivoted at A, a rod sliding in it, pinned to the
# platform at C) repeated at -90, 30 and 150 deg about the base centre; with the idler dyad
# of specs/rpr3_idler.yaml between the base centre E and the platform's P (a structural
# rule), as built (strategy given).
spec_version: 1
name: rpr3_legs
description: 3-RPR robot written with the legs shorthand plus an idler dyad, driven by a platform trajectory.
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
      cylinder:                # frame at A_i, x along the leg towards C_i
        mass: 0.75 kg
        com: [25 mm, 0 mm]
        inertia: 0.00344 kg m^2
        points: {A: [0 mm, 0 mm]}
      rod:                     # frame at C_i, x along the leg (away from A_i)
        mass: 0.37 kg
        com: [-25 mm, 0 mm]
        inertia: 0.00025 kg m^2
        points: {C: [0 mm, 0 mm]}
    joints:
      A: {type: revolute, connects: [ground.A, cylinder.A]}
      slide: {type: prismatic, connects: [cylinder.A, rod.C], axis: 0 deg, range: [50 mm, 500 mm]}
      C: {type: revolute, connects: [rod.C, platform.C]}
    assembly:                  # each rod's pin C_i ahead of A_i along its leg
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
  strategy: given
  rules:
    - idler_dyad:
        pivot: E
        to: platform.P
        elbow: right
        links:
          - {name: link5, length: 150 mm, mass: 0.42 kg, com: 75 mm, inertia: 0.00122 kg m^2}
          - {name: link6, length: 158.1 mm, mass: 0.47 kg, com: 79.05 mm, inertia: 0.00146 kg m^2}
