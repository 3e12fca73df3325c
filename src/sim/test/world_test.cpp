// The closed-loop world (DESIGN.md §10-11): complete landings in a calm and a Moderate
// sea, determinism, touchdown detection against the contact ground truth, failures.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

#include "deckland/sea/sea_state.hpp"
#include "deckland/sim/world.hpp"
#include "deckland/sim/world_surfaces.hpp"

namespace deckland::sim {
namespace {

using mission::State;

Scenario calm_scenario() {
  Scenario s;
  s.name = "calm-drift";
  s.waves = sea::sea_state_preset(sea::SeaState::kCalm);
  return s;
}

// The default scenario: drift in the paper's Moderate sea (A = 0.5 m, T = 5 s).
Scenario moderate_scenario() {
  Scenario s;
  EXPECT_DOUBLE_EQ(s.waves.amplitude_m, 0.5);
  EXPECT_DOUBLE_EQ(s.waves.period_s, 5.0);
  return s;
}

/// The states the run went through, in order (the first `from` and every `to`).
std::vector<State> state_sequence(const RunResult& r) {
  std::vector<State> seq;
  if (!r.events.empty()) seq.push_back(r.events.front().from);
  for (const EventRecord& e : r.events) seq.push_back(e.to);
  return seq;
}

/// True if `wanted` appears in `seq` in order (not necessarily contiguous).
bool is_subsequence(const std::vector<State>& wanted, const std::vector<State>& seq) {
  std::size_t i = 0;
  for (State s : seq) {
    if (i < wanted.size() && s == wanted[i]) ++i;
  }
  return i == wanted.size();
}

void expect_complete_landing(const RunResult& r) {
  EXPECT_TRUE(r.touchdown);
  EXPECT_TRUE(r.success) << "outcome " << to_string(r.outcome);
  EXPECT_EQ(r.outcome, Outcome::kSuccess);
  EXPECT_EQ(r.first_contact_surface, "deck");
  EXPECT_EQ(r.final_state, State::kLanded);
  const LandingMetrics& m = r.metrics;
  EXPECT_LT(m.position_error_m, 0.5);
  EXPECT_GE(m.position_error_m, 0.0);
  EXPECT_LT(m.vertical_impact_velocity_mps, 1.5);
  EXPECT_LT(m.horizontal_velocity_error_mps, 1.0);
  EXPECT_LT(std::abs(m.roll_error_deg), 15.0);
  EXPECT_LT(std::abs(m.pitch_error_deg), 15.0);
  EXPECT_LT(std::abs(m.yaw_error_deg), 10.0);
  EXPECT_GT(m.landing_duration_s, 1.0);
  EXPECT_LT(m.landing_duration_s, 30.0);
  EXPECT_GT(m.total_time_s, m.landing_duration_s);
  // The full phase sequence of Fig. 3, from Idle to Landed, with Landed the last state.
  const std::vector<State> seq = state_sequence(r);
  ASSERT_FALSE(seq.empty());
  EXPECT_EQ(seq.front(), State::kIdle);
  EXPECT_EQ(seq.back(), State::kLanded);
  EXPECT_TRUE(
      is_subsequence({State::kIdle, State::kGetAltitude, State::kApproach, State::kTracking,
                      State::kTrackingStable, State::kDescent, State::kFlare, State::kLanded},
                     seq));
  // Events are in time order and within the run.
  for (std::size_t i = 1; i < r.events.size(); ++i) {
    EXPECT_LE(r.events[i - 1].t_s, r.events[i].t_s);
  }
  EXPECT_LE(r.events.back().t_s, r.end_time_s);
  // The planner planned and the estimator saw the pad.
  EXPECT_GT(r.counters.plans, 100);
  EXPECT_GT(r.counters.apriltag_valid + r.counters.uvdar_valid, 10);
  EXPECT_GT(r.counters.link_sent, 0);
}

class WorldLanding : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    calm_ = new RunResult(run_landing(calm_scenario(), 11));
    moderate_ = new RunResult(run_landing(moderate_scenario(), 12));
  }
  static void TearDownTestSuite() {
    delete calm_;
    delete moderate_;
    calm_ = moderate_ = nullptr;
  }
  static RunResult* calm_;
  static RunResult* moderate_;
};
RunResult* WorldLanding::calm_ = nullptr;
RunResult* WorldLanding::moderate_ = nullptr;

TEST_F(WorldLanding, CalmSeaCompleteLanding) {
  expect_complete_landing(*calm_);
  // A flat sea: the deck hardly moves, so the attitude errors are small.
  EXPECT_LT(std::abs(calm_->metrics.roll_error_deg), 5.0);
  EXPECT_LT(std::abs(calm_->metrics.pitch_error_deg), 5.0);
}

TEST_F(WorldLanding, ModerateSeaCompleteLanding) {
  expect_complete_landing(*moderate_);
  // The estimator identified the waves from the boat's IMU history before the landing.
  EXPECT_GE(moderate_->counters.wave_identifications, 1);
}

TEST_F(WorldLanding, TouchdownDetectedShortlyAfterFirstContact) {
  for (const RunResult* r : {calm_, moderate_}) {
    ASSERT_TRUE(r->touchdown);
    ASSERT_TRUE(std::isfinite(r->touchdown_detected_time_s));
    const double delay = r->touchdown_detected_time_s - r->first_contact_time_s;
    // Never before the contact (no ground truth in the detector), and within the
    // detector's persistence plus a gear settling time.
    EXPECT_GE(delay, 0.0);
    EXPECT_LT(delay, 0.6);
    EXPECT_GE(r->landed_time_s, r->touchdown_detected_time_s);
    EXPECT_LT(r->landed_time_s - r->touchdown_detected_time_s, 0.05);  // next mission cycle
  }
}

// Several seeds of the Moderate sea against bounds near what they measure, not the success
// criterion's (issue 14): the touchdown errors, and the landing judged to its end.
TEST(WorldLandingSeeds, ModerateSeaErrorsNearTheMeasuredValues) {
  double sum_pos = 0.0, sum_roll2 = 0.0, sum_pitch2 = 0.0, max_pos = 0.0, max_impact = 0.0;
  int n = 0;
  for (const std::uint64_t seed : {41u, 42u, 43u, 44u}) {
    const RunResult r = run_landing(moderate_scenario(), seed);
    ASSERT_TRUE(r.success) << seed << " " << to_string(r.outcome);
    const LandingMetrics& m = r.metrics;
    sum_pos += m.position_error_m;
    max_pos = std::max(max_pos, m.position_error_m);
    sum_roll2 += m.roll_error_deg * m.roll_error_deg;
    sum_pitch2 += m.pitch_error_deg * m.pitch_error_deg;
    max_impact = std::max(max_impact, m.vertical_impact_velocity_mps);
    ++n;
    // Judged to the end: settled, nothing after the contact.
    EXPECT_TRUE(r.post_contact.judged) << seed;
    EXPECT_TRUE(r.post_contact.settled) << seed;
    EXPECT_EQ(r.post_contact.events, 0) << seed;
    EXPECT_LT(r.post_contact.max_bounce_m, 0.02) << seed;
    EXPECT_LT(r.post_contact.slide_m, 0.05) << seed;
    EXPECT_LT(r.post_contact.settle_time_s, 1.0) << seed;
  }
  // Measured (seeds 41-44): position mean 0.093 m, max 0.117 m; roll / pitch RMS 0.67 / 1.28
  // deg; impact max 0.57 m/s. The drift-moderate campaign's means are 0.100-0.112 m.
  EXPECT_LT(sum_pos / n, 0.15) << "mean position error";
  EXPECT_LT(max_pos, 0.2);
  EXPECT_LT(std::sqrt(sum_roll2 / n), 2.5);
  EXPECT_LT(std::sqrt(sum_pitch2 / n), 2.5);
  EXPECT_LT(max_impact, 0.8);
}

// Bitwise comparison of everything a RunResult holds that is a number.
bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}
void expect_identical(const RunResult& a, const RunResult& b) {
  EXPECT_EQ(a.touchdown, b.touchdown);
  EXPECT_EQ(a.success, b.success);
  EXPECT_EQ(a.outcome, b.outcome);
  const LandingMetrics &x = a.metrics, &y = b.metrics;
  for (auto [u, v] : {std::pair{x.position_error_m, y.position_error_m},
                      {x.horizontal_velocity_error_mps, y.horizontal_velocity_error_mps},
                      {x.vertical_impact_velocity_mps, y.vertical_impact_velocity_mps},
                      {x.roll_error_deg, y.roll_error_deg},
                      {x.pitch_error_deg, y.pitch_error_deg},
                      {x.yaw_error_deg, y.yaw_error_deg},
                      {x.landing_duration_s, y.landing_duration_s},
                      {x.total_time_s, y.total_time_s},
                      {a.first_contact_time_s, b.first_contact_time_s},
                      {a.touchdown_detected_time_s, b.touchdown_detected_time_s},
                      {a.end_time_s, b.end_time_s}}) {
    EXPECT_TRUE(same_bits(u, v)) << u << " vs " << v;
  }
  EXPECT_EQ(x.aborted_landings, y.aborted_landings);
  ASSERT_EQ(a.events.size(), b.events.size());
  for (std::size_t i = 0; i < a.events.size(); ++i) {
    EXPECT_TRUE(same_bits(a.events[i].t_s, b.events[i].t_s));
    EXPECT_EQ(a.events[i].to, b.events[i].to);
    EXPECT_EQ(a.events[i].reason, b.events[i].reason);
  }
  EXPECT_EQ(a.counters.plans, b.counters.plans);
  EXPECT_EQ(a.counters.link_lost, b.counters.link_lost);
  EXPECT_EQ(a.counters.estimator_gated, b.counters.estimator_gated);
}

TEST_F(WorldLanding, SameSeedIsBitwiseIdenticalDifferentSeedDiffers) {
  const RunResult again = run_landing(moderate_scenario(), 12);
  expect_identical(*moderate_, again);
  const RunResult other = run_landing(moderate_scenario(), 13);
  EXPECT_FALSE(same_bits(other.metrics.position_error_m, moderate_->metrics.position_error_m));
  EXPECT_FALSE(same_bits(other.first_contact_time_s, moderate_->first_contact_time_s));
}

TEST_F(WorldLanding, TheWaveIdentificationOnItsWorkerDoesNotDependOnTheThreads) {
  // The identification runs on a worker thread and is adopted at a fixed simulated delay
  // (onboard/identification_worker.hpp): run in the cycle's own thread at that time
  // instead, the landing is the same to the last bit. Inline in the estimator (before issue
  // 15 item 5) the frequencies arrive delay_s earlier, so the run differs.
  ASSERT_GT(moderate_->counters.wave_identifications, 2);
  Scenario s = moderate_scenario();
  s.identification.threaded = false;
  const RunResult unthreaded = run_landing(s, 12);
  expect_identical(*moderate_, unthreaded);
  EXPECT_EQ(unthreaded.counters.wave_identifications, moderate_->counters.wave_identifications);
  Scenario inline_id = moderate_scenario();
  inline_id.identification_on_worker = false;
  const RunResult in_cycle = run_landing(inline_id, 12);
  EXPECT_GT(in_cycle.counters.wave_identifications, 2);
  EXPECT_FALSE(same_bits(in_cycle.first_contact_time_s, moderate_->first_contact_time_s));
}

TEST(WorldFailure, BoatOutOfReachHitsTheTimeLimit) {
  Scenario s = moderate_scenario();
  s.uav_start.distance_m = 1500.0;  // 250 s at the 6 m/s approach speed
  s.time_limit_s = 15.0;
  const RunResult r = run_landing(s, 3);
  EXPECT_FALSE(r.success);
  EXPECT_FALSE(r.touchdown);
  EXPECT_EQ(r.outcome, Outcome::kTimeLimit);
  EXPECT_EQ(to_string(r.outcome), "time_limit");
  EXPECT_NEAR(r.end_time_s, 15.0, 1e-6);
  EXPECT_TRUE(std::isnan(r.metrics.position_error_m));
  EXPECT_EQ(r.final_state, State::kApproach);  // still on its way
}

TEST(WorldFailure, FeetInTheWaterIsAWaterContact) {
  // Hovering with the feet (0.15 m below the CoG) 5 cm under a calm sea surface.
  Scenario s = calm_scenario();
  s.uav_start.altitude_m = 0.1;
  const RunResult r = run_landing(s, 5);
  EXPECT_FALSE(r.success);
  EXPECT_FALSE(r.touchdown);
  EXPECT_EQ(r.outcome, Outcome::kWaterContact);
  EXPECT_EQ(to_string(r.outcome), "water_contact");
  EXPECT_EQ(r.first_contact_surface, "water");
  EXPECT_LT(r.end_time_s, 0.01);                            // at the first physics steps
  EXPECT_NEAR(r.end_time_s, r.first_contact_time_s, 1e-9);  // the run ends at the touch
}

TEST(WorldSurfacesTest, HullBoxTellsPadFromHull) {
  const usv::UsvParams boat{};
  const HullBox hull = HullBox::from_usv(boat);
  sea::WaveField calm = sea::WaveField::calm();
  WorldSurfaces surf(calm, boat);
  const Eigen::Vector3d p_pad(10.0, 5.0, 1.2);
  surf.set(0.0, p_pad, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(),
           Eigen::Vector3d::Zero());
  // On the pad surface (slightly compressed): not the hull.
  EXPECT_FALSE(hull.inside(p_pad + Eigen::Vector3d(0.5, 0.3, -0.003), surf.deck_plane(), true));
  // Off the pad but over the boat, below the deck surface: the hull.
  EXPECT_TRUE(hull.inside(p_pad + Eigen::Vector3d(2.0, 0.0, -0.05), surf.deck_plane(), true));
  EXPECT_TRUE(hull.inside(p_pad + Eigen::Vector3d(0.0, 1.1, -0.3), surf.deck_plane(), true));
  // Through the pad: the hull.
  EXPECT_TRUE(hull.inside(p_pad + Eigen::Vector3d(0.0, 0.0, -0.5), surf.deck_plane(), true));
  // Beside the boat or above the deck: nothing.
  EXPECT_FALSE(hull.inside(p_pad + Eigen::Vector3d(0.0, 2.0, -0.5), surf.deck_plane(), true));
  EXPECT_FALSE(hull.inside(p_pad + Eigen::Vector3d(2.0, 0.0, 0.05), surf.deck_plane(), true));
  // The water surface comes from the wave field.
  const SurfaceSample w = surf.water(Eigen::Vector3d(1.0, 2.0, 3.0));
  EXPECT_TRUE(w.exists);
  EXPECT_DOUBLE_EQ(w.point_w.z(), 0.0);
}

TEST(WorldScenario, InvalidRatesAreRejected) {
  Scenario s;
  s.rates.position_control_hz = 300.0;  // 3.33 physics steps
  EXPECT_THROW(s.validate(), std::invalid_argument);
  Scenario s2;
  s2.time_limit_s = -1.0;
  EXPECT_THROW(run_landing(s2, 1), std::invalid_argument);
}

}  // namespace
}  // namespace deckland::sim
