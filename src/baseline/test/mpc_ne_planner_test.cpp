// The MPC-NE planner driver: states, statuses, heading, and the landing cost's behaviour on a
// synthetic deck (waits while the predicted tilt is large, lands when it is quiescent).
#include "deckland/baseline/mpc_ne_planner.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>

namespace deckland::baseline {
namespace {

using mission::State;
constexpr double kPi = std::numbers::pi;

/// A deck at (5, 3), heave z(t), roll(t), constant pitch, yaw 1.2, known exactly.
struct SyntheticDeck {
  std::function<double(double)> z = [](double) { return 0.5; };
  std::function<double(double)> roll = [](double) { return 0.0; };
  double pitch = 0.0;

  planner::DeckPrediction predict(double t0) const {
    planner::DeckPrediction d;
    d.t0_s = t0;
    d.valid = true;
    for (int k = 0; k < planner::kPredictionSamples; ++k) {
      const double t = t0 + k * mpc::kStepS;
      math::EulerState& p = d.pad[static_cast<std::size_t>(k)];
      p.p_w = Eigen::Vector3d(5.0, 3.0, z(t));
      p.v_w = Eigen::Vector3d(0.0, 0.0, (z(t + 1e-4) - z(t - 1e-4)) / 2e-4);
      p.euler = Eigen::Vector3d(roll(t), pitch, 1.2);
      d.position_cov_trace_m2[static_cast<std::size_t>(k)] = 0.01;
    }
    return d;
  }
};

planner::UavPlanState uav_at(double t, const Eigen::Vector3d& p, double yaw = 0.0) {
  planner::UavPlanState u;
  u.t_s = t;
  u.x.p_w = p;
  u.x.euler = Eigen::Vector3d(0.0, 0.0, yaw);
  return u;
}

/// The plan's state at t + dt as the next UAV state (the point-mass model as the plant).
planner::UavPlanState advance(const MpcNePlanner& pl, double t_next) {
  PointMassState x;
  Eigen::Vector4d u;
  EXPECT_TRUE(pl.mpc().plan_state_at(t_next, x, u));
  planner::UavPlanState s;
  s.t_s = t_next;
  s.x.p_w = x.p_w;
  s.x.v_w = x.v_w;
  s.x.euler = Eigen::Vector3d(0.0, 0.0, x.heading);
  s.x.euler_rate = Eigen::Vector3d(0.0, 0.0, x.heading_rate);
  return s;
}

struct LandingRun {
  double touchdown_t = -1.0;  ///< first time the feet reach the deck [s]
  double min_feet_before = 1e9;
  double tilt_at_touchdown = 0.0;
  double vz_rel_at_touchdown = 0.0;
};

/// Lands from 4 m above the deck (LANDING state from t = 0), 50 Hz planning, perfect plant.
LandingRun land(const SyntheticDeck& deck, double duration_s, double t_start = 0.0) {
  MpcNePlanner pl;
  const double g = pl.params().landing_gear_height_m;
  planner::UavPlanState uav = uav_at(t_start, Eigen::Vector3d(5.0, 3.0, deck.z(t_start) + 4.0 + g));
  LandingRun run;
  for (double t = t_start; t < t_start + duration_s; t += 0.02) {
    const MpcNePlanOutput& out = pl.update(uav, State::kDescent, deck.predict(t));
    EXPECT_EQ(out.status, planner::PlanStatus::kPlanned);
    uav = advance(pl, t + 0.02);
    const double feet = uav.x.p_w.z() - g - deck.z(t + 0.02);
    if (feet <= 0.0) {
      run.touchdown_t = t + 0.02;
      run.tilt_at_touchdown = std::hypot(deck.roll(t + 0.02), deck.pitch);
      run.vz_rel_at_touchdown = uav.x.v_w.z() - deck.predict(t + 0.02).pad[0].v_w.z();
      return run;
    }
    run.min_feet_before = std::min(run.min_feet_before, feet);
  }
  return run;
}

TEST(MpcNePlanner, StatesAndStatuses) {
  MpcNePlanner pl;
  SyntheticDeck deck;
  const auto d = deck.predict(0.0);
  for (State s : {State::kIdle, State::kGetAltitude, State::kApproach, State::kClimb,
                  State::kLanded, State::kAborted}) {
    EXPECT_EQ(pl.update(uav_at(0.0, {5, 3, 8}), s, d).status, planner::PlanStatus::kNotPlanning);
  }
  EXPECT_EQ(pl.update(uav_at(0.0, {5, 3, 8}), State::kTracking, planner::DeckPrediction{}).status,
            planner::PlanStatus::kNoPrediction);
  planner::UavPlanState bad = uav_at(0.0, {5, 3, 8});
  bad.x.v_w.x() = std::nan("");
  EXPECT_EQ(pl.update(bad, State::kTracking, d).status, planner::PlanStatus::kInvalidInput);
  EXPECT_EQ(pl.update(uav_at(std::nan(""), {5, 3, 8}), State::kTracking, d).status,
            planner::PlanStatus::kInvalidInput);
  planner::DeckPrediction nan_deck = d;
  nan_deck.pad[4].p_w.z() = std::nan("");
  EXPECT_EQ(pl.update(uav_at(0.0, {5, 3, 8}), State::kTracking, nan_deck).status,
            planner::PlanStatus::kNoPrediction);
  const MpcNePlanOutput& ok = pl.update(uav_at(0.0, {5, 3, 8}), State::kTracking, d);
  EXPECT_EQ(ok.status, planner::PlanStatus::kPlanned);
  EXPECT_EQ(ok.trajectory.size, mpc::kHorizon);
  EXPECT_FALSE(ok.reference.landing_cost);
  EXPECT_EQ(pl.update(uav_at(0.01, {5, 3, 8}), State::kTracking, d).status,
            planner::PlanStatus::kNotDue);
  EXPECT_EQ(pl.update(uav_at(0.02, {5, 3, 8}), State::kTracking, d).status,
            planner::PlanStatus::kPlanned);
  // A state change plans at once; the landing states switch the landing cost on.
  const MpcNePlanOutput& land_out = pl.update(uav_at(0.03, {5, 3, 8}), State::kFlare, d);
  EXPECT_EQ(land_out.status, planner::PlanStatus::kPlanned);
  EXPECT_TRUE(land_out.reference.landing_cost);
}

// FOLLOW holds h_t above the deck at the pad's x, y, with the heading the UAV had (no yaw
// alignment with the deck's 1.2 rad).
TEST(MpcNePlanner, FollowHoldsTrackingAltitudeWithoutYawAlignment) {
  MpcNePlanner pl;
  SyntheticDeck deck;
  deck.z = [](double t) { return 0.5 + 0.5 * std::sin(2.0 * kPi * 0.2 * t); };
  planner::UavPlanState uav = uav_at(0.0, Eigen::Vector3d(2.0, 1.0, 8.0), 0.4);
  for (double t = 0.0; t < 15.0; t += 0.02) {
    ASSERT_EQ(pl.update(uav, State::kTrackingStable, deck.predict(t)).status,
              planner::PlanStatus::kPlanned);
    uav = advance(pl, t + 0.02);
  }
  // z reference: the current deck height + 7 m (it follows the heave slowly).
  EXPECT_NEAR(uav.x.p_w.x(), 5.0, 0.01);
  EXPECT_NEAR(uav.x.p_w.y(), 3.0, 0.01);
  EXPECT_NEAR(uav.x.p_w.z(), 0.5 + 7.0, 0.7);
  EXPECT_NEAR(uav.x.euler.z(), 0.4, 1e-6);
  for (const auto& s : pl.last().trajectory.samples) EXPECT_NEAR(s.heading, 0.4, 1e-6);
}

// Quiescent deck: the UAV descends and touches down.
TEST(MpcNePlanner, LandsOnAQuiescentDeck) {
  SyntheticDeck deck;
  deck.roll = [](double) { return 0.5 * kPi / 180.0; };
  const LandingRun run = land(deck, 15.0);
  ASSERT_GT(run.touchdown_t, 0.0) << "no touchdown";
  EXPECT_LT(run.touchdown_t, 6.0);  // 4 m at <= 1.5 m/s plus the flare
  EXPECT_LE(std::abs(run.vz_rel_at_touchdown), 1.5 + 1e-6);
}

// A deck predicted tilted by 8 deg all along: the landing cost holds the UAV above the deck.
TEST(MpcNePlanner, WaitsWhileTheDeckIsTilted) {
  SyntheticDeck deck;
  deck.roll = [](double) { return 8.0 * kPi / 180.0; };
  const LandingRun run = land(deck, 20.0);
  EXPECT_LT(run.touchdown_t, 0.0) << "touched down at " << run.touchdown_t;
  EXPECT_GT(run.min_feet_before, 0.2);
  // 3.5 deg is still "tilted" (above the ~3.1 deg balance of the defaults).
  SyntheticDeck three;
  three.roll = [](double) { return 3.5 * kPi / 180.0; };
  EXPECT_LT(land(three, 20.0).touchdown_t, 0.0);
}

// A rolling deck on a heaving sea: the UAV waits through the tilted part of the cycle and
// touches down near a zero crossing of the roll. Slow: 10 deg, 10 s period, 0.3 m heave at
// 8 s; fast: 8 deg and 0.6 m heave, both at 5 s (a quiescent window of about 0.3 s).
TEST(MpcNePlanner, LandsInTheQuiescentWindowOfARollingDeck) {
  SyntheticDeck fast;
  fast.roll = [](double t) { return 8.0 * kPi / 180.0 * std::sin(2.0 * kPi * 0.2 * t); };
  fast.z = [](double t) { return 0.4 + 0.6 * std::sin(2.0 * kPi * 0.2 * t + 1.0); };
  const LandingRun fast_run = land(fast, 20.0, 0.5);
  ASSERT_GT(fast_run.touchdown_t, 0.0) << "no touchdown";
  EXPECT_LT(fast_run.tilt_at_touchdown, 4.0 * kPi / 180.0)
      << "touchdown at " << fast_run.touchdown_t << " s with tilt " << fast_run.tilt_at_touchdown;

  SyntheticDeck deck;
  deck.roll = [](double t) { return 10.0 * kPi / 180.0 * std::sin(2.0 * kPi * 0.1 * t); };
  deck.z = [](double t) { return 0.4 + 0.3 * std::sin(2.0 * kPi * 0.125 * t); };
  // Start at t = 0.5 s: roll rising; the next quiescent window is around t = 5 s.
  const LandingRun run = land(deck, 20.0, 0.5);
  ASSERT_GT(run.touchdown_t, 0.0) << "no touchdown";
  EXPECT_GT(run.touchdown_t, 3.5);
  EXPECT_LT(run.tilt_at_touchdown, 4.0 * kPi / 180.0)
      << "touchdown at " << run.touchdown_t << " s with tilt " << run.tilt_at_touchdown;
  EXPECT_GT(run.min_feet_before, 0.0);
  // Without the landing cost the same run touches down much earlier, on a tilted deck.
  MpcNePlannerParams no_lc;
  no_lc.mpc.alpha_landing = 0.0;
  // Without the closing limit either: it slows the descent toward the rising deck, which
  // here happens to delay the touchdown into the same quiet window.
  no_lc.max_closing_mps = 0.0;
  MpcNePlanner pl(no_lc);
  const double g = no_lc.landing_gear_height_m;
  planner::UavPlanState uav = uav_at(0.5, Eigen::Vector3d(5.0, 3.0, deck.z(0.5) + 4.0 + g));
  double t_down = -1.0;
  for (double t = 0.5; t < 20.0 && t_down < 0.0; t += 0.02) {
    pl.update(uav, State::kDescent, deck.predict(t));
    uav = advance(pl, t + 0.02);
    if (uav.x.p_w.z() - g - deck.z(t + 0.02) <= 0.0) t_down = t + 0.02;
  }
  ASSERT_GT(t_down, 0.0);
  EXPECT_LT(t_down, run.touchdown_t - 0.5);
  EXPECT_GT(std::abs(deck.roll(t_down)), 4.0 * kPi / 180.0);
}

}  // namespace
}  // namespace deckland::baseline
