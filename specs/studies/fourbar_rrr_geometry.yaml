# Design-space study of specs/fourbar_rrr.yaml: the coupler length AB against the free angle
# alpha of the added RRR group, on a 20 x 20 grid (400 points). Each point is compiled and
# checked exactly; `balance study specs/fourbar_rrr.yaml specs/studies/fourbar_rrr_geometry.yaml
# --workers 2 -o build/study/fourbar_rrr_geometry` writes the table and the plots.
study_version: 1
name: fourbar_rrr_geometry
description: Coupler length against the free angle alpha of the RRR four-bar.
parameters:
  coupler_length:
    path: mechanism.bodies.coupler.points.B
    range: [255 mm, 300 mm]
    steps: 20
  alpha:
    path: balance.group.alpha
    range: [130 deg, 200 deg]
    steps: 20
sampling:
  method: grid
figures: [added_mass, added_inertia, peak_input_torque, peak_input_torque_original,
  force_ratio, moment_ratio, peak_joint_reaction]
batch_size: 10
tolerance:
  lengths: 0.05 mm
  masses: 1 %
  counterweight_positions: 0.1 mm
  samples: 10000
  seed: 0
