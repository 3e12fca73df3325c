// Touchdown timing (planner/touchdown_timing.hpp): the guide's time to touchdown, and the
// timer's choice on a deck whose motion is known in closed form.
#include "deckland/planner/touchdown_timing.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace deckland::planner {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kOmega = 2.0 * std::numbers::pi / 5.0;  // a 5 s wave

/// A deck rolling with rate sin(omega t) [rad/s] and heaving with velocity heave_amp
/// sin(omega t - pi / 4) [m/s], sampled at t0 + (k + 1) 0.1 s over `seconds`.
std::vector<math::EulerState> deck_motion(double t0, double seconds, double heave_amp = 0.0) {
  std::vector<math::EulerState> pad;
  for (int k = 0; (k + 1) * 0.1 <= seconds + 1e-9; ++k) {
    const double t = t0 + (k + 1) * 0.1;
    math::EulerState s;
    s.euler_rate.x() = std::sin(kOmega * t);
    s.v_w.z() = heave_amp * std::sin(kOmega * t - std::numbers::pi / 4.0);
    pad.push_back(s);
  }
  return pad;
}

DeckMotionWindow window(double t0, const std::vector<math::EulerState>& pad) {
  return DeckMotionWindow{t0, 0.1, std::span<const math::EulerState>(pad)};
}

/// On, with the wait priced at 0.2 per second (the tests' arithmetic; not the default).
TouchdownTimingParams enabled() {
  TouchdownTimingParams p;
  p.enabled = true;
  p.wait_cost_per_s = 0.2;
  return p;
}

TEST(TouchdownTiming, GuideTimeToTouchdownFollowsTheGuideRule) {
  mission::LandingProfile p;  // v_fa 0.5 m/s, v_la 1 m/s, 2 m/s^2, flare at 0.8 m
  // Already at v_fa in the flare: h / v_fa.
  EXPECT_NEAR(approach_guide_time_to_touchdown(1.0, -0.5, true, p), 2.0, 0.01);
  // From rest in the flare: 0.25 s to reach v_fa over 0.0625 m, then at v_fa.
  EXPECT_NEAR(approach_guide_time_to_touchdown(1.0, 0.0, true, p), 0.25 + (1.0 - 0.0625) / 0.5,
              0.02);
  // From 1.8 m at v_la in Descent: 1 m at v_la, 0.25 s slowing to v_fa, then v_fa.
  const double t = approach_guide_time_to_touchdown(1.8, -1.0, false, p);
  EXPECT_GT(t, 1.0 + 0.7 / 0.5 - 0.2);
  EXPECT_LT(t, 1.0 + 0.8 / 0.5 + 0.1);
  EXPECT_EQ(approach_guide_time_to_touchdown(0.0, 0.0, true, p), 0.0);
  EXPECT_TRUE(std::isinf(approach_guide_time_to_touchdown(kNaN, 0.0, true, p)));
}

TEST(TouchdownTiming, WaitsForTheNextQuietDeck) {
  // Released now, the touchdown is at t = 1 s, where the roll rate is sin(1.26) = 0.95 of
  // its peak; it is zero at 2.5 s: worth 1.5 s of wait (0.3) against ~1.8.
  TouchdownTimer timer(enabled());
  const auto pad = deck_motion(0.0, 6.0);
  const TimingDecision d = timer.update(0.0, 1.0, window(0.0, pad));
  EXPECT_TRUE(d.hold);
  EXPECT_FALSE(timer.released());
  EXPECT_NEAR(d.t_touchdown_s, 2.5, 0.11);
  EXPECT_NEAR(d.delay_s, 1.5, 0.11);
  EXPECT_GT(d.cost_now, 1.5);
  EXPECT_LT(d.cost_best, 0.4);
}

TEST(TouchdownTiming, GoesAtOnceWhenNowIsTheQuietestAndStaysReleased) {
  TouchdownTimer timer(enabled());
  const auto pad = deck_motion(0.0, 6.0);
  const TimingDecision d = timer.update(0.0, 2.5, window(0.0, pad));  // touchdown at the zero
  EXPECT_FALSE(d.hold);
  EXPECT_TRUE(timer.released());
  // Released: later cycles never hold, however loud the deck.
  EXPECT_FALSE(timer.update(0.5, 0.7, window(0.5, deck_motion(0.5, 6.0))).hold);
  timer.reset();
  EXPECT_FALSE(timer.released());
}

TEST(TouchdownTiming, TheWaitIsBoundedAndCounted) {
  // Released now, the touchdown is at 1.5 s (rate 0.95 of its peak); with at most 0.5 s of
  // wait the zero at 2.5 s is out of reach, and the best is the wait's end (0.59 of it).
  TouchdownTimingParams p = enabled();
  p.max_wait_s = 0.5;
  TouchdownTimer timer(p);
  const TimingDecision d = timer.update(0.0, 1.5, window(0.0, deck_motion(0.0, 6.0)));
  EXPECT_TRUE(d.hold);
  EXPECT_NEAR(d.delay_s, 0.5, 1e-9);
  // The hold moved the touchdown 0.4 s later by t = 0.3: 0.1 s of the wait is left, and
  // once it is spent the guide goes.
  EXPECT_TRUE(timer.update(0.3, 1.6, window(0.3, deck_motion(0.3, 6.0))).hold);
  EXPECT_NEAR(timer.waited_s(), 0.4, 1e-9);
  EXPECT_NEAR(timer.wait_left_s(), 0.1, 1e-9);
  const TimingDecision last = timer.update(0.6, 1.5, window(0.6, deck_motion(0.6, 6.0)));
  EXPECT_FALSE(last.hold);
  EXPECT_TRUE(timer.released());
}

TEST(TouchdownTiming, HeaveVelocityCountsAsMuchAsTiltRate) {
  // Rolling as before and heaving 45 deg behind: the normalised cost sin^2(x) +
  // sin^2(x - pi/4) is least at x = pi/8 + k pi, at 2.81 s here, not at the roll rate's
  // zero of 2.5 s (where the heave velocity is 0.71 of its peak).
  TouchdownTimer timer(enabled());
  const auto pad = deck_motion(0.0, 6.0, 0.4);
  const TimingDecision d = timer.update(0.0, 1.0, window(0.0, pad));
  EXPECT_TRUE(d.hold);
  EXPECT_NEAR(d.t_touchdown_s, 2.8, 0.11);
}

TEST(TouchdownTiming, WithTheTiltItWaitsForTheLullBetweenTwoWaveGroups) {
  // Two rolls of 5 s and 4 s beat with a 20 s period; they cancel at t = 10 s. With the
  // tilt in the cost (tilt_weight) the deck is quietest there, angle and rate alike; on a
  // single sine the angle and rate terms sum to a constant and only the wait decides.
  const double w1 = 2.0 * std::numbers::pi / 5.0, w2 = 2.0 * std::numbers::pi / 4.0;
  std::vector<math::EulerState> pad;
  const double t0 = 8.0;
  for (int k = 0; (k + 1) * 0.1 <= 6.0 + 1e-9; ++k) {
    const double t = t0 + (k + 1) * 0.1;
    math::EulerState s;
    s.euler.x() = 0.1 * (std::sin(w1 * t) + std::sin(w2 * t));
    s.euler_rate.x() = 0.1 * (w1 * std::cos(w1 * t) + w2 * std::cos(w2 * t));
    pad.push_back(s);
  }
  TouchdownTimingParams p = enabled();
  p.wait_cost_per_s = 0.05;
  TouchdownTimer timer(p);
  const TimingDecision d = timer.update(t0, 0.5, window(t0, pad));
  EXPECT_TRUE(d.hold);
  EXPECT_NEAR(d.t_touchdown_s, 10.0, 0.6);
}

TEST(TouchdownTiming, DisabledOrWithoutAPredictionItNeverHolds) {
  TouchdownTimer off(TouchdownTimingParams{});
  const auto pad = deck_motion(0.0, 6.0);
  EXPECT_FALSE(off.update(0.0, 1.0, window(0.0, pad)).hold);
  TouchdownTimer timer(enabled());
  EXPECT_FALSE(timer.update(0.0, std::numeric_limits<double>::infinity(), window(0.0, pad)).hold);
  TouchdownTimer empty(enabled());
  EXPECT_FALSE(empty.update(0.0, 1.0, DeckMotionWindow{}).hold);
}

TEST(TouchdownTiming, InvalidParametersAreRejected) {
  TouchdownTimingParams p;
  p.max_wait_s = -1.0;
  EXPECT_THROW(TouchdownTimer{p}, std::invalid_argument);
  p = TouchdownTimingParams{};
  p.hold_feet_height_m = 0.0;
  EXPECT_THROW(TouchdownTimer{p}, std::invalid_argument);
  p = TouchdownTimingParams{};
  p.wait_cost_per_s = kNaN;
  EXPECT_THROW(TouchdownTimer{p}, std::invalid_argument);
}

}  // namespace
}  // namespace deckland::planner
