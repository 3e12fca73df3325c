# A fast boat on a Calm sea: the boat runs a straight line at 7 m/s (near the 8 m/s
# horizontal-speed bound of Table 4 that the MPC may fly). The UAV starts ahead of the
# boat, off its track: the planner's approach point moves at 6 m/s (planner default), so a
# UAV starting behind a 7 m/s boat would never catch it.
name: calm-7mps
description: >-
  Calm sea (Table 2, rippled: CWR A = 0.01 m, T = 1 s), boat straight at 7 m/s, UAV
  starting 40-60 m ahead of it within 30 deg of its track.
method: mpc-faa
start_phase: full
time_limit_s: 120
seed: 1

sea:
  preset: calm          # sea/sea_state.cpp: Table 2 "Calm (rippled)", 0-0.1 m: A = 0.01 m, T = 1 s
  model: cwr
  components: 3

usv:
  mode: straight
  speed_mps: 7.0        # the scenario's speed
  line_length_m: 5000   # 714 s at 7 m/s: longer than the time limit
  current_mps: [0, 0]
  start: {x_m: 0, y_m: 0, heading_deg: 0, speed_mps: 7.0}

uav:
  start:
    distance_m: 50
    bearing_deg: 0      # ahead of the boat (its heading is 0)
    altitude_m: 5
    heading_deg: 180
  wind: {enabled: false}

randomize:
  uav.start.distance_m: [40, 60]
  uav.start.bearing_deg: [-30, 30]     # ahead of the boat, within 30 deg of its track
  uav.start.heading_deg: [-180, 180]

mission:
  approach_altitude_m: 15   # h_a, Table 3
  tracking_altitude_m: 7    # h_t, Table 3
