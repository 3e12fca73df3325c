# Issue #15: 100 landings of drift-moderate-wind.yaml (paper 5.4 with wind on the UAV), with
# the offset-free MPC (the disturbance observer feeding the MPC and the tracker, the
# default) and without it (the tracker alone against the wind). Targets with wind: at
# least 99 % landed, roll and pitch error std at most 3 deg, position mean at most 0.18 m.
name: campaign-drift-moderate-wind
description: drift-moderate with 5 m/s wind and gusts, with and without the disturbance observer
seed: 1
runs: 100
groups:
  - name: with-observer
    scenario: drift-moderate-wind.yaml
    set: {method: mpc-faa, planner.disturbance_observer.enabled: true}
    randomize: &start
      usv.start.x_m: [-50, 50]
      usv.start.y_m: [-50, 50]
  - name: without-observer
    scenario: drift-moderate-wind.yaml
    set: {method: mpc-faa, planner.disturbance_observer.enabled: false}
    randomize: *start
