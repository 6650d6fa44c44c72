"""The momentum model of a mechanism over the IR, with its back ends (the one place that
computes momentum, shaking force and moment, kinetic energy, joint reactions and the mass
matrix; tests/test_momentum_ownership.py):

- `momentum`: numeric regressor of a planar Mechanism over any Motion, L = L0 + Y_L x and
  H = H0 + Y_H x in the typed design unknowns (CounterweightMass, DiscInertia, ...);
- `dynamics`: numeric inertial quantities along a solved motion (shaking force and moment,
  L, H, kinetic energy, input torques, the actuated joints' mass matrix);
- `reactions`: joint reactions along a solved motion (vectorised planar Newton-Euler);
- `planar_symbolic`: the planar symbolic back end (complex form), where a derivation is
  printed (counterweights, Assur groups, counter-rotations);
- `spatial`: the spatial symbolic back end of a MultibodySystem tree (M, bias, gravity,
  L, H) for serial arms.
"""
