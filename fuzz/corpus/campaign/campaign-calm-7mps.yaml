# The fast-boat check of issue 4: calm-7mps.yaml with 20 seeds (at least 19 should land).
name: campaign-calm-7mps
description: 20 landings on a boat going straight at 7 m/s in a Calm sea
seed: 1
runs: 20
groups:
  - name: calm-7mps
    scenario: calm-7mps.yaml
