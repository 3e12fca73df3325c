# The heading turn's acceleration bound (planner.reference_yaw_accel_radps2, issue 15 item 4),
# on drift-moderate at campaign seed 77, which no judging campaign uses. The three groups fly
# the same landings (seed_group). 0.5 rad/s^2 is the default, from the yaw authority
# (planner/trajectory_generator.hpp); this campaign checks it against half and twice as much.
name: yaw-accel-tuning
description: the heading turn's acceleration bound on drift-moderate, campaign seed 77
seed: 77
runs: 100
groups:
  - {name: yaw-accel-0.25, scenario: &base ../paper/drift-moderate.yaml,
     set: {method: mpc-faa, planner.reference_yaw_accel_radps2: 0.25},
     randomize: &start {usv.start.x_m: [-50, 50], usv.start.y_m: [-50, 50]}}
  - {name: yaw-accel-0.5, scenario: *base, seed_group: 0,
     set: {method: mpc-faa, planner.reference_yaw_accel_radps2: 0.5}, randomize: *start}
  - {name: yaw-accel-1, scenario: *base, seed_group: 0,
     set: {method: mpc-faa, planner.reference_yaw_accel_radps2: 1.0}, randomize: *start}
