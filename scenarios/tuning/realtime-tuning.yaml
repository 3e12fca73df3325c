# The MPC's real-time cap (issue 15 item 4), chosen outside the campaigns that judge it:
# drift-moderate at campaign seed 77 (the campaigns run seeds 1 and 2026). Two groups on
# the same landings: the cap per solve (mpc.realtime_iterations, the fallback flown at most
# max_capped_in_row planning periods in a row), and no cap (every solve to max_iterations).
# Timing needs a quiet machine: one landing at a time.
#   deckland campaign scenarios/tuning/realtime-tuning.yaml --jobs 1 --out out/realtime-tuning
name: realtime-tuning
description: the MPC's real-time iteration cap on drift-moderate, campaign seed 77
seed: 77
runs: 100
groups:
  - {name: cap200-row2, scenario: &base ../paper/drift-moderate.yaml,
     set: {method: mpc-faa, mpc.realtime_iterations: 200, mpc.max_capped_in_row: 2},
     randomize: &start {usv.start.x_m: [-50, 50], usv.start.y_m: [-50, 50]}}
  - {name: uncapped, scenario: *base, seed_group: 0,
     set: {method: mpc-faa, mpc.realtime_iterations: 1000},
     randomize: *start}
