# A small study of specs/fourbar_force.yaml for the tests: two parameters (the coupler length
# AB and the crank's mass), 24 Latin-hypercube points in batches of 4.
study_version: 1
name: fourbar_force_lhs
parameters:
  coupler_length: {path: mechanism.bodies.coupler.points.B, range: [245 mm, 300 mm]}
  crank_mass: {path: mechanism.bodies.crank.mass, range: [0.5 kg, 2 kg]}
sampling: {method: latin-hypercube, points: 24, seed: 3}
batch_size: 4
