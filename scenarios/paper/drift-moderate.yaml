# Paper §5.4 "Landing on a USV carried by current" (Fig. 9, Fig. 10): the boat drifts with
# the water current in a Moderate sea; the UAV takes off at least 40 m away at a random
# bearing and heading and flies the whole mission (Idle -> NAVIGATION -> FOLLOW -> LANDING).
# Values not given here keep the defaults of the module structs (their headers give units
# and sources); README "Scenario files" describes every key.
name: drift-moderate
description: >-
  Paper 5.4: Moderate sea (CWR, A = 0.5 m, T = 5 s), boat drifting with the current,
  UAV starting 40-60 m away at a random bearing and heading.
method: mpc-faa
start_phase: full
time_limit_s: 120     # the paper's touchdown is at 35.5 s (Fig. 9); room for aborted landings
seed: 1               # default seed of `deckland simulate` (campaigns derive their own)

sea:
  model: cwr          # VRX "constant wavelength-amplitude ratio" field (§5.1, eq. 27-28)
  amplitude_m: 0.5    # §5.4: "peak amplitude to 0.5 m" (heights 0.6-2.8 m, Moderate, Table 2)
  period_s: 5.0       # §5.4: "period to 5 s"
  components: 3       # §5.1: "three wave components"
  scale: 1.5          # VRX wave-field documentation for the WAM-V worlds (sea/wave_field.hpp)
  direction_deg: 0    # waves travel toward +x (the boat heading is randomised below)
  steepness: 0        # VRX WAM-V worlds use 0 (sinusoids); angle keeps VRX's 0.4 rad

usv:
  mode: drift                  # §5.4: "passively carried by the water current"
  current_mps: [0.3, 0.1]      # [est] a surface current of a few tenths of a m/s (sim/scenario.hpp)
  start: {x_m: 0, y_m: 0, heading_deg: 0, speed_mps: 0}

uav:
  start:
    distance_m: 45             # §5.4: "always at least 40 m away from the USV" (randomised)
    bearing_deg: 143           # randomised below
    altitude_m: 5              # hovering after take-off, below h_a = 15 m, above the 3 m guard
    heading_deg: 0             # randomised below
  wind: {enabled: false}       # §5.1: "the wind is omitted in the simulations"

# Drawn from the run seed (`simulate --seed`, or each campaign run's seed).
randomize:
  uav.start.distance_m: [40, 60]      # §5.4: "at least 40 m away"
  uav.start.bearing_deg: [-180, 180]  # §5.4: position "randomly generated within a predefined range"
  uav.start.heading_deg: [-180, 180]  # §5.4: "... and heading"
  usv.start.heading_deg: [-180, 180]  # the boat's heading relative to the waves

sensors:
  gnss:                        # sensing/usv_sensors.hpp: u-blox ZED-F9P class, standalone (no RTK)
    rate_hz: 5                 # u-blox M8/F9 multi-constellation rate (UBX-15031086)
    sigma_white_h_m: 0.4       # + bias 1.0 m: 1.27 m CEP, ZED-F9P data sheet 1.5 m CEP (UBX-17051259)
    bias_h: {sigma_m: 1.0, tau_s: 120}
    sigma_white_v_m: 0.8       # vertical 1.5-2.5x horizontal (VDOP > HDOP); paper §2
    bias_v: {sigma_m: 2.5, tau_s: 300}
    latency: {min_s: 0.020, mean_s: 0.050, std_s: 0.010}   # NAV-PVT output latency (estimate)
  imu:                         # sensing/usv_sensors.hpp: Pixhawk-class MEMS IMU + AHRS
    rate_hz: 50                # decimated for the Wi-Fi link
    att_tilt_bias: {sigma_deg: 0.5, tau_s: 20}   # Moog Crossbow NAV440: < 0.4 deg attitude
    att_yaw_bias: {sigma_deg: 1.5, tau_s: 60}    # NAV440: 0.75-1.0 deg rms heading
  link:                        # sensing/comm_link.hpp: 802.11 USV -> UAV link
    latency: {min_s: 0.005, mean_s: 0.030, std_s: 0.020}  # shifted Gamma of 802.11 delay studies
    loss: {p_loss_good: 0.02, p_loss_bad: 0.9, mean_good_s: 30, mean_bad_s: 1.0}  # Zhou et al. ICNC 2012
  apriltag:                    # sensing/apriltag.hpp: 1 m tag (§5.1), RealSense D435 RGB (§5.6)
    rate_hz: 15
    sigma_px: 1.5              # corner noise in flight (Abbas et al., Sensors 2019)
    min_tag_px: 80             # tag36h11 detection rule of thumb x quad_decimate 2
    latency: {min_s: 0.030, mean_s: 0.060, std_s: 0.015}
  uvdar:                       # sensing/uvdar.hpp: Walter et al. RA-L 2019, mvBlueFOX MLC200wG (§5.6)
    rate_hz: 10
    max_range_m: 25
    sigma_px: 1.5
  odometry:                    # sensing/uav_odometry.hpp: MRS UAV state estimate at 100 Hz
    rate_hz: 100
    sigma_pos_white_m: 0.0       # an INS output integrates its velocity: no white position jitter (sensing/uav_odometry.hpp)
    pos_bias_h: {sigma_m: 0.15, tau_s: 30}
    pos_bias_v: {sigma_m: 0.10, tau_s: 30}

landing:                       # mission/landing_profile.hpp; Table 3 of the paper
  approach_altitude_m: 15              # h_a, Table 3
  tracking_altitude_m: 7               # h_t, Table 3
  landing_approach_velocity_mps: 1.0   # v_la, Table 3
  flare_approach_velocity_mps: 0.5     # v_fa, Table 3
  flare_height_m: 0.8                  # design choice (landing_profile.hpp has the measurements)

planner:                       # planner/trajectory_generator.hpp; §5.3
  navigation_rate_hz: 10               # §5.3
  follow_rate_hz: 50                   # §5.3

success:                       # DESIGN.md §10
  max_vertical_impact_mps: 1.5
  max_roll_error_deg: 15
  max_pitch_error_deg: 15
