# For the resume test: 8 points of specs/fourbar_rrr.yaml in batches of 2 (about half a
# second a point), long enough to be killed half-way.
study_version: 1
name: fourbar_rrr_resume
parameters:
  coupler_length: {path: mechanism.bodies.coupler.points.B, range: [260 mm, 290 mm], steps: 2}
  alpha: {path: balance.group.alpha, range: [150 deg, 185 deg], steps: 4}
batch_size: 2
