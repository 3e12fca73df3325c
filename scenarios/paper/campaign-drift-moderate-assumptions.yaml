# What the kind assumptions were worth (issue 14, "no kind assumptions by default"): the
# drift-moderate campaign (campaign-drift-moderate.yaml) with
#  - the estimator's prior wave frequencies set to the Moderate sea's own components (the old
#    default, which no real user knows) against the generic default (periods 4, 6, 9 s);
#  - the filter's measurement noise models off from the sensors' by -50 % and +50 % (in
#    standard deviation: estimator.measurement_noise_scale 0.5 and 1.5).
#   deckland campaign scenarios/paper/campaign-drift-moderate-assumptions.yaml --seed 2026
name: campaign-drift-moderate-assumptions
description: drift-moderate with the kind prior, the generic prior, and noise models off by 50 %
seed: 1
runs: 100
groups:
  - name: prior-moderate-sea
    scenario: &base drift-moderate.yaml
    set: {method: mpc-faa, estimator.prior_wave_frequencies_radps: [1.5391, 1.2566, 1.0260]}
    randomize: &rnd
      usv.start.x_m: [-50, 50]
      usv.start.y_m: [-50, 50]
  - name: prior-generic
    scenario: *base
    set: {method: mpc-faa}
    randomize: *rnd
  - name: noise-model-0.5x
    scenario: *base
    set: {method: mpc-faa, estimator.measurement_noise_scale: 0.5}
    randomize: *rnd
  - name: noise-model-1.5x
    scenario: *base
    set: {method: mpc-faa, estimator.measurement_noise_scale: 1.5}
    randomize: *rnd
