# yaml-language-server: $schema=../../specs/schema.json
# A 3-RPR planar parallel robot written as bodies and joints: the base (ground) with the
# pivots A_i, per leg a cylinder pivoted at A_i and a rod sliding in it (the actuated
# prismatic joint slide_i, stroke 50 to 500 mm), pinned to the platform at C_i. The
# platform's pose is prescribed (drive); the legs' travel follows by inverse kinematics.
# Dimensions and masses of specs/rpr3_idler.yaml, without its idler loop and balancing
# elements: as built, unbalanced.
spec_version: 1
name: rpr3_plain
description: 3-RPR robot as bodies and joints, driven by a platform trajectory (unbalanced).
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
  strategy: given
