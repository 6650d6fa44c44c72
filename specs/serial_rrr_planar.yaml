# yaml-language-server: $schema=schema.json
spec_version: 1
name: serial_rrr_planar
description: >
  Planar RRR serial arm of Coutinho & Hess Coelho, section 3.1 (eqs. 19-28): gravity in
  the plane of motion, counterweights on the three links (static balancing, eq. 20) and
  four counter-rotating discs, two on link 1 (belt from joint 2, gear) and two on link 2
  (belt from joint 3, gear), whose gear ratios beta and gamma make the mass matrix
  diagonal (eq. 26).
mechanism:
  kind: serial-arm
  gravity: [0, -9.81, 0]
  links:
    link1:
      joint: {name: joint1, type: revolute, effort_limit: 2000}
      dh: {a: 0.5 m, alpha: 0 deg, d: 0 m, theta: 0 deg}
      mass: 3 kg
      com: [-250 mm, 0, 0]
      inertia: {Jx: 0.005 kg m^2, Jy: 0.07 kg m^2, Jz: 0.07 kg m^2}
    link2:
      joint: {name: joint2, type: revolute, effort_limit: 2000}
      dh: {a: 0.4 m}
      mass: 2 kg
      com: [-200 mm, 0, 0]
      inertia: {Jx: 0.003 kg m^2, Jy: 0.03 kg m^2, Jz: 0.03 kg m^2}
    link3:
      joint: {name: joint3, type: revolute, effort_limit: 2000}
      dh: {a: 0.3 m}
      mass: 1 kg
      com: [-150 mm, 0, 0]
      inertia: {Jx: 0.001 kg m^2, Jy: 0.008 kg m^2, Jz: 0.008 kg m^2}
  discs:
    disc4:   # rigid body 4: on link 1, coaxial with joint 2, turns with joint 2 (belt)
      carrier: link1
      position: [0, 0, 50 mm]
      mass: 0.5 kg
      inertia: {Jz: 0.004 kg m^2}
      drive: {belt: joint2}
    disc5:   # rigid body 5: geared to disc 4, ratio beta solved
      carrier: link1
      position: [0, 0, -50 mm]
      mass: 2 kg
      inertia: {Jz: 0.16 kg m^2}
      drive: {gear: disc4, ratio: solve}
    disc6:   # rigid body 6: on link 2, coaxial with joint 3 (belt)
      carrier: link2
      position: [0, 0, 50 mm]
      mass: 0.3 kg
      inertia: {Jz: 0.002 kg m^2}
      drive: {belt: joint3}
    disc7:   # rigid body 7: geared to disc 6, ratio gamma solved
      carrier: link2
      position: [0, 0, -50 mm]
      mass: 0.8 kg
      inertia: {Jz: 0.02 kg m^2}
      drive: {gear: disc6, ratio: solve}
balance:
  strategy: decoupled-dynamics
  counterweights:
    link1: {mass: 4 kg, radius: 0.05 m}
    link2: {mass: 2 kg, radius: 0.04 m}
    link3: {mass: 1 kg, radius: 0.03 m}
verify:
  samples: 200
  step: {joint: joint1, size: 0.5, duration: 2 s}
