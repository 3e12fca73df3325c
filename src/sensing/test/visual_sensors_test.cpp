#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "deckland/math/rotation.hpp"
#include "deckland/sensing/apriltag.hpp"
#include "deckland/sensing/uav_odometry.hpp"
#include "deckland/sensing/uvdar.hpp"
#include "stats.hpp"

namespace deckland::sensing {
namespace {

using test::moments;

PoseTruth pad_at(const Eigen::Vector3d& p, const Eigen::Vector3d& rpy = Eigen::Vector3d::Zero()) {
  PoseTruth pad;
  pad.p_w = p;
  pad.R_w_x = math::rotation_from_euler(rpy);
  return pad;
}

BodyTruth uav_at(const Eigen::Vector3d& p, const Eigen::Vector3d& rpy = Eigen::Vector3d::Zero()) {
  BodyTruth u;
  u.p_w = p;
  u.R_w_x = math::rotation_from_euler(rpy);
  u.v_w.setZero();
  u.omega_x.setZero();
  return u;
}

UavOdometry perfect_odom(const BodyTruth& u) {
  UavOdometry o;
  o.valid = true;
  o.status = MeasurementStatus::kOk;
  o.p_w_c = u.p_w;
  o.R_w_c = u.R_w_x;
  o.v_w_c = u.v_w;
  o.omega_c = u.omega_x;
  o.cov_pose_w.setZero();
  o.cov_v_w.setZero();
  return o;
}

AprilTagParams clean_tag() {
  AprilTagParams p;
  p.sigma_extrinsic_rad = 0.0;
  p.sigma_scale = 0.0;
  p.outlier_probability = 0.0;
  p.dropout = BurstLossParams{};
  return p;
}

TEST(AprilTag, ValidOnlyInsideFovRangeAndPixelLimits) {
  AprilTagDetector det(clean_tag(), 1);
  const PoseTruth pad = pad_at(Eigen::Vector3d::Zero());
  EXPECT_EQ(det.visibility(uav_at({0, 0, 7.1}), pad).status, MeasurementStatus::kOk);
  // 42 deg vertical FOV: at 7 m the image spans +-2.69 m along x_C; a tag 2.5 m ahead is cut.
  EXPECT_EQ(det.visibility(uav_at({-2.5, 0, 7.1}), pad).status, MeasurementStatus::kOutOfFov);
  EXPECT_EQ(det.visibility(uav_at({0, 5.0, 7.1}), pad).status, MeasurementStatus::kOutOfFov);
  EXPECT_EQ(det.visibility(uav_at({0, 0, 20.1}), pad).status, MeasurementStatus::kOutOfRange);
  // 1 m tag at 13 m is 72 px < 80 px.
  const TagVisibility far = det.visibility(uav_at({0, 0, 13.1}), pad);
  EXPECT_EQ(far.status, MeasurementStatus::kTooSmall);
  EXPECT_NEAR(far.min_edge_px, det.params().camera.fx() * 1.0 / 13.0, 1.0);
  // Too close: the tag no longer fits in the image.
  EXPECT_EQ(det.visibility(uav_at({0, 0, 1.0}), pad).status, MeasurementStatus::kOutOfFov);
  // Seen edge-on / from behind.
  EXPECT_EQ(det.visibility(uav_at({0, 0, 7.1}), pad_at({0, 0, 0}, {80.0 * kDegToRad, 0, 0})).status,
            MeasurementStatus::kTooSmall);
  EXPECT_EQ(det.visibility(uav_at({0, 0, 7.1}), pad_at({0, 0, 0}, {M_PI, 0, 0})).status,
            MeasurementStatus::kTooSmall);
  // A due sample outside the FOV is returned invalid with that status.
  const BodyTruth u = uav_at({0, 5.0, 7.1});
  auto m = det.step(0.0, u, pad, perfect_odom(u));
  ASSERT_TRUE(m.has_value());
  EXPECT_FALSE(m->valid);
  EXPECT_EQ(m->status, MeasurementStatus::kOutOfFov);
}

TEST(AprilTag, NoiselessDetectionComposesToTheTruePadPoseInW) {
  AprilTagParams p = clean_tag();
  p.sigma_px = 0.0;
  AprilTagDetector det(p, 2);
  const BodyTruth u = uav_at({1.0, -0.5, 6.5}, {0.1, -0.08, 0.9});
  const PoseTruth pad = pad_at({0.3, 0.2, 0.4}, {0.05, 0.1, -0.4});
  auto m = det.step(0.0, u, pad, perfect_odom(u));
  ASSERT_TRUE(m && m->valid) << static_cast<int>(m->status);
  EXPECT_NEAR((m->p_w_pad - pad.p_w).norm(), 0.0, 1e-9);
  EXPECT_NEAR((m->R_w_pad - pad.R_w_x).norm(), 0.0, 1e-9);
  EXPECT_NEAR((m->euler_w_pad - math::euler_from_rotation(pad.R_w_x)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(m->range_m, m->p_k_pad.norm(), 1e-9);
}

struct ErrStats {
  double depth_std, lat_std, nominal_depth_std, nominal_lat_std;
};

ErrStats depth_stats(double altitude, const Eigen::Vector3d& pad_rpy, int n) {
  AprilTagDetector det(clean_tag(), 3);
  const BodyTruth u = uav_at({0, 0, altitude});
  const PoseTruth pad = pad_at({0, 0, 0}, pad_rpy);
  const UavOdometry odom = perfect_odom(u);
  const Eigen::Vector3d p_k_true =
      det.R_c_k_actual().transpose() *
      (u.R_w_x.transpose() * (pad.p_w - u.p_w) - det.params().mount.p_c_k);
  const Eigen::Vector3d los = p_k_true.normalized();
  std::vector<double> depth, lat;
  ErrStats s{};
  for (int k = 0; k < n; ++k) {
    auto m = det.step(k / det.params().rate_hz, u, pad, odom);
    EXPECT_TRUE(m && m->valid);
    if (!m || !m->valid) continue;
    const Eigen::Vector3d e = m->p_k_pad - p_k_true;
    depth.push_back(e.dot(los));
    lat.push_back((e - e.dot(los) * los).x());
    s.nominal_depth_std = std::sqrt(los.dot(m->cov_k.block<3, 3>(0, 0) * los));
    s.nominal_lat_std = std::sqrt(m->cov_k(0, 0) - 0.0);
  }
  s.depth_std = moments(depth).std();
  s.lat_std = moments(lat).std();
  return s;
}

TEST(AprilTag, NoiseMatchesItsCovarianceAndGrowsWithDistanceAndViewingAngle) {
  const int n = 6000;
  const ErrStats near = depth_stats(3.1, Eigen::Vector3d::Zero(), n);
  const ErrStats far = depth_stats(9.1, Eigen::Vector3d::Zero(), n);
  const double tol = 0.05;  // 5 % on a std from 6000 samples (~5.5 sigma)
  EXPECT_NEAR(near.depth_std, near.nominal_depth_std, tol * near.nominal_depth_std);
  EXPECT_NEAR(far.depth_std, far.nominal_depth_std, tol * far.nominal_depth_std);
  EXPECT_NEAR(far.lat_std, far.nominal_lat_std, tol * far.nominal_lat_std);
  // Depth error grows as d^2, lateral as d (d = 3 m vs 9 m).
  EXPECT_NEAR(far.depth_std / near.depth_std, 9.0, 9.0 * 2.0 * tol);
  EXPECT_NEAR(far.lat_std / near.lat_std, 3.0, 3.0 * 2.0 * tol);
  // A tag tilted 45 deg (seen obliquely) at the same distance: depth noise x 1/cos(45).
  const ErrStats oblique = depth_stats(3.1, Eigen::Vector3d(M_PI / 4, 0, 0), n);
  EXPECT_NEAR(oblique.depth_std / near.depth_std, std::sqrt(2.0), std::sqrt(2.0) * 2.0 * tol);
  // 7 m tracking altitude: a few centimetres in depth, millimetres laterally.
  const ErrStats track = depth_stats(7.1, Eigen::Vector3d::Zero(), 2000);
  EXPECT_GT(track.depth_std, 0.03);
  EXPECT_LT(track.depth_std, 0.15);
}

TEST(AprilTag, WorldCovarianceIsConsistentWithOdometryError) {
  // NEES of the 6-DOF pad pose in W with a noisy (white-only) odometry: mean must be ~6.
  AprilTagDetector det(clean_tag(), 4);
  UavOdometryParams op;
  op.pos_bias_h = op.pos_bias_v = op.vel_bias = op.tilt_bias = op.yaw_bias = BiasParams::none();
  op.sigma_pos_white_m = 0.05;
  op.sigma_att_white_rad = 0.01;
  UavOdometryModel odo(op, 5);
  const BodyTruth u = uav_at({0.5, 0.2, 7.1}, {0.05, -0.05, 0.3});
  const PoseTruth pad = pad_at({0, 0, 0}, {0.1, -0.05, 0.0});
  std::vector<double> nees;
  double t = 0.0;
  for (int k = 0; k < 30000 && nees.size() < 4000; ++k, t += 0.01) {
    auto o = odo.step(t, u);
    if (!o) continue;
    auto m = det.step(t, u, pad, *o);
    if (!m || !m->valid) continue;
    Eigen::Matrix<double, 6, 1> e;
    e.head<3>() = m->p_w_pad - pad.p_w;
    e.tail<3>() = so3_log(m->R_w_pad * pad.R_w_x.transpose());
    nees.push_back(e.dot(m->cov_w.ldlt().solve(e)));
  }
  ASSERT_GT(nees.size(), 3000u);
  // Var of a chi2_6 sample is 12: 5-sigma band on the mean.
  EXPECT_NEAR(moments(nees).mean, 6.0, 5.0 * std::sqrt(12.0 / nees.size()) + 0.1);
}

TEST(AprilTag, LatencyDropoutRateAndInvalidInputs) {
  AprilTagParams p;  // defaults incl. dropouts
  AprilTagDetector det(p, 6);
  const BodyTruth u = uav_at({0, 0, 7.1});
  const PoseTruth pad = pad_at({0, 0, 0});
  const UavOdometry odom = perfect_odom(u);
  int due = 0, dropped = 0;
  std::vector<double> lat;
  const int n = 150000;  // 10000 s at 15 Hz
  for (int k = 0; k < n; ++k) {
    auto m = det.step(k / p.rate_hz, u, pad, odom);
    ASSERT_TRUE(m.has_value());
    ++due;
    if (!m->valid) {
      ASSERT_EQ(m->status, MeasurementStatus::kDropout);
      ++dropped;
      continue;
    }
    lat.push_back(m->t_arrival - m->t_meas);
    ASSERT_GE(lat.back(), p.latency.min_s - 1e-12);
  }
  EXPECT_NEAR(static_cast<double>(dropped) / due, p.dropout.expected_loss_fraction(), 0.006);
  EXPECT_NEAR(moments(lat).mean, p.latency.mean_s, 0.001);
  EXPECT_NEAR(moments(lat).std(), p.latency.std_s, 0.1 * p.latency.std_s);

  BodyTruth bad = u;
  bad.p_w.z() = kNaN;
  auto m = det.step(1e6, bad, pad, odom);
  ASSERT_TRUE(m.has_value());
  EXPECT_FALSE(m->valid);
  EXPECT_EQ(m->status, MeasurementStatus::kInvalidInput);
  UavOdometry no_odom = odom;
  no_odom.valid = false;
  m = det.step(2e6, u, pad, no_odom);
  EXPECT_EQ(m->status, MeasurementStatus::kInvalidInput);
  no_odom = odom;
  no_odom.R_w_c(1, 1) = kNaN;
  m = det.step(3e6, u, pad, no_odom);
  EXPECT_EQ(m->status, MeasurementStatus::kInvalidInput);
  m = det.step(4e6, u, PoseTruth{}, odom);
  EXPECT_EQ(m->status, MeasurementStatus::kInvalidInput);
}

TEST(AprilTag, DeterministicPerSeedWithPerRunCalibrationError) {
  AprilTagDetector a(AprilTagParams{}, 10), b(AprilTagParams{}, 10), c(AprilTagParams{}, 11);
  EXPECT_EQ(a.R_c_k_actual(), b.R_c_k_actual());
  EXPECT_NE(a.R_c_k_actual(), c.R_c_k_actual());
  const BodyTruth u = uav_at({0, 0, 7.1});
  const PoseTruth pad = pad_at({0, 0, 0});
  for (int k = 0; k < 300; ++k) {
    auto x = a.step(k / 15.0, u, pad, perfect_odom(u));
    auto y = b.step(k / 15.0, u, pad, perfect_odom(u));
    ASSERT_EQ(x->valid, y->valid);
    if (x->valid) {
      ASSERT_EQ(x->p_w_pad, y->p_w_pad);
    }
  }
  AprilTagParams bad;
  bad.min_range_m = 20.0;
  EXPECT_THROW(AprilTagDetector(bad, 1), std::invalid_argument);
  bad = AprilTagParams{};
  bad.camera.hfov_rad = 4.0;
  EXPECT_THROW(AprilTagDetector(bad, 1), std::invalid_argument);
}

UvdarParams clean_uvdar() {
  UvdarParams p;
  p.sigma_extrinsic_rad = 0.0;
  p.outlier_probability = 0.0;
  p.dropout = BurstLossParams{};
  return p;
}

double uvdar_range_std(double altitude, int n) {
  UvdarModel uv(clean_uvdar(), 12);
  const BodyTruth u = uav_at({0, 0, altitude});
  const PoseTruth pad = pad_at({0, 0, 0});
  std::vector<double> e;
  for (int k = 0; k < n; ++k) {
    auto m = uv.step(k / uv.params().rate_hz, u, pad, perfect_odom(u));
    EXPECT_TRUE(m && m->valid);
    if (m && m->valid) e.push_back(m->p_w_pad.z() - pad.p_w.z());
  }
  return moments(e).std();
}

TEST(Uvdar, LongerRangeThanAprilTagButNoisier) {
  UvdarModel uv(clean_uvdar(), 13);
  AprilTagDetector tag(clean_tag(), 13);
  const PoseTruth pad = pad_at({0, 0, 0});
  const BodyTruth u15 = uav_at({0, 0, 15.1});
  EXPECT_NE(tag.visibility(u15, pad).status, MeasurementStatus::kOk);
  auto m = uv.step(0.0, u15, pad, perfect_odom(u15));
  ASSERT_TRUE(m && m->valid);
  EXPECT_TRUE(m->has_yaw);
  // At 7 m UVDAR's range error is several times the AprilTag's depth error.
  const double s_uv = uvdar_range_std(7.1, 4000);
  const ErrStats s_tag = depth_stats(7.1, Eigen::Vector3d::Zero(), 4000);
  EXPECT_GT(s_uv, 1.5 * s_tag.depth_std);
  // Quadratic growth with distance: 5 m vs 15 m.
  const double s5 = uvdar_range_std(5.1, 4000), s15 = uvdar_range_std(15.1, 4000);
  EXPECT_NEAR(s15 / s5, 9.0, 9.0 * 0.1);
  // Validity.
  const BodyTruth u30 = uav_at({0, 0, 30.1});
  EXPECT_EQ(uv.step(1.0, u30, pad, perfect_odom(u30))->status, MeasurementStatus::kOutOfRange);
  const BodyTruth side = uav_at({20.0, 0, 5.0});  // 76 deg off the optical axis
  EXPECT_EQ(uv.step(2.0, side, pad, perfect_odom(side))->status, MeasurementStatus::kOutOfFov);
  const BodyTruth nan = uav_at({kNaN, 0, 5.0});
  EXPECT_EQ(uv.step(3.0, nan, pad, perfect_odom(u15))->status, MeasurementStatus::kInvalidInput);
}

TEST(UavOdometry, ErrorStatisticsAndInvalidInput) {
  UavOdometryParams p;
  p.pos_bias_h = p.pos_bias_v = p.vel_bias = p.tilt_bias = p.yaw_bias = BiasParams::none();
  p.sigma_pos_white_m = 0.02;  // 0 by default (uav_odometry.hpp); the white part still works
  UavOdometryModel odo(p, 14);
  const BodyTruth u = uav_at({1, 2, 7}, {0.1, 0.05, 1.0});
  std::vector<double> ex, ev, eth;
  for (int k = 0; k < 20000; ++k) {
    auto m = odo.step(k / p.rate_hz, u);
    ASSERT_TRUE(m && m->valid);
    ex.push_back(m->p_w_c.x() - u.p_w.x());
    ev.push_back(m->v_w_c.y() - u.v_w.y());
    eth.push_back(so3_log(m->R_w_c * u.R_w_x.transpose()).z());
  }
  const std::size_t n = ex.size();
  EXPECT_NEAR(moments(ex).var, std::pow(p.sigma_pos_white_m, 2),
              test::var_tol(n) * std::pow(p.sigma_pos_white_m, 2));
  EXPECT_NEAR(moments(ev).var, std::pow(p.sigma_vel_white_mps, 2),
              test::var_tol(n) * std::pow(p.sigma_vel_white_mps, 2));
  EXPECT_NEAR(moments(eth).var, std::pow(p.sigma_att_white_rad, 2),
              test::var_tol(n) * std::pow(p.sigma_att_white_rad, 2));
  BodyTruth bad = u;
  bad.v_w.x() = kNaN;
  auto m = odo.step(1e5, bad);
  ASSERT_TRUE(m.has_value());
  EXPECT_FALSE(m->valid);
  EXPECT_EQ(m->status, MeasurementStatus::kInvalidInput);
  // Defaults: no white position part; the vertical drift (0.10 m) makes the error.
  EXPECT_EQ(UavOdometryParams{}.sigma_pos_white_m, 0.0);
  UavOdometryModel def(UavOdometryParams{}, 15);
  std::vector<double> ez;
  for (int k = 0; k < 60000; ++k) {
    auto o = def.step(k * 0.01, u);
    if (o && o->valid) ez.push_back(o->p_w_c.z() - u.p_w.z());
  }
  EXPECT_GT(moments(ez).std(), 0.5 * UavOdometryParams{}.pos_bias_v.steady_state_sigma());
}

TEST(UavOdometry, DriftIsSmoothAndThePositionDriftRateIsInTheVelocity) {
  // Drift only (no white parts): the position error moves as its own velocity error says.
  UavOdometryParams p;
  p.sigma_pos_white_m = p.sigma_vel_white_mps = p.sigma_att_white_rad = 0.0;
  p.sigma_rate_white_radps = 0.0;
  p.vel_bias = BiasParams::none();
  const BodyTruth u = uav_at({1, 2, 7}, {0.1, 0.05, 1.0});
  auto increments = [&](int order, double& step_rms, double& rate_residual_rms) {
    p.drift_order = order;
    UavOdometryModel odo(p, 21);
    double s_step = 0.0, s_res = 0.0, prev_e = 0.0, prev_v = 0.0;
    int n = 0;
    for (int k = 0; k < 30000; ++k) {
      auto m = odo.step(k / p.rate_hz, u);
      ASSERT_TRUE(m && m->valid);
      const double e = m->p_w_c.x() - u.p_w.x(), v = m->v_w_c.x() - u.v_w.x();
      if (k > 0) {
        const double de = e - prev_e;
        s_step += de * de;
        const double r = de - 0.5 * (v + prev_v) / p.rate_hz;  // trapezoid of the velocity error
        s_res += r * r;
        ++n;
      }
      prev_e = e;
      prev_v = v;
    }
    step_rms = std::sqrt(s_step / n);
    rate_residual_rms = std::sqrt(s_res / n);
  };
  double step1 = 0.0, res1 = 0.0, step2 = 0.0, res2 = 0.0;
  increments(1, step1, res1);
  increments(2, step2, res2);
  std::printf(
      "10 ms position-drift steps: order 1 %.2e m, order 2 %.2e m (unexplained by the "
      "velocity error: %.2e, %.2e)\n",
      step1, step2, res1, res2);
  // First order: a random walk, 0.15 sqrt(2 x 0.01 / 30) = 3.9 mm per step, none of it in the
  // velocity. Second order: about (2 / 30) 0.15 x 0.01 = 0.1 mm, all of it in the velocity.
  EXPECT_NEAR(step1, 0.15 * std::sqrt(2.0 * 0.01 / 30.0), 0.1 * step1);
  EXPECT_GT(res1, 0.9 * step1);
  EXPECT_LT(step2, 0.05 * step1);
  EXPECT_LT(res2, 0.05 * step2);
  p.drift_order = 3;
  EXPECT_THROW({ UavOdometryModel bad(p, 1); }, std::invalid_argument);
}

}  // namespace
}  // namespace deckland::sensing
