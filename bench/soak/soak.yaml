# The soak (bench/soak/run): many landings through the whole on-board stack and the world,
# to show that nothing crashes and that a process's memory does not grow with the number
# of landings. Every method, from a FOLLOW start above the pad (the landing phase, where the
# stack does most of its work: 50 Hz MPC, the estimator, the state machine, the touchdown
# detector; the approach's NAVIGATION would only make each landing longer), on a sea whose
# height and period are drawn per run across the paper's comparison grid (0.1-0.8 m, 4-8 s),
# and with one in five runs carrying injected faults (scenarios/faults). Not a metric
# campaign: its numbers are crashes, wall time and memory.
name: soak
description: landings of every method across the comparison grid, some with faults
seed: 1
runs: 2000
groups:
  - name: mpc-faa
    scenario: ../../scenarios/paper/comparison-landing.yaml
    set: {method: mpc-faa}
    randomize: &sea {sea.amplitude_m: [0.1, 0.8], sea.period_s: [4, 8]}
  - name: mpc-nofaa
    scenario: ../../scenarios/paper/comparison-landing.yaml
    set: {method: mpc-nofaa}
    randomize: *sea
  - name: mpc-ne
    scenario: ../../scenarios/paper/comparison-landing.yaml
    set: {method: mpc-ne}
    randomize: *sea
  - name: mpc-faa-link-faults
    scenario: ../../scenarios/paper/comparison-landing.yaml
    set:
      method: mpc-faa
      faults:
        - {type: link_latency, on: descent, duration_s: 5, magnitude: 0.5}
        - {type: tag_occlusion, on: descent, delay_s: 1, duration_s: 3}
        - {type: usv_imu_nan, on: tracking_stable, duration_s: 2}
    randomize: *sea
  - name: mpc-faa-flight-faults
    scenario: ../../scenarios/paper/comparison-landing.yaml
    set:
      method: mpc-faa
      faults:
        - {type: wind, at_s: 0, magnitude: 5, gust_std_mps: 2}
        - {type: odometry_jump, on: descent, magnitude: 0.3}
        - {type: boat_turn, on: descent, magnitude: 30}
    randomize: *sea
