// The on-board pilots as a host sees them (onboard/pilot.hpp): what add() does with each
// kind of measurement, the cycle's statuses, the counters, and the state machine and
// planner driven through cycle() alone.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "deckland/math/rotation.hpp"
#include "deckland/onboard/faa_pilot.hpp"
#include "deckland/onboard/ne_pilot.hpp"

namespace deckland::onboard {
namespace {

using mission::State;

sensing::UavOdometry odometry(double t, const Eigen::Vector3d& p,
                              const math::EulerState& x = math::EulerState{}) {
  sensing::UavOdometry o;
  o.t_meas = o.t_arrival = t;
  o.valid = true;
  o.status = sensing::MeasurementStatus::kOk;
  o.p_w_c = p;
  o.euler_w_c = x.euler;
  o.R_w_c = math::rotation_from_euler(x.euler);
  o.v_w_c = x.v_w;
  o.omega_c = math::body_rate_from_euler_rate(x.euler, x.euler_rate);
  return o;
}

sensing::UsvGnssMeasurement gnss(double t, const Eigen::Vector3d& p_pad, const Eigen::Vector3d& r) {
  sensing::UsvGnssMeasurement g;
  g.t_meas = t - 0.05;
  g.t_arrival = t;
  g.valid = true;
  g.status = sensing::MeasurementStatus::kOk;
  g.p_w_antenna = p_pad;
  g.r_b_antenna = r;
  g.cov_p_w = Eigen::Matrix3d::Identity() * 0.09;
  return g;
}

sensing::UsvImuMeasurement imu(double t) {
  sensing::UsvImuMeasurement m;
  m.t_meas = t - 0.05;
  m.t_arrival = t;
  m.valid = true;
  m.status = sensing::MeasurementStatus::kOk;
  m.euler_w_b.setZero();
  m.q_w_b.setIdentity();
  m.cov_att_w = Eigen::Matrix3d::Identity() * 1e-4;
  m.omega_b.setZero();
  m.cov_omega_b = Eigen::Matrix3d::Identity() * 1e-5;
  return m;
}

sensing::AprilTagMeasurement tag(double t, const Eigen::Vector3d& p_pad) {
  sensing::AprilTagMeasurement a;
  a.t_meas = t - 0.06;
  a.t_arrival = t;
  a.valid = true;
  a.status = sensing::MeasurementStatus::kOk;
  a.p_w_pad = p_pad;
  a.R_w_pad.setIdentity();
  a.euler_w_pad.setZero();
  a.cov_w = sensing::Matrix6d::Identity() * 1e-3;
  return a;
}

TEST(Pilot, StatusesBeforeAndWithoutOdometry) {
  FaaPilot pilot{FaaPilotParams{}};
  EXPECT_EQ(pilot.cycle({kNaN, true, true}).status, CycleStatus::kInvalidTime);
  const CycleOutput& out = pilot.cycle({1.0, true, true});
  EXPECT_EQ(out.status, CycleStatus::kNoOdometry);
  EXPECT_EQ(out.state, State::kIdle);  // no link, no odometry: the UAV is not ready
  EXPECT_EQ(out.trajectory, nullptr);
  EXPECT_FALSE(out.deck_prediction_valid);
  EXPECT_EQ(pilot.cycle({0.5, true, true}).status, CycleStatus::kTimeWentBackwards);
}

TEST(Pilot, RejectsInvalidAndNonFiniteOdometryAndCountsIt) {
  FaaPilot pilot{FaaPilotParams{}};
  sensing::UavOdometry o = odometry(0.0, Eigen::Vector3d(0, 0, 10));
  o.valid = false;
  EXPECT_EQ(pilot.add(o), AddStatus::kRejected);
  o = odometry(0.0, Eigen::Vector3d(0, 0, kNaN));
  EXPECT_EQ(pilot.add(o), AddStatus::kRejected);
  EXPECT_EQ(pilot.counters().odometry_rejected, 2);
  EXPECT_EQ(pilot.add(odometry(0.0, Eigen::Vector3d(0, 0, 10))), AddStatus::kAccepted);
  EXPECT_EQ(pilot.cycle({0.0, true, true}).status, CycleStatus::kOk);
  EXPECT_EQ(pilot.add(RangeReturn{kNaN, true, 1.0}), AddStatus::kRejected);
  EXPECT_EQ(pilot.add(RangeReturn{0.1, true, kNaN}), AddStatus::kRejected);
  EXPECT_EQ(pilot.add(RangeReturn{0.1, false, kNaN}), AddStatus::kAccepted);  // no return
}

TEST(Pilot, NeUsesTheTagOnlyAndFliesMpcNesFlare) {
  NePilot ne{NePilotParams{}};
  const Eigen::Vector3d pad(5.0, 2.0, 0.6);
  const Eigen::Vector3d r_b_pad(0, 0, 1);
  EXPECT_EQ(ne.add(gnss(1.0, pad, r_b_pad)), AddStatus::kUnused);
  EXPECT_EQ(ne.add(imu(1.0)), AddStatus::kUnused);
  EXPECT_EQ(ne.add(sensing::UvdarMeasurement{}), AddStatus::kUnused);
  EXPECT_EQ(ne.add(sensing::AprilTagMeasurement{}), AddStatus::kRejected);  // invalid
  EXPECT_EQ(ne.add(tag(1.0, pad)), AddStatus::kAccepted);
  EXPECT_DOUBLE_EQ(ne.t_last_visual_s(), 1.0);
  const PilotCounters c = ne.counters();
  EXPECT_EQ(c.apriltag_valid, 1);
  EXPECT_EQ(c.estimator_accepted, 1);
  EXPECT_EQ(c.estimator_add_rejected, 1);
  EXPECT_DOUBLE_EQ(ne.landing_profile().flare_height_m, NePilot::kFlareHeight_m);
  EXPECT_DOUBLE_EQ(FaaPilot{FaaPilotParams{}}.landing_profile().flare_height_m,
                   mission::LandingProfile{}.flare_height_m);
}

TEST(Pilot, FaaRejectsUnusableMeasurementsAtAdd) {
  FaaPilot pilot{FaaPilotParams{}};
  sensing::UsvGnssMeasurement g = gnss(1.0, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  EXPECT_EQ(pilot.add(g), AddStatus::kRejected);  // before any IMU attitude: not initialised
  EXPECT_EQ(pilot.add(imu(1.0)), AddStatus::kRejected);
  g.cov_p_w(0, 0) = kNaN;
  EXPECT_EQ(pilot.add(g), AddStatus::kRejected);
  EXPECT_DOUBLE_EQ(pilot.t_last_link_s(), 1.0);  // the link is alive, whatever the content
  EXPECT_EQ(pilot.counters().estimator_add_rejected, 3);
}

// A still boat, its GNSS, AHRS and tag, and a UAV that is wherever the last plan puts it:
// through cycle() alone the mission goes from Idle to Descent, and the plans follow the
// landing profile's h_t above the pad.
TEST(Pilot, FaaFliesTheMissionFromIdleToTheDescentOnAStillBoat) {
  FaaPilotParams params;
  const Eigen::Vector3d r_b_pad = params.estimator.r_b_pad;
  const Eigen::Vector3d pad(4.0, -3.0, 0.6);
  Eigen::Vector3d uav(0.0, 0.0, 8.0);
  math::EulerState state{};  // the ideal tracker's attitude, velocity and rates
  params.pilot.landing.approach_altitude_m = uav.z();
  FaaPilot pilot(params);
  State reached = State::kIdle;
  bool planned = false;
  mpc::Trajectory plan{};
  for (int k = 0; k < 50 * 60 && reached != State::kDescent; ++k) {
    const double t = 0.02 * k;
    if (k % 5 == 0) pilot.add(gnss(t, pad, r_b_pad));
    pilot.add(imu(t));
    if (plan.valid()) {
      const auto& s = plan.samples;
      int i = 0;
      while (i + 2 < plan.size && s[static_cast<std::size_t>(i + 1)].t <= t) ++i;
      const auto& a = s[static_cast<std::size_t>(i)];
      const auto& b = s[static_cast<std::size_t>(i + 1)];
      const double u = std::clamp((t - a.t) / (b.t - a.t), 0.0, 1.0);
      uav = (1 - u) * a.p_w + u * b.p_w;
      state.v_w = (1 - u) * a.v_w + u * b.v_w;
      state.euler = (1 - u) * a.euler + u * b.euler;
      state.euler_rate = (1 - u) * a.euler_rate + u * b.euler_rate;
    }
    pilot.add(odometry(t, uav, state));
    if (k % 3 == 0 && (uav - pad).z() > 1.3) pilot.add(tag(t, pad));
    const CycleOutput& out = pilot.cycle({t, true, true});
    ASSERT_EQ(out.status, CycleStatus::kOk) << t;
    if (out.trajectory != nullptr) {
      plan = *out.trajectory;
      planned = true;
      EXPECT_TRUE(std::isfinite(out.solve_us));
    }
    reached = out.state;

    if (reached == State::kTrackingStable) {
      EXPECT_NEAR(uav.z() - pad.z(), mission::LandingProfile{}.tracking_altitude_m, 1.0);
    }
  }
  EXPECT_TRUE(planned);
  EXPECT_EQ(reached, State::kDescent) << "ended in " << mission::to_string(reached);
  EXPECT_LT((uav - pad).head<2>().norm(), 0.5);  // within the landing radius
  const PilotCounters c = pilot.counters();
  EXPECT_GT(c.plans, 50);
  EXPECT_EQ(c.plan_fallbacks, 0);
  EXPECT_GT(c.apriltag_valid, 10);
  EXPECT_GT(c.estimator_accepted, 100);
  EXPECT_TRUE(pilot.deck_prediction().valid);
  EXPECT_LT((pilot.deck_prediction().pad[0].p_w - pad).norm(), 0.2);
}

}  // namespace
}  // namespace deckland::onboard
