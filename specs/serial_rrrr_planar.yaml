# yaml-language-server: $schema=schema.json
spec_version: 1
name: serial_rrrr_planar
description: >
  A planar RRRR arm (not in the paper), through the same passes: gravity in the plane of
  motion, a counterweight on every link, and on each of links 1 to 3 a pair of
  counter-rotating discs (belt from the next joint, gear with the ratio solved).
mechanism:
  kind: serial-arm
  gravity: [0, -9.81, 0]
  links:
    upper:
      joint: {name: shoulder, type: revolute, effort_limit: 3000}
      dh: {a: 0.45 m}
      mass: 4 kg
      com: [-200 mm, 0, 0]
      inertia: {Jx: 0.006 kg m^2, Jy: 0.08 kg m^2, Jz: 0.08 kg m^2}
    fore:
      joint: {name: elbow, type: revolute, effort_limit: 3000}
      dh: {a: 0.35 m}
      mass: 2.5 kg
      com: [-150 mm, 0, 0]
      inertia: {Jx: 0.004 kg m^2, Jy: 0.03 kg m^2, Jz: 0.03 kg m^2}
    hand:
      joint: {name: wrist, type: revolute, effort_limit: 3000}
      dh: {a: 0.25 m}
      mass: 1.2 kg
      com: [-100 mm, 0, 0]
      inertia: {Jx: 0.002 kg m^2, Jy: 0.008 kg m^2, Jz: 0.008 kg m^2}
    finger:
      joint: {name: knuckle, type: revolute, effort_limit: 3000}
      dh: {a: 0.12 m}
      mass: 0.4 kg
      com: [-60 mm, 0, 0]
      inertia: {Jx: 0.0004 kg m^2, Jy: 0.001 kg m^2, Jz: 0.001 kg m^2}
  discs:
    elbow_belt: {carrier: upper, position: [0, 0, 50 mm], mass: 0.5 kg,
                 inertia: {Jz: 0.004 kg m^2}, drive: {belt: elbow}}
    elbow_gear: {carrier: upper, position: [0, 0, -50 mm], mass: 2 kg,
                 inertia: {Jz: 0.3 kg m^2}, drive: {gear: elbow_belt, ratio: solve}}
    wrist_belt: {carrier: fore, position: [0, 0, 40 mm], mass: 0.3 kg,
                 inertia: {Jz: 0.002 kg m^2}, drive: {belt: wrist}}
    wrist_gear: {carrier: fore, position: [0, 0, -40 mm], mass: 1 kg,
                 inertia: {Jz: 0.05 kg m^2}, drive: {gear: wrist_belt, ratio: solve}}
    knuckle_belt: {carrier: hand, position: [0, 0, 30 mm], mass: 0.1 kg,
                   inertia: {Jz: 0.0005 kg m^2}, drive: {belt: knuckle}}
    knuckle_gear: {carrier: hand, position: [0, 0, -30 mm], mass: 0.3 kg,
                   inertia: {Jz: 0.004 kg m^2}, drive: {gear: knuckle_belt, ratio: solve}}
balance:
  strategy: decoupled-dynamics
  counterweights:
    upper: {mass: 6 kg, radius: 0.06 m}
    fore: {mass: 3 kg, radius: 0.05 m}
    hand: {mass: 1 kg, radius: 0.03 m}
    finger: {mass: 0.3 kg, radius: 0.02 m}
verify:
  samples: 200
  step: {joint: elbow, size: 0.4, duration: 2 s}
