# The default scenario (scripts/demo): one landing of the paper's §5.4 case with a fixed
# start, the Moderate sea (A = 0.5 m, T = 5 s) and the boat drifting with the current.
# Every value left out keeps the defaults of sim::Scenario (sim/scenario.hpp), which are
# the drift-moderate case; scenarios/paper/drift-moderate.yaml spells them out with sources.
name: default
description: Paper 5.4 drift-moderate case with a fixed start (UAV 45 m away)
seed: 1
sea: {amplitude_m: 0.5, period_s: 5.0}    # §5.4
usv: {mode: drift, current_mps: [0.3, 0.1]}
uav:
  start: {distance_m: 45, bearing_deg: 143, altitude_m: 5, heading_deg: 0}
#set sea.amplitude_m=0.3
#set planner.plan_init={mode: reference_attitude, reset_attitude_deg: 20}
#set randomize={usv.start.x_m: [-5, 5]}
#set method=mpc-ne
#set start_phase=follow
