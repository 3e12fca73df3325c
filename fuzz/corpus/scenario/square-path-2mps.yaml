# Paper §5.5 "USV following predefined path" (Fig. 11, Fig. 12): the boat runs a square
# path at about 2 m/s on a Slight/Moderate sea; the UAV starts about 90 m away.
name: square-path-2mps
description: >-
  Paper 5.5: Slight/Moderate sea (CWR, A = 0.35 m, T = 5 s, average wave height about
  1.25 m), boat on an 80 m square at 2 m/s, UAV starting 85-95 m away.
method: mpc-faa
start_phase: full
time_limit_s: 150     # the paper's landing is at 45 s (Fig. 11)
seed: 1

sea:
  model: cwr          # VRX CWR field (§5.1)
  # §5.5: "mitigated to Slight sea and Moderate sea levels ... the average wave height was
  # around 1.25 m" (the Slight/Moderate border of Table 2). The CWR heights scale with A
  # (sea/sea_state.cpp): A = 0.35 m gives a median individual height of about 1.25 m at a
  # fixed point (`deckland waves --amplitude 0.35 --period 5`, see README "Scenario files").
  amplitude_m: 0.35
  period_s: 5.0       # the paper's Moderate-sea period (§5.4); §5.5 gives none
  components: 3       # §5.1
  scale: 1.5          # VRX wave-field documentation (sea/wave_field.hpp)
  direction_deg: 0

usv:
  mode: square        # §5.5: "a square-shaped path"
  speed_mps: 2.0      # §5.5: "at a speed of around 2 m/s"
  # [est] 80 m sides: at 2 m/s a leg takes 40 s, so a landing may fall in a turn, as in
  # Fig. 11 (the boat "changed its direction of motion" at 38 s).
  square_side_m: 80
  square_loop: true
  current_mps: [0, 0] # the autopilot holds the path; no current in §5.5
  start: {x_m: 0, y_m: 0, heading_deg: 0, speed_mps: 2.0}

uav:
  start:
    distance_m: 90    # §5.5: "approximately 90 m away from the USV"
    bearing_deg: 180
    altitude_m: 5
    heading_deg: 0
  wind: {enabled: false}   # §5.1

randomize:
  uav.start.distance_m: [85, 95]      # §5.5: "approximately 90 m"
  uav.start.bearing_deg: [-180, 180]
  uav.start.heading_deg: [-180, 180]
  usv.start.heading_deg: [-180, 180]  # the square's orientation relative to the waves

mission:
  approach_altitude_m: 15   # h_a, Table 3
  tracking_altitude_m: 7    # h_t, Table 3

planner:
  landing_approach_velocity_mps: 1.0   # v_la, Table 3
  flare_approach_velocity_mps: 0.5     # v_fa, Table 3

success:
  max_vertical_impact_mps: 1.5    # DESIGN.md §10
  max_roll_error_deg: 15
  max_pitch_error_deg: 15
