# yaml-language-server: $schema=schema.json
# 3-RPR planar parallel robot with prismatic legs, made reactionless by an RRR idler loop
# E-F-P, eight counterweights and six counter-rotations (Briot & Arakelian 2016, section
# 3.1.2). Two choices the printed numbers force (docs/robots.md): r1 = 0.5 (the printed
# m_cw1 = 0.75 kg implies it; com 25 mm from A_i) and the rod's counterweight beyond C_i
# (25 mm); the rotation runs 15 -> 45 deg because at 0 deg the legs of this robot are
# singular (similar base and platform triangles with parallel sides).
spec_version: 1
name: rpr3_idler
description: 3-RPR with an idler loop, counterweights and counter-rotations (section 3.1.2).
robot:
  kind: 3-RPR
  base: {radius: 350 mm, angles: [-90 deg, 30 deg, 150 deg]}
  platform:
    radius: 100 mm
    angles: [-90 deg, 30 deg, 150 deg]
    mass: 1 kg
    inertia: 0.00436 kg m^2
  leg:
    cylinder: {mass: 0.75 kg, inertia: 0.00344 kg m^2, com: 25 mm}   # r1 l from A_i
    rod: {mass: 0.37 kg, inertia: 0.00025 kg m^2, com: -25 mm}       # (r2 - 1) l from C_i
    stroke: [50 mm, 500 mm]
  idler:
    pivot: [0 mm, 0 mm]    # E = O
    elbow: 1
    link5: {length: 150 mm, mass: 0.42 kg, inertia: 0.00122 kg m^2, com: 0.5}
    link6: {length: 158.1 mm, mass: 0.47 kg, inertia: 0.00146 kg m^2, com: 0.5}
  trajectory:
    samples: 101
    waypoints:
      - {t: 0 s, x: 50 mm, y: 0 mm, phi: 15 deg}
      - {t: 0.25 s, x: 200 mm, y: 0 mm, phi: 45 deg}
balance:
  strategy: idler-loop
  counterweights:
    cylinder: -25 mm   # r_cw1 l from A_i
    rod: 25 mm         # beyond C_i (the printed r_cw2 = -0.5 needs a negative mass)
    link5: -0.5
    link6: -0.5
  disc_mass: 0.1 kg
  reference: section-3.1.2
verify:
  random_states: 64
  spread: 10 mm
  seed: 1
