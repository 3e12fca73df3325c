# Paper §5.5: "The aforementioned experiment was conducted 100 times with 100 % success
# rate" (Fig. 12): position N(0.44, 0.16^2) m, horizontal velocity N(0.41, 0.26^2) m/s,
# roll N(-0.14, 2.21^2) deg, pitch N(0.59, 3.32^2) deg, yaw N(-0.02, 1.05^2) deg.
name: campaign-square-path
description: Paper 5.5, 100 landings on a boat on a square path at 2 m/s, Slight/Moderate sea
seed: 1
runs: 100
groups:
  - name: square-path-2mps
    scenario: square-path-2mps.yaml
    set: {method: mpc-faa}
    randomize:
      usv.start.x_m: [-50, 50]
      usv.start.y_m: [-50, 50]
