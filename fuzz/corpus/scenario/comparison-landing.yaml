# Paper §5.6 "Comparison with state of the art": the landing phase only, the setup every
# group of comparison.yaml starts from. MPC-NE "is not capable of the initial approach to
# the USV's position when the USV is not in the FOV of the UAV's camera", so every method
# starts in FOLLOW, hovering at h_t above the pad with the tag in view (start_phase follow).
# The boat drifts with the current as in §5.4 (the paper does not state the boat's motion
# in §5.6). comparison.yaml sets method, sea.amplitude_m and sea.period_s per group.
# Values not given here keep the module defaults (their headers give units and sources).
name: comparison-landing
description: >-
  Paper 5.6: landing phase only (start in FOLLOW above the pad), drifting boat; the sea
  and the method are set by the campaign.
method: mpc-faa
start_phase: follow
time_limit_s: 120     # MPC-NE lands "within 60 s" in the paper (Moderate); room for aborts
seed: 1

sea:
  model: cwr          # VRX CWR field, 3 components (§5.1), as drift-moderate.yaml
  amplitude_m: 0.5    # set per group by comparison.yaml
  period_s: 5.0       # set per group by comparison.yaml
  components: 3
  scale: 1.5
  direction_deg: 0
  steepness: 0

usv:
  mode: drift                  # passively carried by the current (§5.4)
  current_mps: [0.3, 0.1]      # [est] as drift-moderate.yaml
  start: {x_m: 0, y_m: 0, heading_deg: 0, speed_mps: 0}

uav:
  wind: {enabled: false}       # §5.1: "the wind is omitted in the simulations"

randomize:
  usv.start.heading_deg: [-180, 180]  # the boat's heading relative to the waves
  usv.start.x_m: [-50, 50]            # its place in the wave field
  usv.start.y_m: [-50, 50]

mission:
  approach_altitude_m: 15      # h_a, Table 3 (unused by a follow start)
  tracking_altitude_m: 7       # h_t, Table 3: the start height above the pad

success:                       # DESIGN.md §10, the same for every method
  max_vertical_impact_mps: 1.5
  max_roll_error_deg: 15
  max_pitch_error_deg: 15
