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

#include "deckland/mission/landing_profile.hpp"
#include "deckland/mpc/trajectory.hpp"

namespace deckland::planner {

struct ApproachGuide {
  std::array<double, mpc::kHorizon> feet_height_m{};  ///< at t0 + (k + 1) kStepS
  std::array<double, mpc::kHorizon> rate_mps{};       ///< d/dt of feet_height_m
};

/// The guide from the feet's present height h0 and rate v0 above the deck, with the
/// profile's v_la, v_fa, flare height and guide acceleration. With in_flare the guide is at
/// v_fa from the start; otherwise it changes to v_fa once it is below the flare height.
/// floor_m is its lowest height; at it the guide's rate is 0 (the feet pressed onto the
/// deck). hold_m (touchdown timing, planner/touchdown_timing.hpp) is a height the guide
/// stops at: above it its speed is at most sqrt(2 a (h - hold_m)), a stop at the guide
/// acceleration a; at it the rate is 0; below it, it does not climb back but holds where it
/// is.
ApproachGuide approach_guide(double h0_m, double v0_mps, bool in_flare,
                             const mission::LandingProfile& profile,
                             double floor_m = -std::numeric_limits<double>::infinity(),
                             double hold_m = -std::numeric_limits<double>::infinity());

/// The guide's time from feet height h0_m and rate v0_mps above the deck to the touchdown
/// (height 0), by the rule of approach_guide() without a hold [s]. Infinite if it never
/// arrives within 60 s.
double approach_guide_time_to_touchdown(double h0_m, double v0_mps, bool in_flare,
                                        const mission::LandingProfile& profile);

}  // namespace deckland::planner
