# Paper §5.4: "we ran 100 randomly initiated landing tests" on the drifting boat in a
# Moderate sea (Fig. 10). Paper: 100 % success, position N(0.15, 0.09^2) m, horizontal
# velocity N(0.36, 0.25^2) m/s, roll N(0.23, 2.85^2) deg, pitch N(-0.32, 2.30^2) deg,
# yaw N(-0.05, 0.99^2) deg.
name: campaign-drift-moderate
description: Paper 5.4, 100 randomly initiated landings on a drifting boat, Moderate sea
seed: 1
runs: 100
groups:
  - name: drift-moderate
    scenario: drift-moderate.yaml
    set: {method: mpc-faa}
    # The scenario draws the UAV's distance, bearing and heading and the boat's heading;
    # the campaign also moves the boat's start in the wave field.
    randomize:
      usv.start.x_m: [-50, 50]
      usv.start.y_m: [-50, 50]
