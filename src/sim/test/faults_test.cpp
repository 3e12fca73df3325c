// Injected faults (sim/faults.hpp): each type's effect on what it touches, its start (a time
// or a state's first entry) and end, the random parts per seed; the flight simulator's
// disturbance hook; and in the closed loop, that a world without faults is unchanged by the
// injector and that a landing made impossible ends in a safe hold.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "deckland/sim/faults.hpp"
#include "deckland/sim/uav_flight_sim.hpp"
#include "deckland/sim/world.hpp"

namespace deckland::sim {
namespace {

using mission::State;

FaultSpec spec(FaultType type, double start_s, double duration_s, double magnitude = kFaultNaN) {
  FaultSpec f;
  f.type = type;
  f.start_s = start_s;
  f.duration_s = duration_s;
  f.magnitude = magnitude;
  return f;
}

sensing::UsvGnssMeasurement gnss_at(double t) {
  sensing::UsvGnssMeasurement m;
  m.t_meas = m.t_arrival = t;
  m.valid = true;
  m.p_w_antenna = Eigen::Vector3d(1.0, 2.0, 3.0);
  return m;
}

TEST(Faults, GnssOutageDropsFixesOnlyInsideItsWindow) {
  FaultInjector f({spec(FaultType::kGnssOutage, 10.0, 5.0)}, 1);
  for (double t : {9.99, 15.0, 30.0}) {
    auto m = gnss_at(t);
    EXPECT_TRUE(f.apply(m)) << t;
    EXPECT_EQ(m.p_w_antenna, Eigen::Vector3d(1.0, 2.0, 3.0));
  }
  for (double t : {10.0, 12.0, 14.99}) {
    auto m = gnss_at(t);
    EXPECT_FALSE(f.apply(m)) << t;
  }
  EXPECT_EQ(f.active(12.0), 1u);
  EXPECT_EQ(f.active(16.0), 0u);
}

TEST(Faults, GnssJumpIsAHorizontalStepOfItsMagnitudeThenBack) {
  FaultInjector f({spec(FaultType::kGnssJump, 5.0, 10.0)}, 7);  // default 5 m
  auto before = gnss_at(4.0), during = gnss_at(6.0), again = gnss_at(14.0), after = gnss_at(15.0);
  f.apply(before), f.apply(during), f.apply(again), f.apply(after);
  const Eigen::Vector3d d = during.p_w_antenna - before.p_w_antenna;
  EXPECT_NEAR(d.head<2>().norm(), 5.0, 1e-12);
  EXPECT_DOUBLE_EQ(d.z(), 0.0);
  EXPECT_EQ(again.p_w_antenna, during.p_w_antenna);  // one direction for the whole jump
  EXPECT_EQ(after.p_w_antenna, before.p_w_antenna);
  // The direction is drawn per seed.
  FaultInjector g({spec(FaultType::kGnssJump, 5.0, 10.0)}, 8);
  auto other = gnss_at(6.0);
  g.apply(other);
  EXPECT_GT((other.p_w_antenna - during.p_w_antenna).norm(), 1e-6);
}

TEST(Faults, StateTriggeredFaultStartsAtTheFirstEntryOnly) {
  FaultSpec s = spec(FaultType::kLinkOutage, 0.5, 2.0);
  s.on_state = State::kDescent;
  FaultInjector f({s}, 1);
  f.update(10.0, State::kTracking);
  EXPECT_FALSE(f.link_down(11.0));
  EXPECT_FALSE(f.records()[0].started);
  f.update(20.0, State::kDescent);
  EXPECT_TRUE(f.records()[0].started);
  EXPECT_DOUBLE_EQ(f.records()[0].t_start_s, 20.5);
  EXPECT_DOUBLE_EQ(f.records()[0].t_end_s, 22.5);
  EXPECT_FALSE(f.link_down(20.4));
  EXPECT_TRUE(f.link_down(21.0));
  EXPECT_FALSE(f.link_down(22.5));
  // A second Descent does not restart it.
  f.update(30.0, State::kTracking);
  f.update(40.0, State::kDescent);
  EXPECT_DOUBLE_EQ(f.records()[0].t_start_s, 20.5);
  EXPECT_FALSE(f.link_down(41.0));
}

TEST(Faults, LatencySpikeAddsItsMagnitude) {
  FaultInjector f({spec(FaultType::kLinkLatency, 1.0, 2.0, 0.5)}, 1);
  EXPECT_DOUBLE_EQ(f.extra_latency_s(0.9), 0.0);
  EXPECT_DOUBLE_EQ(f.extra_latency_s(1.5), 0.5);
  EXPECT_DOUBLE_EQ(f.extra_latency_s(3.0), 0.0);
}

sensing::UsvImuMeasurement imu_at(double t, double roll) {
  sensing::UsvImuMeasurement m;
  m.t_meas = m.t_arrival = t;
  m.valid = true;
  m.euler_w_b = Eigen::Vector3d(roll, 0.0, 0.0);
  m.q_w_b = Eigen::Quaterniond(Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
  m.omega_b = Eigen::Vector3d(0.1 * roll, 0.0, 0.0);
  return m;
}

TEST(Faults, FrozenImuRepeatsItsLastSampleWithFreshStamps) {
  FaultInjector f({spec(FaultType::kUsvImuFrozen, 1.0, 1.0)}, 1);
  auto a = imu_at(0.9, 0.05);
  ASSERT_TRUE(f.apply(a));
  auto b = imu_at(1.2, 0.2);
  ASSERT_TRUE(f.apply(b));
  EXPECT_DOUBLE_EQ(b.euler_w_b.x(), 0.05);  // the value of 0.9 s
  EXPECT_DOUBLE_EQ(b.omega_b.x(), 0.005);
  EXPECT_DOUBLE_EQ(b.t_meas, 1.2);  // but the stamp of now
  auto c = imu_at(2.1, 0.3);
  ASSERT_TRUE(f.apply(c));
  EXPECT_DOUBLE_EQ(c.euler_w_b.x(), 0.3);  // thawed
}

TEST(Faults, NanImuStreamStillSendsButEveryValueIsNan) {
  FaultInjector f({spec(FaultType::kUsvImuNan, 0.0, 1.0)}, 1);
  auto m = imu_at(0.5, 0.1);
  ASSERT_TRUE(f.apply(m));
  EXPECT_TRUE(m.valid);
  EXPECT_TRUE(m.euler_w_b.array().isNaN().all());
  EXPECT_TRUE(std::isnan(m.q_w_b.w()));
  EXPECT_TRUE(m.omega_b.array().isNaN().all());
}

sensing::AprilTagMeasurement tag_at(double t) {
  sensing::AprilTagMeasurement m;
  m.t_meas = m.t_arrival = t;
  m.valid = true;
  m.R_k_pad = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  m.R_w_pad = Eigen::AngleAxisd(-0.2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  m.p_k_pad = Eigen::Vector3d(0.1, -0.2, 4.0);
  m.p_w_pad = Eigen::Vector3d(10.0, 5.0, 1.0);
  return m;
}

TEST(Faults, TagOutliersHitTheirFractionAtTheirDistanceConsistentlyInBothFrames) {
  FaultSpec s = spec(FaultType::kTagOutliers, 0.0, kFaultInf, 2.0);
  s.probability = 0.2;
  FaultInjector f({s}, 3);
  const auto clean = tag_at(0.0);
  const Eigen::Matrix3d R_w_k = clean.R_w_pad * clean.R_k_pad.transpose();
  int outliers = 0;
  const int n = 5000;
  for (int i = 0; i < n; ++i) {
    auto m = tag_at(0.01 * i);
    ASSERT_TRUE(f.apply(m));
    const Eigen::Vector3d d_w = m.p_w_pad - clean.p_w_pad;
    if (d_w.norm() < 1e-12) continue;
    ++outliers;
    EXPECT_NEAR(d_w.norm(), 2.0, 1e-9);
    EXPECT_NEAR(d_w.z(), 0.0, 1e-12);
    EXPECT_LT((R_w_k * (m.p_k_pad - clean.p_k_pad) - d_w).norm(), 1e-9);
  }
  // Binomial(5000, 0.2): 1000 +- 28 (1 sigma); 5 sigma either way.
  EXPECT_NEAR(outliers, 1000, 140);
}

TEST(Faults, OcclusionsHideTheirSensors) {
  FaultInjector tag_only({spec(FaultType::kTagOcclusion, 0.0, 3.0)}, 1);
  FaultInjector both({spec(FaultType::kVisualOcclusion, 0.0, kFaultInf)}, 1);
  auto t1 = tag_at(1.0), t2 = tag_at(1.0), t3 = tag_at(3.5);
  sensing::UvdarMeasurement u;
  u.t_meas = 100.0;
  EXPECT_FALSE(tag_only.apply(t1));
  EXPECT_TRUE(tag_only.apply(t3));
  EXPECT_TRUE(tag_only.apply(u));
  EXPECT_FALSE(both.apply(t2));
  EXPECT_FALSE(both.apply(u));
}

TEST(Faults, OdometryJumpMovesThePositionOnly) {
  FaultInjector f({spec(FaultType::kOdometryJump, 2.0, kFaultInf, 0.5)}, 1);
  sensing::UavOdometry m;
  m.valid = true;
  m.t_meas = 3.0;
  m.p_w_c = Eigen::Vector3d(1.0, 1.0, 5.0);
  m.v_w_c = Eigen::Vector3d(0.2, 0.0, 0.0);
  f.apply(m);
  EXPECT_NEAR((m.p_w_c - Eigen::Vector3d(1.0, 1.0, 5.0)).norm(), 0.5, 1e-12);
  EXPECT_EQ(m.v_w_c, Eigen::Vector3d(0.2, 0.0, 0.0));
}

TEST(Faults, WindMeanAndRotorScale) {
  FaultSpec w = spec(FaultType::kWind, 1.0, kFaultInf, 8.0);
  w.direction_rad = std::numbers::pi / 2.0;
  FaultSpec r = spec(FaultType::kRotorWeak, 0.0, kFaultInf, 0.8);
  r.rotor = 2;
  FaultInjector f({w, r}, 5);
  EXPECT_EQ(f.step_wind(0.5, 0.001), Eigen::Vector3d::Zero());  // not yet
  // The gusts are a 20 s Gauss-Markov process: over 2000 s the mean is 8 m/s toward +y to
  // within a few sigma of the mean's 3 m/s * sqrt(2 * 20 / 2000) = 0.42 m/s.
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  const int n = 200000;
  for (int i = 0; i < n; ++i) sum += f.step_wind(1.0 + 0.01 * i, 0.01);
  const Eigen::Vector3d mean = sum / n;
  EXPECT_NEAR(mean.y(), 8.0, 1.5);
  EXPECT_NEAR(mean.x(), 0.0, 1.5);
  EXPECT_EQ(f.rotor_thrust_scale(3.0), Eigen::Vector4d(1.0, 1.0, 0.8, 1.0));
}

TEST(Faults, InvalidSpecsAreRejectedByName) {
  EXPECT_THROW(FaultInjector({spec(FaultType::kGnssOutage, 0.0, 1.0, 3.0)}, 1),
               std::invalid_argument);  // no magnitude for an outage
  EXPECT_THROW(FaultInjector({spec(FaultType::kRotorWeak, 0.0, 1.0, 1.5)}, 1),
               std::invalid_argument);
  EXPECT_THROW(FaultInjector({spec(FaultType::kGnssJump, -1.0, 1.0)}, 1), std::invalid_argument);
  EXPECT_THROW(FaultInjector({spec(FaultType::kGnssJump, 0.0, 0.0)}, 1), std::invalid_argument);
  try {
    Scenario s;
    s.faults = {spec(FaultType::kLinkOutage, 0.0, 1.0), spec(FaultType::kWind, 0.0, 1.0, 99.0)};
    s.validate();
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("Scenario.faults[1].magnitude"), std::string::npos)
        << e.what();
  }
}

TEST(Faults, WeakRotorTorquesTheAirframe) {
  UavFlightSim uav;
  const UavBodyState hover = uav.hover_state(Eigen::Vector3d(0, 0, 10));
  uav.reset(hover);
  RotorCommand cmd;
  cmd.omega_radps.setConstant(uav.hover_omega_radps());
  PlaneSurfaces none;
  none.deck_plane.enabled = false;
  none.water_enabled = false;
  uav.set_disturbance(Eigen::Vector3d::Zero(), Eigen::Vector4d(0.8, 1.0, 1.0, 1.0));
  for (int i = 0; i < 200; ++i) uav.step(cmd, none);  // 0.2 s
  // Open loop: the airframe rolls or pitches away from the weak rotor, and sinks (5 % of the
  // thrust lost: 0.49 m/s^2, about -0.1 m/s after 0.2 s).
  EXPECT_GT(uav.state().omega_b.head<2>().norm(), 0.1);
  EXPECT_LT(uav.state().v_w.z(), -0.05);
}

// --- closed loop -------------------------------------------------------------------------

TEST(FaultsWorld, AFaultThatNeverStartsChangesNothing) {
  Scenario s;
  const RunResult clean = run_landing(s, 21);
  FaultSpec never = spec(FaultType::kBoatTurn, 0.0, kFaultInf, 1.0);
  never.on_state = State::kClimb;  // this run never climbs
  s.faults = {never};
  const RunResult with = run_landing(s, 21);
  ASSERT_EQ(with.faults.size(), 1u);
  EXPECT_FALSE(with.faults[0].started);
  EXPECT_EQ(with.outcome, clean.outcome);
  EXPECT_EQ(with.metrics.position_error_m, clean.metrics.position_error_m);
  EXPECT_EQ(with.first_contact_time_s, clean.first_contact_time_s);
  EXPECT_EQ(with.counters.plans, clean.counters.plans);
}

TEST(FaultsWorld, BlindForGoodFromTheDescentEndsInASafeHold) {
  Scenario s;
  FaultSpec blind = spec(FaultType::kVisualOcclusion, 0.0, kFaultInf);
  blind.on_state = State::kDescent;
  s.faults = {blind};
  const RunResult r = run_landing(s, 22);
  EXPECT_EQ(r.outcome, Outcome::kSafeAbort) << to_string(r.outcome);
  EXPECT_FALSE(r.success);
  EXPECT_FALSE(r.touchdown);
  EXPECT_EQ(r.first_contact_surface, "none");
  EXPECT_EQ(r.final_state, State::kAborted);
  ASSERT_TRUE(r.faults[0].started);
  EXPECT_GT(r.counters.fault_dropped, 0);
  // The descent fell back, the mission gave up over the boat, and both with the fault on.
  ASSERT_GE(r.aborts.size(), 2u);
  EXPECT_EQ(r.aborts.front().event.from, State::kDescent);
  EXPECT_EQ(r.aborts.back().event.to, State::kAborted);
  EXPECT_EQ(r.aborts.back().event.reason, mission::Reason::kUsvNotFound);
  for (const AbortRecord& a : r.aborts) EXPECT_EQ(a.active_faults, 1u);
  // The hold lasted its time (the run ends there).
  EXPECT_NEAR(r.end_time_s - r.aborted_time_s, s.abort_hold_s, 0.01);
}

}  // namespace
}  // namespace deckland::sim
