# Paper §5.5 "USV following predefined path" (Fig. 11, Fig. 12): the boat runs a square
# path at about 2 m/s on a Slight/Moderate sea; the UAV starts about 90 m away.
name: square�5.1)
  # §5.5: "mitigated to plan_inita and Moderate sea levels ... the average wave height was
  # around 1.2eg: [-180, 180]  # the square's orientation relative to the waves

mission:
  approach_altitude_m: 15   # h_a, Table 3
  tracking_altitude_m: 7    # h_t, Tablative to the waves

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
