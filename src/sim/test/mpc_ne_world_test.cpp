// The MPC-NE baseline in the closed-loop world (onboard/ne_pilot.hpp, issue 5): a complete
// landing in a calm sea, its state sequence and the identification wait, and what its
// estimator sees (the AprilTag only).
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "deckland/sea/sea_state.hpp"
#include "deckland/sim/world.hpp"

namespace deckland::sim {
namespace {

using mission::State;

Scenario calm_mpc_ne() {
  Scenario s;
  s.name = "calm-mpc-ne";
  s.method = Method::kMpcNe;
  s.start_phase = StartPhase::kFollow;
  s.waves = sea::sea_state_preset(sea::SeaState::kCalm);
  // The first descent waits for NeIntegrationParams::min_observation_s (60 s) of tag data.
  s.time_limit_s = 100.0;
  return s;
}

double first_event_time(const RunResult& r, State to) {
  for (const EventRecord& e : r.events) {
    if (e.to == to) return e.t_s;
  }
  return kNaN;
}

TEST(MpcNeWorld, LandsInACalmSea) {
  const Scenario s = calm_mpc_ne();
  const RunResult r = run_landing(s, 7);
  EXPECT_TRUE(r.touchdown);
  EXPECT_TRUE(r.success) << "outcome " << to_string(r.outcome);
  EXPECT_EQ(r.first_contact_surface, "deck");
  EXPECT_EQ(r.final_state, State::kLanded);
  const LandingMetrics& m = r.metrics;
  EXPECT_GE(m.position_error_m, 0.0);
  // MPC-NE holds the pad's x, y at the last tag while the boat drifts (issue 14): measured
  // 0.52, 0.48, 0.40, 0.57, 0.41 m over seeds 7-11 (2026-12-22).
  EXPECT_LT(m.position_error_m, 0.7);
  EXPECT_GT(m.vertical_impact_velocity_mps, 0.0);  // it closes on the deck
  EXPECT_LT(m.vertical_impact_velocity_mps, 1.5);
  EXPECT_LT(m.horizontal_velocity_error_mps, 1.0);
  EXPECT_LT(std::abs(m.roll_error_deg), 15.0);
  EXPECT_LT(std::abs(m.pitch_error_deg), 15.0);
  EXPECT_EQ(m.aborted_landings, 0);
  // The descent from h_t = 7 m: at most 1.5 m/s down (the point-mass bound), so > 4 s.
  EXPECT_GT(m.landing_duration_s, 7.0 / s.mpc_ne.planner.mpc.max_descent_mps - 0.5);
  EXPECT_LT(m.landing_duration_s, 30.0);

  // The state sequence of a landing-only run, through the same machine as our method.
  std::vector<State> seq;
  for (const EventRecord& e : r.events) seq.push_back(e.to);
  const std::vector<State> wanted{State::kTracking, State::kTrackingStable, State::kDescent,
                                  State::kFlare, State::kLanded};
  std::size_t i = 0;
  for (State st : seq) {
    if (i < wanted.size() && st == wanted[i]) ++i;
  }
  EXPECT_EQ(i, wanted.size());

  // No descent before the waves were identified: the first FFT needs min_fill_s of tag
  // data, and the tag is first seen after t = 0 (no boat history for MPC-NE).
  const double t_descent = first_event_time(r, State::kDescent);
  EXPECT_GE(t_descent, s.mpc_ne.deck.min_fill_s);
  EXPECT_GE(t_descent, s.mpc_ne.integration.min_observation_s);
  EXPECT_NEAR(m.landing_duration_s, r.first_contact_time_s - t_descent, 1e-9);
  EXPECT_GE(r.counters.wave_identifications, 1);

  // What it used: AprilTag detections only, planned by its own planner.
  EXPECT_GT(r.counters.apriltag_valid, 100);
  EXPECT_EQ(r.counters.uvdar_valid, 0);
  EXPECT_EQ(r.counters.estimator_accepted, r.counters.apriltag_valid);
  EXPECT_GT(r.counters.plans, 1000);
  EXPECT_EQ(r.counters.plan_invalid_input, 0);
}

TEST(MpcNeWorld, DeterministicPerSeed) {
  Scenario s = calm_mpc_ne();
  s.time_limit_s = 25.0;
  const RunResult a = run_landing(s, 3);
  const RunResult b = run_landing(s, 3);
  EXPECT_EQ(a.events.size(), b.events.size());
  EXPECT_EQ(a.counters.plans, b.counters.plans);
  EXPECT_EQ(a.counters.apriltag_valid, b.counters.apriltag_valid);
  EXPECT_EQ(a.end_time_s, b.end_time_s);
}

TEST(MpcNeWorld, NeverDescendsWithoutTheTag) {
  // A detector that never detects (the tag needs 1e6 px): our method would still have the
  // GNSS over the link and UVDAR, MPC-NE has nothing, so it must not start a landing.
  Scenario s = calm_mpc_ne();
  s.apriltag.min_tag_px = 1e6;
  s.time_limit_s = 30.0;
  const RunResult r = run_landing(s, 5);
  EXPECT_FALSE(r.touchdown);
  EXPECT_EQ(r.outcome, Outcome::kTimeLimit);
  EXPECT_EQ(r.counters.apriltag_valid, 0);
  EXPECT_EQ(r.counters.wave_identifications, 0);
  EXPECT_TRUE(std::isnan(first_event_time(r, State::kDescent)));
  EXPECT_TRUE(std::isnan(first_event_time(r, State::kTracking)));
}

TEST(MpcNeWorld, NeedsAFollowStart) {
  Scenario s = calm_mpc_ne();
  s.start_phase = StartPhase::kFull;
  EXPECT_THROW(s.validate(), std::invalid_argument);
  EXPECT_THROW(World(s, 1), std::invalid_argument);
}

}  // namespace
}  // namespace deckland::sim
