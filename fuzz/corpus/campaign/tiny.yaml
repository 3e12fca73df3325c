name: tiny
description: two groups of two runs, overrides and ranges
seed: 5
runs: 2
groups:
  - name: calm
    scenario: default.yaml
    set: {start_phase: follow, sea: {preset: calm}, time_limit_s: 40}
  - name: slight
    scenario: comparison-landing.yaml
    runs: 3
    set: {sea: {preset: slight}, method: mpc-nofaa}
    randomize: {usv.start.x_m: [-20, 20], uav.start.bearing_deg: [-180, 180]}
