// The facade's conversions, checks and the whole message path without ROS: a SimHost whose
// exchange feeds a Stack in the same process lands as `deckland simulate` does.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <Eigen/Geometry>

#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

#include "convert.hpp"
#include "deckland/math/rotation.hpp"
#include "deckland/ros_facade/facade.hpp"

namespace deckland::ros_facade {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string scenario(const std::string& rel) {
  return std::string(DECKLAND_SOURCE_DIR) + "/" + rel;
}

detail::Context context() {
  Config c;
  detail::Context ctx(c);
  // A white position part (0 in the default odometry model) so that the frame covariance the
  // messages cannot carry is rebuilt from something.
  ctx.odometry_white_position_m = 0.02;
  return ctx;
}

sensing::UavOdometry odometry(double t) {
  sensing::UavOdometry o;
  o.t_meas = o.t_arrival = t;
  o.valid = true;
  o.status = sensing::MeasurementStatus::kOk;
  o.p_w_c = {1.0, -2.0, 5.0};
  o.euler_w_c = {0.05, -0.1, 0.7};
  o.R_w_c = math::rotation_from_euler(o.euler_w_c);
  o.v_w_c = {0.3, 0.1, -0.5};
  o.omega_c = {0.01, -0.02, 0.03};
  o.cov_pose_w = sensing::Matrix6d::Identity() * 1e-3;
  o.cov_pose_frame_w = o.cov_pose_w;
  o.cov_pose_frame_w.diagonal().head<3>().setConstant(0.02 * 0.02);
  o.cov_v_w = Eigen::Matrix3d::Identity() * 4e-4;
  return o;
}

TEST(RosFacadeConvert, OdometryRoundTripsThroughItsMessage) {
  const detail::Context c = context();
  const sensing::UavOdometry o = odometry(10.0);
  sensing::UavOdometry back;
  ASSERT_EQ(detail::to_library(c, detail::to_message(c, o), 10.005, back), Verdict::kAccepted);
  EXPECT_LT((back.p_w_c - o.p_w_c).norm(), 1e-12);
  EXPECT_LT((back.R_w_c - o.R_w_c).norm(), 1e-12);
  EXPECT_LT((back.euler_w_c - o.euler_w_c).norm(), 1e-12);
  EXPECT_LT((back.v_w_c - o.v_w_c).norm(), 1e-12);
  EXPECT_LT((back.cov_pose_frame_w - o.cov_pose_frame_w).norm(), 1e-15);
  EXPECT_LT((back.cov_v_w - o.cov_v_w).norm(), 1e-15);
  EXPECT_DOUBLE_EQ(back.t_meas, 10.0);
  EXPECT_DOUBLE_EQ(back.t_arrival, 10.005);
}

TEST(RosFacadeConvert, GnssFixRoundTripsThroughTheLocalEnuPlane) {
  const detail::Context c = context();
  sensing::UsvGnssMeasurement g;
  g.t_meas = 3.0;
  g.valid = true;
  g.p_w_antenna = {123.4, -56.7, 1.2};
  g.cov_p_w = Eigen::Vector3d(0.2, 0.2, 0.7).asDiagonal();
  g.has_velocity = true;
  g.v_w_antenna = {0.3, -0.2, 0.05};
  g.cov_v_w = Eigen::Matrix3d::Identity() * 0.01;
  const TwistWithCovariance vel = detail::velocity_message(c, g);
  sensing::UsvGnssMeasurement back;
  ASSERT_EQ(detail::to_library(c, detail::to_message(c, g), &vel, 3.1, back), Verdict::kAccepted);
  EXPECT_LT((back.p_w_antenna - g.p_w_antenna).norm(), 1e-6);
  EXPECT_TRUE(back.has_velocity);
  EXPECT_LT((back.v_w_antenna - g.v_w_antenna).norm(), 1e-12);
  EXPECT_LT((back.cov_p_w - g.cov_p_w).norm(), 1e-15);
}

TEST(RosFacadeConvert, AprilTagIsPlacedInTheWorldWithTheOdometry) {
  const detail::Context c = context();
  sensing::AprilTagMeasurement m;
  m.t_meas = 2.0;
  m.valid = true;
  m.p_k_pad = {0.1, -0.2, 3.0};
  m.R_k_pad = math::rotation_from_euler(Eigen::Vector3d(0.02, 0.03, 1.0));
  m.cov_k = sensing::Matrix6d::Identity() * 1e-4;
  const sensing::UavOdometry o = odometry(2.0);
  sensing::AprilTagMeasurement expected = m;
  sensing::compose_with_odometry(o, c.apriltag_mount, m.p_k_pad, m.R_k_pad, m.cov_k,
                                 expected.p_w_pad, expected.R_w_pad, expected.cov_w);
  sensing::AprilTagMeasurement back;
  ASSERT_EQ(detail::to_library(c, detail::to_message(c, m), o, 2.1, back), Verdict::kAccepted);
  EXPECT_LT((back.p_w_pad - expected.p_w_pad).norm(), 1e-12);
  EXPECT_LT((back.R_w_pad - expected.R_w_pad).norm(), 1e-12);
  EXPECT_LT((back.cov_w - expected.cov_w).norm(), 1e-15);
}

TEST(RosFacadeConvert, UvdarKeepsItsYawOnlyWhenItHasOne) {
  const detail::Context c = context();
  sensing::UvdarMeasurement u;
  u.t_meas = 1.0;
  u.valid = true;
  u.p_w_pad = {4.0, 5.0, 0.5};
  u.cov_p_w = Eigen::Matrix3d::Identity() * 0.04;
  u.has_yaw = true;
  u.yaw_w_pad = -2.5;
  u.var_yaw = 0.01;
  sensing::UvdarMeasurement back;
  ASSERT_EQ(detail::to_library(c, detail::to_message(c, u), 1.0, back), Verdict::kAccepted);
  EXPECT_TRUE(back.has_yaw);
  EXPECT_NEAR(back.yaw_w_pad, -2.5, 1e-12);
  u.has_yaw = false;
  ASSERT_EQ(detail::to_library(c, detail::to_message(c, u), 1.0, back), Verdict::kAccepted);
  EXPECT_FALSE(back.has_yaw);
}

TEST(RosFacadeConvert, RangeBeyondTheSensorIsNoReturn) {
  const detail::Context c = context();
  onboard::RangeReturn r{5.0, false, kNaN};
  onboard::RangeReturn back;
  ASSERT_EQ(detail::to_library(c, detail::to_message(c, r, 0.05, 40.0), 5.0, back),
            Verdict::kAccepted);
  EXPECT_FALSE(back.valid);
  r = {5.0, true, 2.5};
  ASSERT_EQ(detail::to_library(c, detail::to_message(c, r, 0.05, 40.0), 5.0, back),
            Verdict::kAccepted);
  EXPECT_TRUE(back.valid);
  EXPECT_DOUBLE_EQ(back.distance_m, 2.5);
}

// The faults of ros_bad_messages, one by one, on the odometry.
TEST(RosFacadeConvert, EachBadOdometryGetsItsOwnVerdict) {
  const detail::Context c = context();
  const Odometry good = detail::to_message(c, odometry(10.0));
  sensing::UavOdometry out;
  Odometry m = good;
  m.position.x = kNaN;
  EXPECT_EQ(detail::to_library(c, m, 10.0, out), Verdict::kNonFinite);
  m = good;
  m.header.frame_id = "map";
  EXPECT_EQ(detail::to_library(c, m, 10.0, out), Verdict::kWrongFrame);
  m = good;
  m.child_frame_id = "base_link";
  EXPECT_EQ(detail::to_library(c, m, 10.0, out), Verdict::kWrongFrame);
  EXPECT_EQ(detail::to_library(c, good, 9.0, out), Verdict::kFromFuture);
  EXPECT_EQ(detail::to_library(c, good, 20.0, out), Verdict::kTooOld);
  m = good;
  m.pose_covariance.fill(0.0);
  EXPECT_EQ(detail::to_library(c, m, 10.0, out), Verdict::kBadCovariance);
  m = good;
  m.orientation = {0.0, 0.0, 0.0, 2.0};
  EXPECT_EQ(detail::to_library(c, m, 10.0, out), Verdict::kInvalid);
  EXPECT_EQ(detail::to_library(c, good, 10.0, out), Verdict::kAccepted);
}

TEST(RosFacadeConvert, BadGnssImuAndTagsAreRefused) {
  const detail::Context c = context();
  NavSatFix f;
  f.header = {1.0, c.frames.usv_body};
  f.latitude_deg = 50.0;
  f.longitude_deg = 14.0;
  f.position_covariance = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  f.position_covariance_type = 3;
  sensing::UsvGnssMeasurement g;
  EXPECT_EQ(detail::to_library(c, f, nullptr, 1.0, g), Verdict::kAccepted);
  f.status = -1;
  EXPECT_EQ(detail::to_library(c, f, nullptr, 1.0, g), Verdict::kInvalid);
  f.status = 0;
  f.position_covariance_type = 0;
  EXPECT_EQ(detail::to_library(c, f, nullptr, 1.0, g), Verdict::kBadCovariance);
  Imu i;
  i.header = {1.0, c.frames.usv_body};
  i.orientation_covariance = {1e-4, 0, 0, 0, 1e-4, 0, 0, 0, 1e-4};
  i.angular_velocity_covariance = i.orientation_covariance;
  i.linear_acceleration_covariance[0] = -1.0;
  sensing::UsvImuMeasurement im;
  EXPECT_EQ(detail::to_library(c, i, 1.0, im), Verdict::kAccepted);
  EXPECT_FALSE(im.has_specific_force);
  i.angular_velocity.y = kNaN;
  EXPECT_EQ(detail::to_library(c, i, 1.0, im), Verdict::kNonFinite);
  PoseWithCovariance tag;
  tag.header = {1.0, c.frames.camera};
  tag.covariance.fill(0.0);
  for (int k = 0; k < 6; ++k) tag.covariance[static_cast<std::size_t>(7 * k)] = 1e-4;
  EXPECT_EQ(detail::check_apriltag(c, tag, 1.0), Verdict::kAccepted);
  tag.covariance[1] = 5e-5;  // not symmetric
  EXPECT_EQ(detail::check_apriltag(c, tag, 1.0), Verdict::kBadCovariance);
}

TEST(RosFacadeStack, ABadKeyNamesTheFileTheKeyAndTheValue) {
  Config c;
  c.scenario_path = scenario("scenarios/paper/drift-moderate.yaml");
  c.overrides = {"sea.amplitude_m=-1"};
  try {
    Stack s(c);
    FAIL() << "accepted a negative amplitude";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("sea.amplitude_m"), std::string::npos) << what;
    EXPECT_NE(what.find("expected"), std::string::npos) << what;
    EXPECT_NE(what.find("-1"), std::string::npos) << what;
  }
  c.overrides = {"no_such_key=1"};
  EXPECT_THROW(Stack{c}, std::runtime_error);
}

TEST(RosFacadeStack, CycleTimesAreCheckedAndCounted) {
  Config c;
  c.scenario_path = scenario("scenarios/paper/drift-moderate.yaml");
  Stack s(c);
  EXPECT_EQ(s.method(), "mpc-faa");
  EXPECT_DOUBLE_EQ(s.cycle_rate_hz(), 50.0);
  EXPECT_EQ(s.cycle(10.0, false, false).status, "no_odometry");
  EXPECT_EQ(s.cycle(9.0, false, false).status, "time_went_backwards");
  EXPECT_EQ(s.cycle(kNaN, false, false).status, "invalid_time");
  Odometry m = detail::to_message(context(), odometry(10.0));
  m.position.z = kNaN;
  EXPECT_EQ(s.add_uav_odometry(m, 10.0), Verdict::kNonFinite);
  EXPECT_EQ(s.verdict_counts()[static_cast<std::size_t>(Verdict::kNonFinite)], 1);
}

TEST(RosFacadeStack, AClockJumpRestartsTheOnBoardStack) {
  Config c;
  c.scenario_path = scenario("scenarios/paper/drift-moderate.yaml");
  Stack s(c);
  EXPECT_FALSE(s.cycle(10.0, false, false).restarted);
  EXPECT_EQ(s.cycle(9.0, false, false).status, "time_went_backwards");  // within the limit
  EXPECT_FALSE(s.cycle(10.0 + c.max_clock_jump_s, false, false).restarted);
  ASSERT_EQ(s.add_uav_odometry(detail::to_message(context(), odometry(15.0)), 15.0),
            Verdict::kAccepted);
  EXPECT_EQ(s.cycle(15.01, false, false).status, "ok");
  // A day later (a wall clock set by NTP): a fresh stack, without the odometry queued
  // before the jump.
  ASSERT_EQ(s.add_uav_odometry(detail::to_message(context(), odometry(15.02)), 15.02),
            Verdict::kAccepted);
  const CycleResult& r = s.cycle(86400.0, false, false);
  EXPECT_TRUE(r.restarted);
  EXPECT_EQ(r.restarts, 1);
  EXPECT_EQ(r.status, "no_odometry");
  EXPECT_FALSE(s.cycle(86400.02, false, false).restarted);
  // Back to the start (a restarted sim clock): a fresh stack again, not a stack that ignores
  // every cycle until the clock passes 86400 s.
  const CycleResult& back = s.cycle(1.0, false, false);
  EXPECT_TRUE(back.restarted);
  EXPECT_EQ(back.restarts, 2);
  EXPECT_EQ(back.status, "no_odometry");
  EXPECT_EQ(s.cycle(1.02, false, false).restarts, 2);
}

/// A time through ROS: the sim's world time on a ROS clock 1000 s ahead, in integer
/// nanoseconds, back to the library's seconds (the nodes' TimeBase).
double through_ros(double t_s) {
  const TimeBase tb{1000};
  std::int64_t sec = 0, nsec = 0;
  if (!tb.to_ros(t_s, sec, nsec)) return t_s;
  return tb.to_library(sec, nsec);
}
template <typename M>
M stamped_through_ros(M m) {
  m.header.stamp_s = through_ros(m.header.stamp_s);
  return m;
}

/// The SimHost's messages through a Stack in the same process, with every time rounded as
/// ROS rounds it: the ROS path without ROS.
RunSummary loopback(const Config& c, std::uint64_t seed, long& received, long& rejected) {
  SimHost host(c, seed, 0.0);
  Stack stack(c);
  bool landing_requested = false;
  CycleResult r;
  const SimHost::Exchange exchange = [&](const CycleRequest& rq, const Outbox& o) {
    const double now = through_ros(rq.t_s);
    for (const auto& m : o.uav_odometry) stack.add_uav_odometry(stamped_through_ros(m), now);
    for (const auto& m : o.usv_gnss) stack.add_usv_gnss(stamped_through_ros(m), now);
    for (const auto& m : o.usv_gnss_velocity) {
      stack.add_usv_gnss_velocity(stamped_through_ros(m), now);
    }
    for (const auto& m : o.usv_imu) stack.add_usv_imu(stamped_through_ros(m), now);
    for (const auto& m : o.apriltag) stack.add_apriltag(stamped_through_ros(m), now);
    for (const auto& m : o.uvdar) stack.add_uvdar(stamped_through_ros(m), now);
    for (const auto& m : o.range) stack.add_range(stamped_through_ros(m), now);
    for (const auto& m : o.uav_imu) stack.add_uav_imu(stamped_through_ros(m), now);
    for (const auto& [t, f] : o.thrust) stack.add_thrust(through_ros(t), f, now);
    received += static_cast<long>(o.size());
    landing_requested = landing_requested || rq.landing_requested;
    r = stack.cycle(now, landing_requested, rq.armed);
    for (PlanPoint& p : r.plan) p.t_s = through_ros(p.t_s);
    for (PadPoint& p : r.deck_prediction) p.t_s = through_ros(p.t_s);
    r.transition.t_s = through_ros(r.transition.t_s);
    r.touchdown_time_s = through_ros(r.touchdown_time_s);
    return r;
  };
  RunSummary out = host.run(exchange);
  const auto counts = stack.verdict_counts();
  for (std::size_t v = 0; v < counts.size(); ++v) {
    const auto verdict = static_cast<Verdict>(v);
    if (verdict != Verdict::kAccepted && verdict != Verdict::kUnused &&
        verdict != Verdict::kRejected) {
      EXPECT_EQ(counts[v], 0) << to_string(verdict);
    }
  }
  rejected = counts[static_cast<std::size_t>(Verdict::kRejected)];
  return out;
}

TEST(RosFacadeLoopback, LandsAsTheInProcessRunOfTheSameSeed) {
  Config c;
  c.scenario_path = scenario("scenarios/paper/drift-moderate.yaml");
  for (std::uint64_t seed : {1u, 2u}) {
    long received = 0, rejected = 0;
    const RunSummary remote = loopback(c, seed, received, rejected);
    const RunSummary local = simulate_in_process(c, seed);
    // The estimator refuses the same measurements in both.
    const nlohmann::json run = nlohmann::json::parse(local.run_json);
    EXPECT_EQ(rejected, run["counters"]["estimator_add_rejected"].get<long>());
    ASSERT_TRUE(local.success) << local.outcome;
    EXPECT_TRUE(remote.success) << remote.outcome;
    EXPECT_GT(received, 10000);
    EXPECT_NEAR(remote.position_error_m, local.position_error_m, 0.05) << "seed " << seed;
    EXPECT_NEAR(remote.end_time_s, local.end_time_s, 2.0) << "seed " << seed;
    std::printf("seed %llu: touchdown error %.4f m through the messages, %.4f m in process\n",
                static_cast<unsigned long long>(seed), remote.position_error_m,
                local.position_error_m);
  }
}

}  // namespace
}  // namespace deckland::ros_facade
