# Touchdown timing's cost (planner.touchdown_timing: wait_cost_per_s, tilt_weight; issue 15
# item 3), chosen outside the campaigns that judge it: campaign seed 77 (the ablation,
# scenarios/paper/campaign-touchdown-timing.yaml, runs seeds 1 and 2026) on its two setups,
# drift-moderate and the comparison's steepest sea (A = 0.8 m, T = 5 s). Every group of a
# setup flies the same landings (seed_group).
#   deckland campaign scenarios/tuning/touchdown-timing-tuning.yaml --out out/timing-tuning
name: touchdown-timing-tuning
description: touchdown timing's cost on drift-moderate and (0.8, 5), campaign seed 77
seed: 77
runs: 50
groups:
  - {name: drift-moderate-off, scenario: &dm ../paper/drift-moderate.yaml,
     set: {method: mpc-faa, planner.touchdown_timing.enabled: false},
     randomize: &start {usv.start.x_m: [-50, 50], usv.start.y_m: [-50, 50]}}
  - {name: drift-moderate-rates-w0.2, scenario: *dm, seed_group: 0, randomize: *start,
     set: {method: mpc-faa, planner.touchdown_timing.enabled: true,
           planner.touchdown_timing.tilt_weight: 0, planner.touchdown_timing.wait_cost_per_s: 0.2}}
  - {name: drift-moderate-tilt1-w0.2, scenario: *dm, seed_group: 0, randomize: *start,
     set: {method: mpc-faa, planner.touchdown_timing.enabled: true,
           planner.touchdown_timing.tilt_weight: 1, planner.touchdown_timing.wait_cost_per_s: 0.2}}
  - {name: drift-moderate-tilt1-w0.5, scenario: *dm, seed_group: 0, randomize: *start,
     set: {method: mpc-faa, planner.touchdown_timing.enabled: true,
           planner.touchdown_timing.tilt_weight: 1, planner.touchdown_timing.wait_cost_per_s: 0.5}}
  - {name: a0.8-T5-off, scenario: &rough ../paper/comparison-landing.yaml,
     set: {method: mpc-faa, sea.amplitude_m: 0.8, sea.period_s: 5,
           planner.touchdown_timing.enabled: false}}
  - {name: a0.8-T5-rates-w0.2, scenario: *rough, seed_group: 4,
     set: {method: mpc-faa, sea.amplitude_m: 0.8, sea.period_s: 5,
           planner.touchdown_timing.enabled: true, planner.touchdown_timing.tilt_weight: 0,
           planner.touchdown_timing.wait_cost_per_s: 0.2}}
  - {name: a0.8-T5-tilt1-w0.2, scenario: *rough, seed_group: 4,
     set: {method: mpc-faa, sea.amplitude_m: 0.8, sea.period_s: 5,
           planner.touchdown_timing.enabled: true, planner.touchdown_timing.tilt_weight: 1,
           planner.touchdown_timing.wait_cost_per_s: 0.2}}
  - {name: a0.8-T5-tilt1-w0.5, scenario: *rough, seed_group: 4,
     set: {method: mpc-faa, sea.amplitude_m: 0.8, sea.period_s: 5,
           planner.touchdown_timing.enabled: true, planner.touchdown_timing.tilt_weight: 1,
           planner.touchdown_timing.wait_cost_per_s: 0.5}}
