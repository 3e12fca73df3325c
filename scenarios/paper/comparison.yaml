# Paper §5.6 (Fig. 13-14): ten sea setups from Calm to Rough, given as (amplitude, period)
# of the CWR wave field (the x-axis labels of Fig. 13-14), each landed by MPC-FAA, the
# MPC-noFAA ablation and the MPC-NE baseline: 30 groups. Landing phase only: every group
# starts in FOLLOW above the drifting boat (comparison-landing.yaml, start_phase follow).
# The paper names (0.5, 5), (0.6, 6), (0.8, 5) and (0.8, 8); the other six are our choice,
# spread over Table 2 with this project's calibration H_1/3 ~ 5.1 A (sea/sea_state.cpp):
# one Calm, two Slight, three Moderate, four Rough, as the braces of Fig. 13-14 group them.
#
# Group names are "<setup>/<method>": `deckland report` and the plots split them at the
# last '/'. The paper ran 100 landings per group (--runs overrides).
#   deckland campaign scenarios/paper/comparison.yaml --out out/comparison
#   deckland report out/comparison
name: comparison
description: Paper 5.6, ten sea setups x {MPC-FAA, MPC-noFAA, MPC-NE}, landing phase only
seed: 1
runs: 100
groups:
  # a0.01-T1: Calm (Table 2 rippled, sea preset calm): no waves to speak of
  - {name: a0.01-T1/mpc-faa, scenario: &base comparison-landing.yaml,
     set: {method: mpc-faa, sea.amplitude_m: 0.01, sea.period_s: 1}}
  - {name: a0.01-T1/mpc-nofaa, scenario: *base,
     set: {method: mpc-nofaa, sea.amplitude_m: 0.01, sea.period_s: 1}}
  - {name: a0.01-T1/mpc-ne, scenario: *base,
     set: {method: mpc-ne, sea.amplitude_m: 0.01, sea.period_s: 1}}
  # a0.1-T3: Slight, H_1/3 ~ 0.5 m
  - {name: a0.1-T3/mpc-faa, scenario: *base,
     set: {method: mpc-faa, sea.amplitude_m: 0.1, sea.period_s: 3}}
  - {name: a0.1-T3/mpc-nofaa, scenario: *base,
     set: {method: mpc-nofaa, sea.amplitude_m: 0.1, sea.period_s: 3}}
  - {name: a0.1-T3/mpc-ne, scenario: *base,
     set: {method: mpc-ne, sea.amplitude_m: 0.1, sea.period_s: 3}}
  # a0.2-T4: Slight, ~1 m
  - {name: a0.2-T4/mpc-faa, scenario: *base,
     set: {method: mpc-faa, sea.amplitude_m: 0.2, sea.period_s: 4}}
  - {name: a0.2-T4/mpc-nofaa, scenario: *base,
     set: {method: mpc-nofaa, sea.amplitude_m: 0.2, sea.period_s: 4}}
  - {name: a0.2-T4/mpc-ne, scenario: *base,
     set: {method: mpc-ne, sea.amplitude_m: 0.2, sea.period_s: 4}}
  # a0.3-T4: Moderate, ~1.5 m
  - {name: a0.3-T4/mpc-faa, scenario: *base,
     set: {method: mpc-faa, sea.amplitude_m: 0.3, sea.period_s: 4}}
  - {name: a0.3-T4/mpc-nofaa, scenario: *base,
     set: {method: mpc-nofaa, sea.amplitude_m: 0.3, sea.period_s: 4}}
  - {name: a0.3-T4/mpc-ne, scenario: *base,
     set: {method: mpc-ne, sea.amplitude_m: 0.3, sea.period_s: 4}}
  # a0.4-T5: Moderate, ~2 m
  - {name: a0.4-T5/mpc-faa, scenario: *base,
     set: {method: mpc-faa, sea.amplitude_m: 0.4, sea.period_s: 5}}
  - {name: a0.4-T5/mpc-nofaa, scenario: *base,
     set: {method: mpc-nofaa, sea.amplitude_m: 0.4, sea.period_s: 5}}
  - {name: a0.4-T5/mpc-ne, scenario: *base,
     set: {method: mpc-ne, sea.amplitude_m: 0.4, sea.period_s: 5}}
  # a0.5-T5: Moderate, ~2.5 m: the paper's §5.4 sea and the Moderate comparison of Fig. 12
  - {name: a0.5-T5/mpc-faa, scenario: *base,
     set: {method: mpc-faa, sea.amplitude_m: 0.5, sea.period_s: 5}}
  - {name: a0.5-T5/mpc-nofaa, scenario: *base,
     set: {method: mpc-nofaa, sea.amplitude_m: 0.5, sea.period_s: 5}}
  - {name: a0.5-T5/mpc-ne, scenario: *base,
     set: {method: mpc-ne, sea.amplitude_m: 0.5, sea.period_s: 5}}
  # a0.6-T6: Rough, ~3.1 m: named in §5.6 (MPC-NE's worst position error)
  - {name: a0.6-T6/mpc-faa, scenario: *base,
     set: {method: mpc-faa, sea.amplitude_m: 0.6, sea.period_s: 6}}
  - {name: a0.6-T6/mpc-nofaa, scenario: *base,
     set: {method: mpc-nofaa, sea.amplitude_m: 0.6, sea.period_s: 6}}
  - {name: a0.6-T6/mpc-ne, scenario: *base,
     set: {method: mpc-ne, sea.amplitude_m: 0.6, sea.period_s: 6}}
  # a0.7-T6: Rough, ~3.6 m
  - {name: a0.7-T6/mpc-faa, scenario: *base,
     set: {method: mpc-faa, sea.amplitude_m: 0.7, sea.period_s: 6}}
  - {name: a0.7-T6/mpc-nofaa, scenario: *base,
     set: {method: mpc-nofaa, sea.amplitude_m: 0.7, sea.period_s: 6}}
  - {name: a0.7-T6/mpc-ne, scenario: *base,
     set: {method: mpc-ne, sea.amplitude_m: 0.7, sea.period_s: 6}}
  # a0.8-T5: Rough, ~4 m: named in §5.6 (most of MPC-FAA's aborted landings)
  - {name: a0.8-T5/mpc-faa, scenario: *base,
     set: {method: mpc-faa, sea.amplitude_m: 0.8, sea.period_s: 5}}
  - {name: a0.8-T5/mpc-nofaa, scenario: *base,
     set: {method: mpc-nofaa, sea.amplitude_m: 0.8, sea.period_s: 5}}
  - {name: a0.8-T5/mpc-ne, scenario: *base,
     set: {method: mpc-ne, sea.amplitude_m: 0.8, sea.period_s: 5}}
  # a0.8-T8: Rough, up to 5 m: named in §5.6 (MPC-FAA's largest position error)
  - {name: a0.8-T8/mpc-faa, scenario: *base,
     set: {method: mpc-faa, sea.amplitude_m: 0.8, sea.period_s: 8}}
  - {name: a0.8-T8/mpc-nofaa, scenario: *base,
     set: {method: mpc-nofaa, sea.amplitude_m: 0.8, sea.period_s: 8}}
  - {name: a0.8-T8/mpc-ne, scenario: *base,
     set: {method: mpc-ne, sea.amplitude_m: 0.8, sea.period_s: 8}}
