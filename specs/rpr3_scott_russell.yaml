# yaml-language-server: $schema=schema.json
# 3-RPR planar parallel robot with each leg modified into a Scott-Russell linkage, made
# reactionless by four counterweights per leg, the inertia condition on link 2 and one
# counter-rotation per leg: three in all (Briot & Arakelian 2016, sections 3.2.2-3.2.4).
# With r4 = 0.5 (the printed m_cw4 = 0.75 kg implies it; com 12.5 mm from A_i, l3 = 25 mm)
# and the same trajectory as rpr3_idler.yaml (rotation 15 -> 45 deg: 0 deg is singular).
# The platform is three point masses m_p/3 at the C_i: I_p = m_p l_CP^2 (eq. 87).
spec_version: 1
name: rpr3_scott_russell
description: 3-RPR with Scott-Russell legs, counterweights and three counter-rotations (section 3.2.4).
robot:
  kind: 3-RPR
  base: {radius: 350 mm, angles: [-90 deg, 30 deg, 150 deg]}
  platform:
    radius: 100 mm
    angles: [-90 deg, 30 deg, 150 deg]
    mass: 1 kg
    inertia: 0.01 kg m^2
  leg:
    cylinder: {mass: 0.75 kg, inertia: 0.00025 kg m^2, com: 12.5 mm}   # link 4: r4 l3 from A_i
    rod: {mass: 0.37 kg, inertia: 0.00344 kg m^2, com: 0 mm}           # link 3 (piston): r3 = 0
    stroke: [50 mm, 480 mm]
  scott_russell:
    length: 250 mm      # l_AB = l_BC
    elbow: 1
    link1: {mass: 1.09 kg, inertia: 0.00738 kg m^2, com: 0.5}
    link2: {mass: 1.1 kg, com: 0.5}     # inertia solved: the inertia condition
  trajectory:
    samples: 101
    waypoints:
      - {t: 0 s, x: 50 mm, y: 0 mm, phi: 15 deg}
      - {t: 0.25 s, x: 200 mm, y: 0 mm, phi: 45 deg}
balance:
  strategy: scott-russell-legs
  counterweights:
    cylinder: -12.5 mm   # r_cw4 l3 from A_i
    rod: -12.5 mm        # r_cw3 l3 from C_i
    link1: -0.5
    link2: -1
  disc_mass: 0.1 kg
  reference: section-3.2.4
verify:
  random_states: 64
  spread: 10 mm
  seed: 1
