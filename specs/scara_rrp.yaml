# yaml-language-server: $schema=schema.json
spec_version: 1
name: scara_rrp
description: >
  SCARA-type RRP arm of Coutinho & Hess Coelho, section 3.3 (eqs. 41-50), standing as a
  SCARA does: joints 1 and 2 about vertical axes, the quill (joint 3, prismatic) along
  joint 2's axis, gravity along the quill. Two counter-rotating discs on link 1 (belt from
  joint 2, gear) make the mass matrix diagonal (eq. 48); the centres of mass of link 2 and
  the quill must lie on joint 2's axis (counterweight on link 2). The quill carries the
  constant gravity load m3 g, which the decoupled model keeps (the paper's f3 = k3 d3''
  leaves it out).
mechanism:
  kind: serial-arm
  gravity: [0, 0, -9.81]
  links:
    link1:
      joint: {name: joint1, type: revolute, effort_limit: 2000}
      dh: {a: 0.4 m, d: 0.3 m}
      mass: 3 kg
      com: [-200 mm, 0, 0]
      inertia: {Jx: 0.005 kg m^2, Jy: 0.05 kg m^2, Jz: 0.05 kg m^2}
    link2:
      joint: {name: joint2, type: revolute, effort_limit: 2000}
      dh: {a: 0 m}
      mass: 1.5 kg
      com: [50 mm, 0, 0]
      inertia: {Jx: 0.004 kg m^2, Jy: 0.006 kg m^2, Jz: 0.008 kg m^2}
    link3:
      joint: {name: joint3, type: prismatic, effort_limit: 2000}
      dh: {d: -0.1 m}
      mass: 0.8 kg
      com: [0, 0, 100 mm]
      inertia: {Jx: 0.003 kg m^2, Jy: 0.003 kg m^2, Jz: 0.0005 kg m^2}
  discs:
    disc4:   # rigid body 4: on link 1, coaxial with joint 2, turns with joint 2 (belt)
      carrier: link1
      position: [0, 0, 50 mm]
      mass: 0.4 kg
      inertia: {Jz: 0.002 kg m^2}
      drive: {belt: joint2}
    disc5:   # rigid body 5: geared to disc 4, ratio beta solved
      carrier: link1
      position: [0, 0, 100 mm]
      mass: 0.6 kg
      inertia: {Jz: 0.006 kg m^2}
      drive: {gear: disc4, ratio: solve}
balance:
  strategy: decoupled-dynamics
  counterweights:
    link2: {mass: 0.5 kg, radius: 0.03 m}
verify:
  samples: 200
  step: {joint: joint1, size: 0.5, duration: 2 s}
