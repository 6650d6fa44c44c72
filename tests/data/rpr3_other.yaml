# A 3-RPR of other dimensions than the paper's (base 420 mm, platform 80 mm, other masses, an
# off-centre idler pivot, longer idler links), compiled and verified through the same passes
# from this spec alone (tests/test_robot_cli.py).
spec_version: 1
name: rpr3_other
description: A 3-RPR of other dimensions with an idler loop.
robot:
  kind: 3-RPR
  base: {radius: 420 mm, angles: [-80 deg, 40 deg, 160 deg]}
  platform:
    radius: 80 mm
    angles: [-100 deg, 20 deg, 140 deg]
    mass: 2.3 kg
    inertia: 0.011 kg m^2
  leg:
    cylinder: {mass: 1.2 kg, inertia: 0.005 kg m^2, com: 40 mm}   # r1 l from A_i
    rod: {mass: 0.5 kg, inertia: 0.0004 kg m^2, com: -30 mm}       # (r2 - 1) l from C_i
    stroke: [50 mm, 700 mm]
  idler:
    pivot: [-40 mm, 20 mm]    # E = O
    elbow: 1
    link5: {length: 200 mm, mass: 0.6 kg, inertia: 0.002 kg m^2, com: 0.4}
    link6: {length: 220 mm, mass: 0.5 kg, inertia: 0.0018 kg m^2, com: 0.45}
  trajectory:
    samples: 101
    waypoints:
      - {t: 0 s, x: 50 mm, y: 0 mm, phi: 15 deg}
      - {t: 0.25 s, x: 200 mm, y: 0 mm, phi: 45 deg}
balance:
  strategy: idler-loop
  counterweights:
    cylinder: -40 mm   # r_cw1 l from A_i
    rod: 40 mm         # beyond C_i (the printed r_cw2 = -0.5 needs a negative mass)
    link5: -0.5
    link6: -0.5
  disc_mass: 0.1 kg
  reference: none
verify:
  random_states: 64
  spread: 10 mm
  seed: 1
