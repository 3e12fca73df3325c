#include "deckland/planner/trajectory_generator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "deckland/math/rotation.hpp"

namespace deckland::planner {
namespace {

using mission::State;
namespace idx = math::idx;

/// A pad heaving 1 m at 5 s period, rolling 5 deg at 6 s, moving +x at 1.5 m/s.
DeckPrediction wavy_deck(double t0) {
  DeckPrediction d;
  d.t0_s = t0;
  d.valid = true;
  const double wz = 2 * std::numbers::pi / 5.0, wr = 2 * std::numbers::pi / 6.0;
  const double roll_amp = 5.0 * std::numbers::pi / 180.0;
  for (int k = 0; k < kPredictionSamples; ++k) {
    const double t = t0 + k * mpc::kStepS;
    math::EulerState& p = d.pad[static_cast<std::size_t>(k)];
    p.p_w = Eigen::Vector3d(1.5 * t, 0.0, 1.0 * std::sin(wz * t));
    p.v_w = Eigen::Vector3d(1.5, 0.0, wz * std::cos(wz * t));
    p.euler = Eigen::Vector3d(roll_amp * std::sin(wr * t), 0.0, 0.3);
    p.euler_rate = Eigen::Vector3d(roll_amp * wr * std::cos(wr * t), 0.0, 0.0);
    d.position_cov_trace_m2[static_cast<std::size_t>(k)] = 0.01;
  }
  return d;
}

class PlannerTest : public ::testing::Test {
 protected:
  PlannerParams params_{};
  mission::LandingProfile profile_{};
  TrajectoryGenerator gen_{params_, profile_, mpc::MpcParams{}, uav::UavParams{}};

  /// The parameters of the paper's reference (§4.3), without the tilt-consistent alignment.
  PlannerParams paper_params() const {
    PlannerParams p = params_;
    p.tilt_consistent_reference = false;
    return p;
  }
  /// A UAV `height` above the pad centre at time t, descending at v_fa relative to the deck.
  UavPlanState flaring_uav(const DeckPrediction& deck, double t, double height) const {
    UavPlanState uav;
    uav.t_s = t;
    uav.x.p_w = deck.at(t).p_w + Eigen::Vector3d(0, 0, height);
    uav.x.v_w = deck.at(t).v_w - Eigen::Vector3d(0, 0, profile_.flare_approach_velocity_mps);
    return uav;
  }
};

TEST_F(PlannerTest, DescentReferenceKeepsTheRelativeVerticalVelocity) {
  const double t = 3.0;
  const DeckPrediction deck = wavy_deck(t);
  UavPlanState uav;
  uav.t_s = t;
  uav.x.p_w = deck.at(t).p_w + Eigen::Vector3d(0.2, 0.1, 3.4);
  // Already descending at v_la relative to the deck (the guide starts at the UAV's speed).
  uav.x.v_w = deck.at(t).v_w - Eigen::Vector3d(0, 0, profile_.landing_approach_velocity_mps);
  std::array<math::Vector12, mpc::kHorizon> ref{};
  ASSERT_TRUE(gen_.build_reference(uav, State::kDescent, deck, ref));
  const double h0 = gen_.feet_height_above_deck(uav.x, deck.at(t));
  for (int i = 0; i < mpc::kHorizon; ++i) {
    const double tk = (i + 1) * mpc::kStepS;
    const math::EulerState pad = deck.at(t + tk);
    const auto& r = ref[static_cast<std::size_t>(i)];
    // v_la down to the flare height (0.8 m), then v_fa: h0 = 3.25 m reaches it after 2.45 s,
    // beyond this horizon, so the whole horizon runs at v_la.
    EXPECT_NEAR(r(idx::kZ) - pad.p_w.z() - params_.landing_gear_height_m, h0 - 1.0 * tk, 1e-9);
    EXPECT_NEAR(r(idx::kVz) - pad.v_w.z(), -profile_.landing_approach_velocity_mps, 1e-12);
    EXPECT_NEAR(r(idx::kX), pad.p_w.x(), 1e-12);
    EXPECT_NEAR(r(idx::kVx), 1.5, 1e-12);
    EXPECT_NEAR(r(idx::kYaw), 0.3, 1e-12);
  }
}

TEST_F(PlannerTest, DescentGuideSlowsToTheFlareSpeedBelowTheFlareHeight) {
  const double t = 1.0;
  const DeckPrediction deck = wavy_deck(t);
  UavPlanState uav;
  uav.t_s = t;
  uav.x.p_w = deck.at(t).p_w + Eigen::Vector3d(0, 0, 1.65);  // feet 1.5 m above the deck
  uav.x.v_w = deck.at(t).v_w - Eigen::Vector3d(0, 0, profile_.landing_approach_velocity_mps);
  std::array<math::Vector12, mpc::kHorizon> ref{};
  ASSERT_TRUE(gen_.build_reference(uav, State::kDescent, deck, ref));
  double h_prev = gen_.feet_height_above_deck(uav.x, deck.at(t));
  double v_prev = -profile_.landing_approach_velocity_mps;
  bool slowed = false;
  for (int i = 0; i < mpc::kHorizon; ++i) {
    const math::EulerState pad = deck.at(t + (i + 1) * mpc::kStepS);
    const auto& r = ref[static_cast<std::size_t>(i)];
    const double h = r(idx::kZ) - pad.p_w.z() - params_.landing_gear_height_m;
    const double v = r(idx::kVz) - pad.v_w.z();  // the guide's rate relative to the deck
    // At v_la above the flare height; below it toward v_fa at no more than guide_accel.
    if (h_prev > profile_.flare_height_m + 1e-9) {
      EXPECT_NEAR(v, -profile_.landing_approach_velocity_mps, 1e-9) << i;
    } else {
      EXPECT_GE(v, v_prev - 1e-9) << i;
      EXPECT_LE(v - v_prev, profile_.guide_accel_mps2 * mpc::kStepS + 1e-9) << i;
      slowed = slowed || std::abs(v + profile_.flare_approach_velocity_mps) < 1e-9;
    }
    EXPECT_NEAR(h, h_prev + 0.5 * (v_prev + v) * mpc::kStepS, 1e-6) << i;
    h_prev = h;
    v_prev = v;
  }
  EXPECT_TRUE(slowed) << "the guide reaches v_fa within the horizon";
}

TEST_F(PlannerTest, FlareReferenceIsTheFullPadStateAlongItsNormal) {
  const TrajectoryGenerator gen(paper_params(), profile_, mpc::MpcParams{}, uav::UavParams{});
  const double t = 7.3;
  const DeckPrediction deck = wavy_deck(t);
  const UavPlanState uav = flaring_uav(deck, t, 0.6);
  std::array<math::Vector12, mpc::kHorizon> ref{};
  ASSERT_TRUE(gen.build_reference(uav, State::kFlare, deck, ref));
  const double h0 = gen.feet_height_above_deck(uav.x, deck.at(t));
  for (int i = 0; i < mpc::kHorizon; ++i) {
    const double tk = (i + 1) * mpc::kStepS;
    const math::EulerState pad = deck.at(t + tk);
    const auto& r = ref[static_cast<std::size_t>(i)];
    EXPECT_NEAR((r.segment<3>(idx::kRoll) - pad.euler).norm(), 0.0, 1e-12);
    EXPECT_NEAR((r.segment<3>(idx::kRollRate) - pad.euler_rate).norm(), 0.0, 1e-12);
    // The reference point lies on the pad normal, floored below the deck.
    const Eigen::Vector3d n = math::rotation_from_euler(pad.euler).col(2);
    const Eigen::Vector3d off = r.segment<3>(idx::kX) - pad.p_w;
    EXPECT_NEAR(off.cross(n).norm(), 0.0, 1e-9);
    const double along = off.dot(n) - params_.landing_gear_height_m;
    EXPECT_NEAR(along,
                std::max(h0 - profile_.flare_approach_velocity_mps * tk, -params_.flare_floor_m),
                1e-9);
  }
}

TEST_F(PlannerTest, AlignedFlareReferenceMeetsThePadAtTheGuidesTouchdown) {
  const TrajectoryGenerator gen_paper(paper_params(), profile_, mpc::MpcParams{}, uav::UavParams{});
  const double t = 7.3;
  const DeckPrediction deck = wavy_deck(t);
  const UavPlanState uav = flaring_uav(deck, t, 0.62);  // feet 0.47 m up: 0.94 s to go
  std::array<math::Vector12, mpc::kHorizon> aligned{}, pad{};
  ASSERT_TRUE(gen_.build_reference(uav, State::kFlare, deck, aligned));
  ASSERT_TRUE(gen_paper.build_reference(uav, State::kFlare, deck, pad));
  const double h0 = gen_.feet_height_above_deck(uav.x, deck.at(t));
  const int k_td =
      static_cast<int>(std::ceil(h0 / profile_.flare_approach_velocity_mps / mpc::kStepS)) - 1;
  ASSERT_GT(k_td, 5);
  ASSERT_LT(k_td, mpc::kHorizon);
  for (int i = 0; i < mpc::kHorizon; ++i) {
    const auto& a = aligned[static_cast<std::size_t>(i)];
    const auto& p = pad[static_cast<std::size_t>(i)];
    EXPECT_EQ(a(idx::kZ), p(idx::kZ));
    EXPECT_EQ(a(idx::kYaw), p(idx::kYaw));
    if (i >= k_td) {
      EXPECT_NEAR((a - p).norm(), 0.0, 1e-12) << "stage " << i;
    }
  }
  // Before touchdown the alignment shifts the reference (the deck rolls in wavy_deck).
  EXPECT_GT((aligned[0] - pad[0]).segment<2>(idx::kX).norm(), 1e-3);
}

TEST_F(PlannerTest, FaaSwitchOnlyChangesTheFlareWeights) {
  PlannerParams no_faa = params_;
  no_faa.faa = false;
  TrajectoryGenerator gen2(no_faa, profile_, mpc::MpcParams{}, uav::UavParams{});
  EXPECT_TRUE(gen_.weights_for(State::kFlare).has_faa());
  EXPECT_FALSE(gen2.weights_for(State::kFlare).has_faa());
  EXPECT_EQ(gen2.weights_for(State::kFlare).at(0.0), gen_.weights_for(State::kFlare).at(10.0));
  EXPECT_EQ(gen2.weights_for(State::kTracking).at(0.0), gen_.weights_for(State::kTracking).at(0.0));
}

TEST_F(PlannerTest, RatesAreTenHertzInNavigationAndFiftyInFollow) {
  const DeckPrediction deck = wavy_deck(0.0);
  UavPlanState uav;
  uav.x.p_w = Eigen::Vector3d(-30, 5, 10);
  int nav_plans = 0, follow_plans = 0;
  for (int i = 0; i < 100; ++i) {  // 1 s at 100 Hz
    uav.t_s = 0.01 * i;
    const auto& out = gen_.update(uav, State::kApproach, wavy_deck(uav.t_s));
    // A planning cycle: solved, or stopped at the real-time cap with the fallback plan.
    nav_plans += out.status == PlanStatus::kPlanned || out.status == PlanStatus::kFallback ? 1 : 0;
  }
  for (int i = 100; i < 200; ++i) {
    uav.t_s = 0.01 * i;
    const auto& out = gen_.update(uav, State::kTracking, wavy_deck(uav.t_s));
    follow_plans +=
        out.status == PlanStatus::kPlanned || out.status == PlanStatus::kFallback ? 1 : 0;
  }
  EXPECT_NEAR(nav_plans, 10, 1);
  EXPECT_NEAR(follow_plans, 50, 1);
  (void)deck;
}

TEST_F(PlannerTest, StatusForIdleNaNAndMissingPrediction) {
  UavPlanState uav;
  uav.t_s = 1.0;
  uav.x.p_w = Eigen::Vector3d(0, 0, 5);
  EXPECT_EQ(gen_.update(uav, State::kIdle, wavy_deck(1.0)).status, PlanStatus::kNotPlanning);
  DeckPrediction none;
  EXPECT_EQ(gen_.update(uav, State::kTracking, none).status, PlanStatus::kNoPrediction);
  // Get altitude needs no deck.
  EXPECT_EQ(gen_.update(uav, State::kGetAltitude, none).status, PlanStatus::kPlanned);
  uav.t_s = 2.0;
  uav.x.p_w.x() = std::nan("");
  EXPECT_EQ(gen_.update(uav, State::kGetAltitude, none).status, PlanStatus::kInvalidInput);
}

TEST_F(PlannerTest, GeometryOfFeetHeightAndOverPad) {
  math::EulerState pad;
  pad.p_w = Eigen::Vector3d(10, 0, 1);
  pad.euler = Eigen::Vector3d(0.1, 0, std::numbers::pi / 2);  // pad x along world y
  math::EulerState uav;
  uav.p_w = Eigen::Vector3d(10, 0, 3);
  EXPECT_NEAR(gen_.feet_height_above_deck(uav, pad), 2.0 - params_.landing_gear_height_m, 1e-12);
  uav.p_w = Eigen::Vector3d(10, 2.2, 3);  // 2.2 m along the pad's length: inside 1.25 + 1
  EXPECT_TRUE(gen_.over_pad(uav, pad));
  uav.p_w = Eigen::Vector3d(12.0, 0, 3);  // 2 m across the pad's width: outside 0.85 + 1
  EXPECT_FALSE(gen_.over_pad(uav, pad));
}

/// Closed loop with perfect tracking: the UAV follows each plan's sample at the next
/// planner tick. In FOLLOW it must settle at h_t above the moving pad, and in Descent
/// it must close on the deck at about v_la.
TEST_F(PlannerTest, PerfectTrackingFollowsThenDescendsOntoTheMovingPad) {
  UavPlanState uav;
  uav.t_s = 0.0;
  uav.x.p_w = Eigen::Vector3d(-3, 2, 8);
  const double dt = 0.02;
  auto advance = [&](const PlanOutput& out) {
    const auto& tr = out.mpc.trajectory;
    ASSERT_GE(tr.size, 2);
    const double w = dt / mpc::kStepS;
    const auto& a = tr.samples[0];
    const auto& b = tr.samples[1];
    uav.x.p_w = (1 - w) * a.p_w + w * b.p_w;
    uav.x.v_w = (1 - w) * a.v_w + w * b.v_w;
    uav.x.euler = (1 - w) * a.euler + w * b.euler;
    uav.x.euler_rate = (1 - w) * a.euler_rate + w * b.euler_rate;
    uav.t_s += dt;
  };
  for (int i = 0; i < 500; ++i) {  // 10 s of FOLLOW
    const auto& out = gen_.update(uav, State::kTracking, wavy_deck(uav.t_s));
    ASSERT_EQ(out.status, PlanStatus::kPlanned) << i;
    advance(out);
  }
  const math::EulerState pad = wavy_deck(uav.t_s).pad[0];
  EXPECT_NEAR((uav.x.p_w - pad.p_w).head<2>().norm(), 0.0, 0.3);
  EXPECT_NEAR(uav.x.v_w.x(), 1.5, 0.3);
  EXPECT_NEAR(math::wrap_angle(uav.x.euler.z() - 0.3), 0.0, 0.05);
  // Descent: the feet close on the deck at v_la.
  const double h_start = gen_.feet_height_above_deck(uav.x, wavy_deck(uav.t_s).pad[0]);
  const double t_start = uav.t_s;
  for (int i = 0; i < 100; ++i) {  // 2 s
    const auto& out = gen_.update(uav, State::kDescent, wavy_deck(uav.t_s));
    ASSERT_EQ(out.status, PlanStatus::kPlanned) << i;
    advance(out);
  }
  const double h_end = gen_.feet_height_above_deck(uav.x, wavy_deck(uav.t_s).pad[0]);
  const double closing = (h_start - h_end) / (uav.t_s - t_start);
  EXPECT_NEAR(closing, profile_.landing_approach_velocity_mps, 0.35);
}

}  // namespace
}  // namespace deckland::planner
