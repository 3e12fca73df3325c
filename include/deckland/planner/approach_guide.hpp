#pragma once
/// @file
/// The vertical approach guide of Descent and Flare (paper §4.3, Table 3): the feet's
/// height above the deck and its rate at the MPC's N stages. It falls at v_la down to the
/// flare height and at v_fa below it, relative to the deck. Our addition: the guide's
/// speed starts at the UAV's present one (relative to the deck) and turns to -v_la (then
/// -v_fa) at no more than accel_mps2, so the reference is one the UAV can fly: a step to
/// -v_la at the start of Descent asked Table 4's vz weight of 3000 for ~8 m/s^2 downward,
/// which emptied the collective and set the attitude swinging for seconds.

#include <array>
#include <limits>

#include "deckland/mpc/trajectory.hpp"

namespace deckland::planner {

struct ApproachGuideParams {
  double v_la_mps = 1.0;        ///< landing approach velocity, Table 3 [m/s]
  double v_fa_mps = 0.5;        ///< flare approach velocity, Table 3 [m/s]
  double flare_height_m = 1.0;  ///< feet height where v_la turns to v_fa [m]
  double accel_mps2 = 2.0;      ///< largest change of the guide's speed [m/s^2]
  /// Lowest guide height [m]; at it the guide's rate is 0 (the feet pressed onto the deck).
  double floor_m = -std::numeric_limits<double>::infinity();
};

struct ApproachGuide {
  std::array<double, mpc::kHorizon> feet_height_m{};  ///< at t0 + (k + 1) kStepS
  std::array<double, mpc::kHorizon> rate_mps{};       ///< d/dt of feet_height_m
};

/// The guide from the feet's present height h0 and rate v0 above the deck. With
/// in_flare the guide is at v_fa from the start; otherwise it changes to v_fa once it is
/// below the flare height.
ApproachGuide approach_guide(double h0_m, double v0_mps, bool in_flare,
                             const ApproachGuideParams& p);

}  // namespace deckland::planner
