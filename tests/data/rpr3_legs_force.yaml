# yaml-language-server: $schema=../../specs/schema.json
# The 3-RPR robot of specs/rpr3_idler.yaml in the linkage format: the legs shorthand, the
# idler dyad E-F-P as a structural rule, and the momentum synthesis of the counterweights
# on the cylinders and the idler links for the shaking force alone (no counterweight on the
# rods: eq. 65 then gives m_cw1 = (m1 r1 - m2 (1 - r2)) / -r_cw1 = 0.38 kg, m_cw6 = 4.69 kg,
# m_cw5 = 14.96 kg). Driven by the platform trajectory of rpr3_idler.
spec_version: 1
name: rpr3_legs_force
description: 3-RPR written with the legs shorthand and an idler dyad rule, force-balanced by the momentum synthesis.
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
  claims: [shaking_force]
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
    link5: {at: [-75 mm, 0], mass: solve}
    link6: {at: [-79.05 mm, 0], mass: solve}
