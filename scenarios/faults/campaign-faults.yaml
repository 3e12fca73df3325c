# Issue #16: the drift-moderate mission (paper 5.4) with one injected fault per group, 50
# landings each. Each fault is what a landing on a real boat meets; its size is the issue's.
# A fault that starts "on: descent" starts at the first Descent, when it hurts most. The
# promise (README "Injected faults"): at least 95 % landed within the time limit per group,
# no water or hull contact anywhere, and a landing made impossible (every visual sensor
# blind for good) ends in a safe hold, outcome safe_abort.
name: campaign-faults
description: drift-moderate with one injected fault per group, 50 landings each
seed: 1
runs: 50
groups:
  - name: gnss-outage
    scenario: ../paper/drift-moderate.yaml
    set: {faults: [{type: gnss_outage, on: descent, duration_s: 10}]}
    randomize: &start {usv.start.x_m: [-50, 50], usv.start.y_m: [-50, 50]}
  - name: gnss-jump
    scenario: ../paper/drift-moderate.yaml
    set: {faults: [{type: gnss_jump, on: descent, duration_s: 10, magnitude: 5}]}
    randomize: *start
  - name: link-outage
    scenario: ../paper/drift-moderate.yaml
    set: {faults: [{type: link_outage, on: descent, duration_s: 5}]}
    randomize: *start
  - name: link-latency
    scenario: ../paper/drift-moderate.yaml
    set: {faults: [{type: link_latency, on: descent, duration_s: 10, magnitude: 0.5}]}
    randomize: *start
  - name: tag-occlusion
    scenario: ../paper/drift-moderate.yaml
    set: {faults: [{type: tag_occlusion, on: descent, duration_s: 3}]}
    randomize: *start
  - name: tag-outliers
    scenario: ../paper/drift-moderate.yaml
    set: {faults: [{type: tag_outliers, at_s: 0, probability: 0.01, magnitude: 2}]}
    randomize: *start
  - name: usv-imu-frozen
    scenario: ../paper/drift-moderate.yaml
    set: {faults: [{type: usv_imu_frozen, on: descent, duration_s: 10}]}
    randomize: *start
  - name: usv-imu-nan
    scenario: ../paper/drift-moderate.yaml
    set: {faults: [{type: usv_imu_nan, on: descent, duration_s: 10}]}
    randomize: *start
  - name: odometry-jump
    scenario: ../paper/drift-moderate.yaml
    set: {faults: [{type: odometry_jump, on: descent, magnitude: 0.5}]}
    randomize: *start
  - name: wind
    scenario: ../paper/drift-moderate.yaml
    set: {faults: [{type: wind, at_s: 0, magnitude: 8, gust_std_mps: 3}]}
    randomize: *start
  - name: rotor-weak
    scenario: ../paper/drift-moderate.yaml
    set: {faults: [{type: rotor_weak, on: descent, magnitude: 0.8, rotor: 0}]}
    randomize: *start
  - name: boat-turn
    scenario: ../paper/drift-moderate.yaml
    set: {faults: [{type: boat_turn, on: descent, magnitude: 45}]}
    randomize: *start
  # Landing made impossible: from the first Descent on, neither the AprilTag nor UVDAR sees
  # anything, ever. Expected: 100 % safe_abort (not a success).
  - name: visual-lost
    scenario: ../paper/drift-moderate.yaml
    set: {faults: [{type: visual_occlusion, on: descent}]}
    randomize: *start
