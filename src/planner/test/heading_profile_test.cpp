#include "deckland/planner/heading_profile.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace deckland::planner {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr TurnLimits kLimits{1.0, 0.5};

/// The turn sampled finely: its rate never exceeds the bound, its rate changes at no more
/// than the acceleration bound, and its heading is the integral of its rate. The target is
/// `target` at time 0 and turns at target_rate.
void expect_feasible(double yaw0, double rate0, double target, double target_rate = 0.0) {
  const double h = 1e-3;
  auto at = [&](double t) {
    return turn_toward(yaw0, rate0, target + target_rate * t, kLimits, t, target_rate);
  };
  HeadingTurn prev = at(0.0);
  EXPECT_NEAR(prev.yaw, yaw0, 1e-12);
  for (int k = 1; k <= 12000; ++k) {
    const HeadingTurn now = at(k * h);
    EXPECT_LE(std::abs(now.rate), kLimits.max_rate_radps + std::abs(target_rate) + 1e-9);
    EXPECT_LE(std::abs(now.rate - prev.rate), kLimits.max_accel_radps2 * h + 1e-9)
        << "t = " << k * h;
    EXPECT_NEAR(now.yaw - prev.yaw, 0.5 * (now.rate + prev.rate) * h, 1e-6) << "t = " << k * h;
    prev = now;
  }
}

TEST(HeadingProfile, AHalfTurnFromRestAcceleratesCoastsAndBrakesOntoTheTarget) {
  const double target = 3.0;
  expect_feasible(0.0, 0.0, target);
  // Accelerates at 0.5 rad/s^2: 0.25 rad/s after 0.5 s.
  EXPECT_NEAR(turn_toward(0.0, 0.0, target, kLimits, 0.5).rate, 0.25, 1e-12);
  // Coasts at the bound in the middle (accel 2 s, 1 rad; brake 2 s, 1 rad; coast 1 rad).
  EXPECT_NEAR(turn_toward(0.0, 0.0, target, kLimits, 2.5).rate, 1.0, 1e-12);
  // Arrives at 2 + 1 + 2 = 5 s, then holds the target.
  const HeadingTurn end = turn_toward(0.0, 0.0, target, kLimits, 5.0 + 1e-6);
  EXPECT_NEAR(end.yaw, target, 1e-9);
  EXPECT_EQ(end.rate, 0.0);
  EXPECT_NEAR(turn_toward(0.0, 0.0, target, kLimits, 4.9).yaw, target - 0.5 * 0.5 * 0.01, 1e-9);
}

TEST(HeadingProfile, ShortTurnNeverReachesTheRateBound) {
  expect_feasible(0.2, 0.0, 0.4);  // 0.2 rad: peak sqrt(0.5 * 0.2) = 0.32 rad/s
  EXPECT_NEAR(turn_toward(0.2, 0.0, 0.4, kLimits, std::sqrt(0.2 / 0.5)).rate, std::sqrt(0.1), 1e-9);
}

TEST(HeadingProfile, StartsFromTheUavsOwnRateAndTurnsTheShortWay) {
  // Turning away at 0.8 rad/s: it first brakes, then turns back.
  expect_feasible(0.0, -0.8, 1.0);
  EXPECT_LT(turn_toward(0.0, -0.8, 1.0, kLimits, 1.0).yaw, 0.0);
  EXPECT_NEAR(turn_toward(0.0, -0.8, 1.0, kLimits, 0.1).rate, -0.75, 1e-12);
  // Across +-pi the short way: from 3 rad to -3 rad is +0.28 rad, not -6.
  expect_feasible(3.0, 0.0, -3.0);
  EXPECT_GT(turn_toward(3.0, 0.0, -3.0, kLimits, 1.0).yaw, 3.0);
  // A rate beyond the bound counts as at the bound.
  EXPECT_NEAR(turn_toward(0.0, 5.0, 3.0, kLimits, 0.0).rate, 1.0, 1e-12);
}

TEST(HeadingProfile, TooFastToStopBrakesToRestPastTheTarget) {
  // 1 rad/s with 0.1 rad to go needs 1 rad to stop: it stops 0.9 rad past.
  expect_feasible(0.0, 1.0, 0.1);
  const HeadingTurn end = turn_toward(0.0, 1.0, 0.1, kLimits, 10.0);
  EXPECT_NEAR(end.yaw, 1.0, 1e-9);
  EXPECT_EQ(end.rate, 0.0);
}

TEST(HeadingProfile, OnTheTargetItTurnsWithTheTarget) {
  // Already on a deck heading that turns at 0.05 rad/s, at its rate: the turn is the deck's.
  const HeadingTurn on = turn_toward(kPi / 2, 0.05, kPi / 2 + 0.05 * 0.3, kLimits, 0.3, 0.05);
  EXPECT_NEAR(on.yaw, kPi / 2 + 0.015, 1e-12);
  EXPECT_NEAR(on.rate, 0.05, 1e-12);
  // From rest toward it: feasible, then with it.
  expect_feasible(0.0, 0.0, 0.6, 0.05);
  const HeadingTurn end = turn_toward(0.0, 0.0, 0.6 + 0.05 * 10.0, kLimits, 10.0, 0.05);
  EXPECT_NEAR(end.yaw, 1.1, 1e-12);
  EXPECT_NEAR(end.rate, 0.05, 1e-12);
}

}  // namespace
}  // namespace deckland::planner
