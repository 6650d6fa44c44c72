# yaml-language-server: $schema=schema.json
# The Scott-Russell building block (Briot & Arakelian 2016, section 3.2.1): a slider-crank
# with the slider's line through the crank pivot (a = 0) and crank = rod (l_AB = l_BC),
# balanced completely, force and moment, by two counterweights and the inertia condition on
# the rod, without a counter-rotation; driven by its crank through full turns (through the
# change points at 90 and 270 deg). Masses of section 3.2.4's legs. Compared with the same
# slider-crank with the guide offset by 30 mm and a 300 mm rod, balanced the conventional
# way (two counterweights and geared counter-rotations).
spec_version: 1
name: scott_russell
description: Scott-Russell mechanism balanced by two counterweights and the rod's inertia.
block:
  kind: scott-russell
  length: 250 mm
  crank: {mass: 1.09 kg, inertia: 0.00738 kg m^2, com: 0.5}
  rod: {mass: 1.1 kg, inertia: 0.0057 kg m^2, com: 0.5}   # bare rod: m l^2 / 12
  slider: {mass: 0.37 kg, inertia: 0.00344 kg m^2}
  input: {angle: 30 deg, speed: 2 rev/s}
balance:
  strategy: scott-russell
  counterweights: {crank: -0.5, rod: -1}
  compare: {offset: 30 mm, rod_length: 300 mm, rod_inertia: 0.01 kg m^2, disc_mass: 0.1 kg}
verify:
  samples: 360
  random_states: 64
  spread: 0.5 rad
  seed: 1
