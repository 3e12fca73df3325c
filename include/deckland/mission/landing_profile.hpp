#pragma once
/// @file
/// The landing profile: the heights and speeds of Table 3 of the paper and the few
/// numbers of our additions that shape the same descent. One struct, passed by const
/// reference to the state machine (mission::MissionStateMachine), the trajectory generator
/// (planner::TrajectoryGenerator, its approach guide and tilt alignment) and the landing
/// replay, so that `simulate`, `mpc-replay` and `bench mpc` fly one profile. Each field
/// has one default, one range (kLandingProfileFields, which the YAML loaders use too) and
/// one validation (validate()).

#include <array>

namespace deckland::mission {

struct LandingProfile {
  /// h_a, Table 3: the approach altitude [m, world z].
  double approach_altitude_m = 15.0;
  /// h_t, Table 3: the FOLLOW height of the UAV's CoG above the deck [m].
  double tracking_altitude_m = 7.0;
  /// v_la, Table 3: the descent speed relative to the deck [m/s].
  double landing_approach_velocity_mps = 1.0;
  /// v_fa, Table 3: the flare speed relative to the deck [m/s].
  double flare_approach_velocity_mps = 0.5;
  /// Where the Flare starts [m above the deck]: the state machine's Descent -> Flare (the
  /// CoG's height above the pad, Fig. 3) and the guide's change from v_la to v_fa (the
  /// feet's height). The paper gives none. The FAA weights of Table 4 act within ~0.5 m of
  /// the deck (e^(-10 d), e^(-20 d)) and the tilt alignment takes 0.5 s, 0.25 m at v_fa.
  /// Below ~1.3 m the 1 m tag has left the camera's view, below 1 m UVDAR's LEDs, so the
  /// last part is flown on prediction while the UAV's odometry drifts: a lower flare lands
  /// closer, a higher one aligns better. Design choice, measured on the runs of campaign
  /// seed 1 (drift-moderate, 100 runs: position mean / roll std / landing median;
  /// comparison setup (0.8, 5), the steepest, the same 100 seeds: roll-error failures):
  ///   0.6 m: 0.118 m / 2.46 deg / 7.59 s; 8 failures
  ///   0.8 m: 0.129 m / 1.73 deg / 7.81 s; 4 failures
  ///   1.0 m: 0.140 m / 1.41 deg / 8.02 s; 3 failures
  /// 0.8 m keeps the position and the landing time within the paper's and the rough-sea
  /// failures at its level. (MPC-NE flies 1 m: onboard::NePilot::kFlareHeight_m.)
  double flare_height_m = 0.8;
  /// Largest change of the approach guide's vertical speed [m/s^2]: the guide starts at the
  /// UAV's vertical speed relative to the deck and turns to -v_la (then -v_fa) at this rate.
  /// Design choice: 2 m/s^2 (0.2 g) reaches v_la in 0.5 s. Measured on drift-moderate (100
  /// runs, campaign seed 1): the step guide gave 0.15 aborted landings per run, 1 m/s^2
  /// 0.02 (landing median 8.01 s), 2 m/s^2 0.01 (7.94 s).
  double guide_accel_mps2 = 2.0;
  /// How long before the guide's touchdown the attitude reference turns to the deck's tilt
  /// (mpc/tilt_alignment.hpp) [s]. Design choice, measured on the recorded deck (README
  /// "Tilt-consistent touchdown reference"): 0.5 s keeps the attitude error near 1 deg
  /// with a drift of a few cm; 0.2 s doubles the attitude error, 0.8 s the position error.
  double alignment_time_s = 0.5;

  /// @throws std::invalid_argument naming the first field outside its range
  /// (kLandingProfileFields).
  void validate() const;
};

/// One field of the profile: its key (the same in scenarios, mpc-replay configs and the
/// JSON outputs), its member and its accepted range [lo, hi].
struct LandingProfileField {
  const char* key;
  double LandingProfile::*member;
  double lo;
  double hi;
};

inline constexpr std::array<LandingProfileField, 7> kLandingProfileFields{{
    {"approach_altitude_m", &LandingProfile::approach_altitude_m, 1.0, 200.0},
    {"tracking_altitude_m", &LandingProfile::tracking_altitude_m, 0.5, 100.0},
    {"landing_approach_velocity_mps", &LandingProfile::landing_approach_velocity_mps, 0.01, 10.0},
    {"flare_approach_velocity_mps", &LandingProfile::flare_approach_velocity_mps, 0.01, 10.0},
    {"flare_height_m", &LandingProfile::flare_height_m, 0.05, 20.0},
    {"guide_accel_mps2", &LandingProfile::guide_accel_mps2, 0.01, 20.0},
    {"alignment_time_s", &LandingProfile::alignment_time_s, 0.01, 2.0},
}};

}  // namespace deckland::mission
