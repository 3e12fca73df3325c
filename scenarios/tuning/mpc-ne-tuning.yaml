# Tuning of MPC-NE's unpublished integration choices (issue 14), outside the comparison:
# a sea between the comparison's setups (A = 0.45 m, T = 5.5 s; the grid has 0.4/5 and 0.5/5)
# and a campaign seed that no comparison uses (777; the comparison runs seeds 1 and 2026).
# Groups: the wait before the first descent (min_observation_s) and the prediction's bridge
# through tag loss (tag_loss_bridge_s), with the deck-relative closing limit (1 m/s) on.
#   deckland campaign scenarios/tuning/mpc-ne-tuning.yaml --out out/mpc-ne-tuning
name: mpc-ne-tuning
description: MPC-NE integration choices at A = 0.45 m, T = 5.5 s, campaign seed 777
seed: 777
runs: 30
groups:
  - {name: obs5-bridge0/mpc-ne, scenario: &base ../paper/comparison-landing.yaml,
     set: {method: mpc-ne, sea.amplitude_m: 0.45, sea.period_s: 5.5,
           mpc_ne.min_observation_s: 5, mpc_ne.tag_loss_bridge_s: 0}}
  - {name: obs5-bridge3/mpc-ne, scenario: *base,
     set: {method: mpc-ne, sea.amplitude_m: 0.45, sea.period_s: 5.5,
           mpc_ne.min_observation_s: 5, mpc_ne.tag_loss_bridge_s: 3}}
  - {name: obs5-bridge10/mpc-ne, scenario: *base,
     set: {method: mpc-ne, sea.amplitude_m: 0.45, sea.period_s: 5.5,
           mpc_ne.min_observation_s: 5, mpc_ne.tag_loss_bridge_s: 10}}
  - {name: obs30-bridge0/mpc-ne, scenario: *base,
     set: {method: mpc-ne, sea.amplitude_m: 0.45, sea.period_s: 5.5,
           mpc_ne.min_observation_s: 30, mpc_ne.tag_loss_bridge_s: 0}}
  - {name: obs30-bridge3/mpc-ne, scenario: *base,
     set: {method: mpc-ne, sea.amplitude_m: 0.45, sea.period_s: 5.5,
           mpc_ne.min_observation_s: 30, mpc_ne.tag_loss_bridge_s: 3}}
  - {name: obs30-bridge10/mpc-ne, scenario: *base,
     set: {method: mpc-ne, sea.amplitude_m: 0.45, sea.period_s: 5.5,
           mpc_ne.min_observation_s: 30, mpc_ne.tag_loss_bridge_s: 10}}
  - {name: obs60-bridge0/mpc-ne, scenario: *base,
     set: {method: mpc-ne, sea.amplitude_m: 0.45, sea.period_s: 5.5,
           mpc_ne.min_observation_s: 60, mpc_ne.tag_loss_bridge_s: 0}}
  - {name: obs60-bridge3/mpc-ne, scenario: *base,
     set: {method: mpc-ne, sea.amplitude_m: 0.45, sea.period_s: 5.5,
           mpc_ne.min_observation_s: 60, mpc_ne.tag_loss_bridge_s: 3}}
  - {name: obs60-bridge10/mpc-ne, scenario: *base,
     set: {method: mpc-ne, sea.amplitude_m: 0.45, sea.period_s: 5.5,
           mpc_ne.min_observation_s: 60, mpc_ne.tag_loss_bridge_s: 10}}
  - {name: obs80-bridge0/mpc-ne, scenario: *base,
     set: {method: mpc-ne, sea.amplitude_m: 0.45, sea.period_s: 5.5,
           mpc_ne.min_observation_s: 80, mpc_ne.tag_loss_bridge_s: 0}}
  - {name: obs80-bridge3/mpc-ne, scenario: *base,
     set: {method: mpc-ne, sea.amplitude_m: 0.45, sea.period_s: 5.5,
           mpc_ne.min_observation_s: 80, mpc_ne.tag_loss_bridge_s: 3}}
  - {name: obs80-bridge10/mpc-ne, scenario: *base,
     set: {method: mpc-ne, sea.amplitude_m: 0.45, sea.period_s: 5.5,
           mpc_ne.min_observation_s: 80, mpc_ne.tag_loss_bridge_s: 10}}
  - {name: obs100-bridge0/mpc-ne, scenario: *base,
     set: {method: mpc-ne, sea.amplitude_m: 0.45, sea.period_s: 5.5,
           mpc_ne.min_observation_s: 100, mpc_ne.tag_loss_bridge_s: 0}}
  - {name: obs100-bridge3/mpc-ne, scenario: *base,
     set: {method: mpc-ne, sea.amplitude_m: 0.45, sea.period_s: 5.5,
           mpc_ne.min_observation_s: 100, mpc_ne.tag_loss_bridge_s: 3}}
  - {name: obs100-bridge10/mpc-ne, scenario: *base,
     set: {method: mpc-ne, sea.amplitude_m: 0.45, sea.period_s: 5.5,
           mpc_ne.min_observation_s: 100, mpc_ne.tag_loss_bridge_s: 10}}
