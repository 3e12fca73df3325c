#include "deckland/planner/approach_guide.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace deckland::planner {
namespace {

constexpr double kDt = mpc::kStepS;

/// Table 3's v_la 1 m/s and v_fa 0.5 m/s, the 2 m/s^2 guide, and the flare at 1 m.
mission::LandingProfile profile_1m() {
  mission::LandingProfile p;
  p.flare_height_m = 1.0;
  return p;
}

TEST(ApproachGuide, StartsAtTheUavsSpeedAndReachesVlaAtTheSetAcceleration) {
  const mission::LandingProfile p = profile_1m();
  const ApproachGuide g = approach_guide(6.0, 0.0, false, p);
  double v_prev = 0.0, h_prev = 6.0;
  for (int k = 0; k < mpc::kHorizon; ++k) {
    const double v = g.rate_mps[static_cast<std::size_t>(k)];
    EXPECT_LE(std::abs(v - v_prev), p.guide_accel_mps2 * kDt + 1e-12) << "stage " << k;
    // Height and rate agree (trapezoidal integration of the rate).
    EXPECT_NEAR(g.feet_height_m[static_cast<std::size_t>(k)], h_prev + 0.5 * (v_prev + v) * kDt,
                1e-12);
    v_prev = v;
    h_prev = g.feet_height_m[static_cast<std::size_t>(k)];
  }
  EXPECT_NEAR(g.rate_mps[0], -0.2, 1e-12);  // one step of 2 m/s^2
  EXPECT_NEAR(g.rate_mps[4], -1.0, 1e-12);  // v_la after 0.5 s
  EXPECT_NEAR(g.rate_mps[19], -1.0, 1e-12);
  // The 0.5 s ramp covers 0.25 m, then 15 steps at 1 m/s.
  EXPECT_NEAR(g.feet_height_m[19], 6.0 - 0.25 - 1.5, 1e-9);
}

TEST(ApproachGuide, AHoldStopsItAtTheHoldHeightWithinTheGuideAcceleration) {
  // Touchdown timing's hold: from 2.5 m at v_la toward a hold at 1.35 m, the guide brakes
  // at no more than the guide acceleration, stops at the hold and stays there.
  const mission::LandingProfile p = profile_1m();
  const double hold = 1.35;
  const ApproachGuide g = approach_guide(2.5, -1.0, false, p, -0.3, hold);
  double v_prev = -1.0;
  for (int k = 0; k < mpc::kHorizon; ++k) {
    const auto i = static_cast<std::size_t>(k);
    EXPECT_GE(g.feet_height_m[i], hold - 1e-12) << "stage " << k;
    EXPECT_LE(std::abs(g.rate_mps[i] - v_prev), p.guide_accel_mps2 * kDt + 1e-9) << "stage " << k;
    v_prev = g.rate_mps[i];
  }
  EXPECT_NEAR(g.feet_height_m[19], hold, 1e-9);
  EXPECT_EQ(g.rate_mps[19], 0.0);
  // Without the hold the same guide is well below it by then.
  EXPECT_LT(approach_guide(2.5, -1.0, false, p, -0.3).feet_height_m[19], 1.0);
}

TEST(ApproachGuide, SlowsToVfaBelowTheFlareHeightAndStopsAtTheFloor) {
  const mission::LandingProfile p = profile_1m();
  const double floor_m = -0.3;
  const ApproachGuide g = approach_guide(1.2, -1.0, false, p, floor_m);
  // Above 1 m at v_la, then decelerating to v_fa at 2 m/s^2 (0.25 s), then v_fa.
  EXPECT_NEAR(g.rate_mps[0], -1.0, 1e-12);
  EXPECT_NEAR(g.rate_mps[1], -1.0, 1e-12);
  EXPECT_NEAR(g.rate_mps[3], -0.6, 1e-12);
  EXPECT_NEAR(g.rate_mps[6], -0.5, 1e-12);
  // From 0.3 m at v_fa the guide reaches the floor (0.3 m below the deck) after 1.2 s
  // and stays there with rate 0.
  const ApproachGuide low = approach_guide(0.3, -0.5, true, p, floor_m);
  for (int k = 0; k < mpc::kHorizon; ++k) {
    EXPECT_GE(low.feet_height_m[static_cast<std::size_t>(k)], floor_m);
  }
  EXPECT_NEAR(low.feet_height_m[5], 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(low.feet_height_m[19], -0.3);
  EXPECT_DOUBLE_EQ(low.rate_mps[19], 0.0);
  // In Flare the guide is at v_fa from the start, whatever the height.
  const ApproachGuide f = approach_guide(3.0, -0.5, true, p, floor_m);
  EXPECT_NEAR(f.rate_mps[10], -0.5, 1e-12);
  // A UAV descending faster than the guide is slowed at the same bound.
  const ApproachGuide fast = approach_guide(5.0, -2.0, false, p, floor_m);
  EXPECT_NEAR(fast.rate_mps[0], -1.8, 1e-12);
  EXPECT_NEAR(fast.rate_mps[4], -1.0, 1e-12);
}

}  // namespace
}  // namespace deckland::planner
