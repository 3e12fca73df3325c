# Touchdown timing's ablation (issue 15 item 3; planner/touchdown_timing.hpp): MPC-FAA with
# and without it on drift-moderate (the whole mission, as campaign-drift-moderate.yaml) and
# on the comparison's steepest sea (A = 0.8 m, T = 5 s, landing phase, as comparison.yaml).
# Each timing-on group flies the same landings as its timing-off group (seed_group).
# Its wait cost was chosen at campaign seed 77 (scenarios/tuning/touchdown-timing-tuning.yaml);
# README "Touchdown timing" reports this at seeds 1 and 2026.
#   deckland campaign scenarios/paper/campaign-touchdown-timing.yaml --out out/timing
#   deckland campaign scenarios/paper/campaign-touchdown-timing.yaml --seed 2026 --out out/timing-2026
name: campaign-touchdown-timing
description: MPC-FAA with and without touchdown timing, drift-moderate and (0.8, 5)
seed: 1
runs: 100
groups:
  - {name: drift-moderate/timing-off, scenario: &dm drift-moderate.yaml,
     set: {method: mpc-faa, planner.touchdown_timing.enabled: false},
     randomize: &start {usv.start.x_m: [-50, 50], usv.start.y_m: [-50, 50]}}
  - {name: drift-moderate/timing-on, scenario: *dm, seed_group: 0,
     set: {method: mpc-faa, planner.touchdown_timing.enabled: true}, randomize: *start}
  - {name: a0.8-T5/timing-off, scenario: &rough comparison-landing.yaml,
     set: {method: mpc-faa, sea.amplitude_m: 0.8, sea.period_s: 5,
           planner.touchdown_timing.enabled: false}}
  - {name: a0.8-T5/timing-on, scenario: *rough, seed_group: 2,
     set: {method: mpc-faa, sea.amplitude_m: 0.8, sea.period_s: 5,
           planner.touchdown_timing.enabled: true}}
