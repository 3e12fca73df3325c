name: comparison
description: Paper 5.6, ten sea setups x {MPC-FAA, MPC-noFAA, MPC-NE}, landing phase only
seed: 1
runs: 100
groups:
  - {name: a0.01-T1/mpc-faa, scenario: &base comparison-landing.yaml,
     set: {method: mpc-faa, sea.amplitude_m: 0.01, sea.period_s: 1}}
  - {name: a0.01-T1/mpc-nofaa, scenario: *base,
     set: {method: mpc-nofaa, sea.amplitude_m: 0.01, sea.period_s: 1}}
  - {name: a0.01-T1/mpc-ne, scenario: *base,
     set: {method: mpc-ne, sea.amplitude_m: 0.01, sea.period_s: 1}}
  - {name: a0.1-T3/mpc-faa, scenario: *base,
     set: {method: mpc-faa, sea.amplitude_m: 0.1, sea.period_s: 3}}
  - {name: a0.1-T3/mpc-nofaa, scenario: *base,
     set: {method: mpc-nofaa, sea.amplitude_m: 0.1, sea.period_s: 3}}
  - {name: a0.1-T3/mpc-ne, scenario: *base,
     set: {method: mpc-ne, sea.amplitude_m: 0.1, sea.period_s: 3}}
