#include "deckland/sensing/apriltag.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "deckland/math/rotation.hpp"

namespace deckland::sensing {

namespace {

void check(bool ok, const std::string& msg) {
  if (!ok) throw std::invalid_argument("AprilTagParams: " + msg);
}

bool prob(double p) {
  return std::isfinite(p) && p >= 0.0 && p <= 1.0;
}

/// An orthonormal basis whose third column is the unit vector e3.
Eigen::Matrix3d basis_with_axis(const Eigen::Vector3d& e3) {
  const Eigen::Vector3d a =
      std::abs(e3.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d e1 = a.cross(e3).normalized();
  Eigen::Matrix3d U;
  U.col(0) = e1;
  U.col(1) = e3.cross(e1);
  U.col(2) = e3;
  return U;
}

}  // namespace

bool odometry_ok(const UavOdometry& odom) {
  return odom.valid && odom.p_w_c.allFinite() && is_rotation(odom.R_w_c) &&
         odom.cov_pose_w.allFinite();
}

void compose_with_odometry(const UavOdometry& odom, const CameraMount& mount,
                           const Eigen::Vector3d& p_k, const Eigen::Matrix3d& R_k,
                           const Matrix6d& cov_k, Eigen::Vector3d& p_w, Eigen::Matrix3d& R_w,
                           Matrix6d& cov_w) {
  const Eigen::Matrix3d R_w_k = odom.R_w_c * mount.R_c_k;
  const Eigen::Vector3d r_w = odom.R_w_c * (mount.p_c_k + mount.R_c_k * p_k);
  p_w = odom.p_w_c + r_w;
  R_w = R_w_k * R_k;
  // Odometry error [dp; dtheta] (left perturbation in W) moves the point by dp - [r_w]x dtheta.
  Matrix6d A_o = Matrix6d::Identity();
  A_o.block<3, 3>(0, 3) = -math::skew(r_w);
  Matrix6d A_k = Matrix6d::Zero();
  A_k.block<3, 3>(0, 0) = R_w_k;
  A_k.block<3, 3>(3, 3) = R_w_k;
  const Matrix6d& cov_o =
      odom.cov_pose_frame_w.allFinite() ? odom.cov_pose_frame_w : odom.cov_pose_w;
  cov_w = A_o * cov_o * A_o.transpose() + A_k * cov_k * A_k.transpose();
}

AprilTagDetector::AprilTagDetector(const AprilTagParams& params, std::uint64_t seed, double t0_s)
    : params_(params), rng_(seed), clock_(params.rate_hz, t0_s) {
  validate(params_.mount, "AprilTagParams.mount");
  validate(params_.camera, "AprilTagParams.camera");
  check(std::isfinite(params_.tag_size_m) && params_.tag_size_m > 0.0, "tag_size_m must be > 0");
  check(std::isfinite(params_.min_range_m) && params_.min_range_m >= 0.0 &&
            std::isfinite(params_.max_range_m) && params_.max_range_m > params_.min_range_m,
        "need 0 <= min_range_m < max_range_m");
  check(std::isfinite(params_.min_tag_px) && params_.min_tag_px >= 0.0, "min_tag_px must be >= 0");
  check(std::isfinite(params_.border_margin_px) && params_.border_margin_px >= 0.0,
        "border_margin_px must be >= 0");
  check(params_.max_view_angle_rad > 0.0 && params_.max_view_angle_rad < 0.5 * 3.141592653589793,
        "max_view_angle_rad must be in (0, pi/2)");
  for (double v : {params_.sigma_px, params_.k_depth, params_.k_tilt, params_.sigma_extrinsic_rad,
                   params_.sigma_scale, params_.outlier_scale})
    check(std::isfinite(v) && v >= 0.0, "noise parameters must be finite and >= 0");
  check(prob(params_.outlier_probability), "outlier_probability must be in [0, 1]");
  validate(params_.latency, "AprilTagParams.latency");
  validate(params_.dropout, "AprilTagParams.dropout");
  // Per-run calibration error, drawn once.
  Eigen::Vector3d ext;
  for (int i = 0; i < 3; ++i) ext[i] = params_.sigma_extrinsic_rad * n01_(rng_);
  R_c_k_actual_ = so3_exp(ext) * params_.mount.R_c_k;
  scale_error_ = params_.sigma_scale * n01_(rng_);
  dropout_ = BurstLossProcess(params_.dropout, t0_s, rng_);
}

TagVisibility AprilTagDetector::visibility(const BodyTruth& uav, const PoseTruth& pad) const {
  TagVisibility v;
  if (!uav.p_w.allFinite() || !is_rotation(uav.R_w_x) || !pad.p_w.allFinite() ||
      !is_rotation(pad.R_w_x))
    return v;
  const Eigen::Matrix3d R_w_k = uav.R_w_x * R_c_k_actual_;
  const Eigen::Vector3d p_w_k = uav.p_w + uav.R_w_x * params_.mount.p_c_k;
  const Eigen::Vector3d p_k = R_w_k.transpose() * (pad.p_w - p_w_k);
  const Eigen::Matrix3d R_k = R_w_k.transpose() * pad.R_w_x;
  v.range_m = p_k.norm();
  const Eigen::Vector3d los_to_cam = -p_k / v.range_m;
  v.view_angle_rad = std::acos(std::clamp(R_k.col(2).dot(los_to_cam), -1.0, 1.0));
  if (v.range_m < params_.min_range_m || v.range_m > params_.max_range_m) {
    v.status = MeasurementStatus::kOutOfRange;
    return v;
  }
  const double h = 0.5 * params_.tag_size_m;
  const std::array<Eigen::Vector3d, 4> corners = {
      Eigen::Vector3d(h, h, 0), Eigen::Vector3d(-h, h, 0), Eigen::Vector3d(-h, -h, 0),
      Eigen::Vector3d(h, -h, 0)};
  std::array<Eigen::Vector2d, 4> uv;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d q = p_k + R_k * corners[static_cast<std::size_t>(i)];
    if (!params_.camera.project(q, uv[static_cast<std::size_t>(i)]) ||
        !params_.camera.inside(uv[static_cast<std::size_t>(i)], params_.border_margin_px)) {
      v.status = MeasurementStatus::kOutOfFov;
      return v;
    }
  }
  double min_edge = kInf;
  for (std::size_t i = 0; i < 4; ++i)
    min_edge = std::min(min_edge, (uv[(i + 1) % 4] - uv[i]).norm());
  v.min_edge_px = min_edge;
  if (v.view_angle_rad > params_.max_view_angle_rad || min_edge < params_.min_tag_px) {
    v.status = MeasurementStatus::kTooSmall;
    return v;
  }
  v.status = MeasurementStatus::kOk;
  return v;
}

std::optional<AprilTagMeasurement> AprilTagDetector::step(double t_s, const BodyTruth& uav,
                                                          const PoseTruth& pad,
                                                          const UavOdometry& odom) {
  if (!clock_.due(t_s)) return std::nullopt;
  AprilTagMeasurement m;
  m.seq = seq_++;
  m.t_meas = t_s;
  m.t_arrival = t_s;
  const TagVisibility vis = visibility(uav, pad);
  m.range_m = vis.range_m;
  if (vis.status == MeasurementStatus::kInvalidInput || !odometry_ok(odom)) {
    m.status = MeasurementStatus::kInvalidInput;
    return m;
  }
  if (vis.status != MeasurementStatus::kOk) {
    m.status = vis.status;
    return m;
  }
  if (dropout_.lost(t_s, rng_)) {
    m.status = MeasurementStatus::kDropout;
    return m;
  }
  // True relative pose in the actual camera frame.
  const Eigen::Matrix3d R_w_k = uav.R_w_x * R_c_k_actual_;
  const Eigen::Vector3d p_w_k = uav.p_w + uav.R_w_x * params_.mount.p_c_k;
  const Eigen::Vector3d p_k = R_w_k.transpose() * (pad.p_w - p_w_k);
  const Eigen::Matrix3d R_k = R_w_k.transpose() * pad.R_w_x;

  const double d = vis.range_m;
  const double f = params_.camera.fx();
  const double s = params_.tag_size_m;
  const double inv_cos = 1.0 / std::max(std::cos(vis.view_angle_rad), 0.1);
  const double sp = params_.sigma_px;
  const double s_lat = sp * d / (2.0 * f);
  const double s_depth = params_.k_depth * sp * d * d / (f * s) * inv_cos;
  const double s_tilt = params_.k_tilt * 2.0 * sp * d / (f * s) * inv_cos;
  const double s_norm = std::sqrt(2.0) * sp * d / (f * s);
  const Eigen::Matrix3d U = basis_with_axis(p_k / d);
  const Eigen::Vector3d sig_p(s_lat, s_lat, s_depth);
  const Eigen::Vector3d sig_r(s_tilt, s_tilt, s_norm);

  const double k = (u01_(rng_) < params_.outlier_probability) ? params_.outlier_scale : 1.0;
  Eigen::Vector3d zp, zr;
  for (int i = 0; i < 3; ++i) zp[i] = n01_(rng_);
  for (int i = 0; i < 3; ++i) zr[i] = n01_(rng_);
  const Eigen::Vector3d dp = U * sig_p.cwiseProduct(zp) * k;
  const Eigen::Vector3d dth = R_k * sig_r.cwiseProduct(zr) * k;
  m.p_k_pad = (1.0 + scale_error_) * p_k + dp;
  m.R_k_pad = so3_exp(dth) * R_k;
  m.cov_k.setZero();
  m.cov_k.block<3, 3>(0, 0) = U * sig_p.cwiseAbs2().asDiagonal() * U.transpose();
  m.cov_k.block<3, 3>(3, 3) = R_k * sig_r.cwiseAbs2().asDiagonal() * R_k.transpose();

  compose_with_odometry(odom, params_.mount, m.p_k_pad, m.R_k_pad, m.cov_k, m.p_w_pad, m.R_w_pad,
                        m.cov_w);
  m.euler_w_pad = math::euler_from_rotation(m.R_w_pad);
  m.t_arrival = t_s + sample_latency(params_.latency, rng_);
  m.valid = true;
  m.status = MeasurementStatus::kOk;
  return m;
}

}  // namespace deckland::sensing
