# yaml-language-server: $schema=schema.json
spec_version: 1
name: serial_rrr_spatial
description: >
  Spatial RRR serial arm of Coutinho & Hess Coelho, section 3.2 (eqs. 29-40): joint 1
  vertical, joints 2 and 3 horizontal (alpha_1 = 90 deg), counterweights on links 2 and 3
  (static balancing, eq. 30) and two counter-rotating discs on link 2 (belt from joint 3,
  gear), whose ratio beta makes the mass matrix diagonal (eq. 37). The remaining
  conditions ask for very large longitudinal inertias of links 2 and 3 (eq. 40): the
  compiler reports them as impractical design requirements and builds the arm with them.
mechanism:
  kind: serial-arm
  gravity: [0, 0, -9.81]
  links:
    link1:
      joint: {name: joint1, type: revolute, effort_limit: 2000}
      dh: {a: 0.3 m, alpha: 90 deg, d: 0.5 m}
      mass: 4 kg
      com: [-150 mm, 0, 0]
      inertia: {Jx: 0.01 kg m^2, Jy: 0.04 kg m^2, Jz: 0.04 kg m^2}
    link2:
      joint: {name: joint2, type: revolute, effort_limit: 2000}
      dh: {a: 0.4 m}
      mass: 2 kg
      com: [-200 mm, 0, 0]
      inertia: {Jx: 2.3 kg m^2, Jy: 0.2 kg m^2, Jz: 2.4 kg m^2}
    link3:
      joint: {name: joint3, type: revolute, effort_limit: 2000}
      dh: {a: 0.3 m}
      mass: 1 kg
      com: [-150 mm, 0, 0]
      inertia: {Jx: 0.002 kg m^2, Jy: 0.45 kg m^2, Jz: 0.45 kg m^2}
  discs:
    disc4:   # rigid body 4: on link 2, coaxial with joint 3, turns with joint 3 (belt)
      carrier: link2
      position: [0, 0, 60 mm]
      mass: 0.5 kg
      inertia: {Jz: 0.004 kg m^2}
      drive: {belt: joint3}
    disc5:   # rigid body 5: geared to disc 4, ratio beta solved
      carrier: link2
      position: [0, 0, -30 mm]   # m4 * 0.06 = m5 * 0.03: the discs' centre in link 2's plane
      mass: 1 kg
      inertia: {Jz: 0.2 kg m^2}
      drive: {gear: disc4, ratio: solve}
balance:
  strategy: decoupled-dynamics
  counterweights:
    link2: {mass: 2 kg, radius: 0.04 m}
    link3: {mass: 1 kg, radius: 0.03 m}
verify:
  samples: 200
  step: {joint: joint2, size: 0.5, duration: 2 s}
