/// @file
/// Message <-> measurement conversions and their checks (convert.hpp).
#include "convert.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <limits>

#include "deckland/math/rotation.hpp"

namespace deckland::ros_facade::detail {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
using Matrix6d = Eigen::Matrix<double, 6, 6>;

bool finite(const Vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}
bool finite(const Quat& q) {
  return std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z) && std::isfinite(q.w);
}
Eigen::Vector3d vec(const Vec3& v) {
  return {v.x, v.y, v.z};
}
Vec3 vec(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}
Quat quat(const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond q(R);
  return {q.x(), q.y(), q.z(), q.w()};
}
/// A unit quaternion (to 1e-3) as a rotation; false otherwise.
bool rotation(const Quat& q, Eigen::Matrix3d& R) {
  const Eigen::Quaterniond e(q.w, q.x, q.y, q.z);
  if (std::abs(e.norm() - 1.0) > 1e-3) return false;
  R = e.normalized().toRotationMatrix();
  return true;
}
template <int N>
Eigen::Matrix<double, N, N> matrix(const std::array<double, static_cast<std::size_t>(N* N)>& a) {
  Eigen::Matrix<double, N, N> m;
  for (int r = 0; r < N; ++r)
    for (int k = 0; k < N; ++k) m(r, k) = a[static_cast<std::size_t>(r * N + k)];
  return m;
}
template <int N>
std::array<double, static_cast<std::size_t>(N* N)> array(const Eigen::Matrix<double, N, N>& m) {
  std::array<double, static_cast<std::size_t>(N * N)> a{};
  for (int r = 0; r < N; ++r)
    for (int k = 0; k < N; ++k) a[static_cast<std::size_t>(r * N + k)] = m(r, k);
  return a;
}
/// Finite, symmetric, with a strictly positive diagonal (a zero covariance claims a perfect
/// sensor and would make the filter's gain singular).
template <typename M>
bool covariance_ok(const M& c) {
  if (!c.allFinite()) return false;
  if (!((c.diagonal().array() > 0.0).all())) return false;
  return (c - c.transpose()).cwiseAbs().maxCoeff() <= 1e-9 * std::max(1.0, c.cwiseAbs().maxCoeff());
}
/// "not provided" (REP 145: a covariance with -1 first).
bool not_provided(const Cov9& c) {
  return c[0] == -1.0;
}

Cov36 block_cov(const Eigen::Matrix3d& top_left, const Eigen::Matrix3d& bottom_right) {
  Matrix6d m = Matrix6d::Zero();
  m.block<3, 3>(0, 0) = top_left;
  m.block<3, 3>(3, 3) = bottom_right;
  return array<6>(m);
}

}  // namespace

Context::Context(const Config& c)
    : frames(c.frames),
      max_age_s(c.max_age_s),
      max_future_s(c.max_future_s),
      enu(c.origin_latitude_deg, c.origin_longitude_deg, c.origin_altitude_m) {}

Verdict check_stamp(const Context& c, double stamp_s, double now_s) {
  if (!std::isfinite(stamp_s)) return Verdict::kNonFinite;
  if (stamp_s > now_s + c.max_future_s) return Verdict::kFromFuture;
  if (stamp_s < now_s - c.max_age_s) return Verdict::kTooOld;
  return Verdict::kAccepted;
}

// --- to the library ------------------------------------------------------------------------

Verdict to_library(const Context& c, const Odometry& m, double now_s, sensing::UavOdometry& out) {
  if (m.header.frame_id != c.frames.world || m.child_frame_id != c.frames.uav_body) {
    return Verdict::kWrongFrame;
  }
  if (!finite(m.position) || !finite(m.orientation) || !finite(m.linear_velocity) ||
      !finite(m.angular_velocity)) {
    return Verdict::kNonFinite;
  }
  if (const Verdict v = check_stamp(c, m.header.stamp_s, now_s); v != Verdict::kAccepted) return v;
  Eigen::Matrix3d R;
  if (!rotation(m.orientation, R)) return Verdict::kInvalid;
  const Matrix6d cov_pose = matrix<6>(m.pose_covariance);
  const Matrix6d cov_twist = matrix<6>(m.twist_covariance);
  if (!covariance_ok(cov_pose) || !covariance_ok(cov_twist)) return Verdict::kBadCovariance;
  out = sensing::UavOdometry{};
  out.t_meas = m.header.stamp_s;
  out.t_arrival = now_s;
  out.valid = true;
  out.status = sensing::MeasurementStatus::kOk;
  out.p_w_c = vec(m.position);
  out.R_w_c = R;
  out.euler_w_c = math::euler_from_rotation(R);
  out.v_w_c = R * vec(m.linear_velocity);
  out.omega_c = vec(m.angular_velocity);
  out.cov_pose_w = cov_pose;
  out.cov_pose_frame_w = cov_pose;
  const double pw2 = c.odometry_white_position_m * c.odometry_white_position_m;
  out.cov_pose_frame_w.diagonal().head<3>().setConstant(pw2);
  out.cov_v_w = R * cov_twist.block<3, 3>(0, 0) * R.transpose();
  return Verdict::kAccepted;
}

Verdict check_gnss_velocity(const Context& c, const TwistWithCovariance& m, double now_s) {
  if (m.header.frame_id != c.frames.world) return Verdict::kWrongFrame;
  if (!finite(m.linear)) return Verdict::kNonFinite;
  if (const Verdict v = check_stamp(c, m.header.stamp_s, now_s); v != Verdict::kAccepted) return v;
  const Eigen::Matrix3d cov = matrix<6>(m.covariance).block<3, 3>(0, 0);
  if (!covariance_ok(cov)) return Verdict::kBadCovariance;
  return Verdict::kAccepted;
}

Verdict to_library(const Context& c, const NavSatFix& m, const TwistWithCovariance* velocity,
                   double now_s, sensing::UsvGnssMeasurement& out) {
  if (m.header.frame_id != c.frames.usv_body) return Verdict::kWrongFrame;
  if (!std::isfinite(m.latitude_deg) || !std::isfinite(m.longitude_deg) ||
      !std::isfinite(m.altitude_m)) {
    return Verdict::kNonFinite;
  }
  if (const Verdict v = check_stamp(c, m.header.stamp_s, now_s); v != Verdict::kAccepted) return v;
  if (m.status < 0 || std::abs(m.latitude_deg) > 90.0 || std::abs(m.longitude_deg) > 180.0) {
    return Verdict::kInvalid;
  }
  const Eigen::Matrix3d cov = matrix<3>(m.position_covariance);
  if (m.position_covariance_type == 0 || !covariance_ok(cov)) return Verdict::kBadCovariance;
  out = sensing::UsvGnssMeasurement{};
  out.t_meas = m.header.stamp_s;
  out.t_arrival = now_s;
  out.valid = true;
  out.status = sensing::MeasurementStatus::kOk;
  double x = 0.0, y = 0.0, z = 0.0;
  c.enu.Forward(m.latitude_deg, m.longitude_deg, m.altitude_m, x, y, z);
  out.p_w_antenna = Eigen::Vector3d(x, y, z);
  out.cov_p_w = cov;
  out.r_b_antenna = c.r_b_antenna;
  if (velocity != nullptr) set_velocity(*velocity, out);
  return Verdict::kAccepted;
}

void set_velocity(const TwistWithCovariance& velocity, sensing::UsvGnssMeasurement& fix) {
  fix.has_velocity = true;
  fix.v_w_antenna = vec(velocity.linear);
  fix.cov_v_w = matrix<6>(velocity.covariance).block<3, 3>(0, 0);
}

Verdict to_library(const Context& c, const Imu& m, double now_s, sensing::UsvImuMeasurement& out) {
  if (m.header.frame_id != c.frames.usv_body) return Verdict::kWrongFrame;
  if (!finite(m.orientation) || !finite(m.angular_velocity)) return Verdict::kNonFinite;
  if (const Verdict v = check_stamp(c, m.header.stamp_s, now_s); v != Verdict::kAccepted) return v;
  Eigen::Matrix3d R;
  if (!rotation(m.orientation, R)) return Verdict::kInvalid;
  const Eigen::Matrix3d cov_att = matrix<3>(m.orientation_covariance);
  const Eigen::Matrix3d cov_omega = matrix<3>(m.angular_velocity_covariance);
  if (!covariance_ok(cov_att) || !covariance_ok(cov_omega)) return Verdict::kBadCovariance;
  const bool has_f = !not_provided(m.linear_acceleration_covariance);
  if (has_f && !finite(m.linear_acceleration)) return Verdict::kNonFinite;
  const Eigen::Matrix3d cov_f = matrix<3>(m.linear_acceleration_covariance);
  if (has_f && !covariance_ok(cov_f)) return Verdict::kBadCovariance;
  out = sensing::UsvImuMeasurement{};
  out.t_meas = m.header.stamp_s;
  out.t_arrival = now_s;
  out.valid = true;
  out.status = sensing::MeasurementStatus::kOk;
  out.euler_w_b = math::euler_from_rotation(R);
  out.q_w_b = Eigen::Quaterniond(R);
  out.cov_att_w = cov_att;
  out.omega_b = vec(m.angular_velocity);
  out.cov_omega_b = cov_omega;
  out.has_specific_force = has_f;
  if (has_f) {
    out.f_b = vec(m.linear_acceleration);
    out.cov_f_b = cov_f;
  }
  return Verdict::kAccepted;
}

Verdict check_apriltag(const Context& c, const PoseWithCovariance& m, double now_s) {
  if (m.header.frame_id != c.frames.camera) return Verdict::kWrongFrame;
  if (!finite(m.position) || !finite(m.orientation)) return Verdict::kNonFinite;
  if (const Verdict v = check_stamp(c, m.header.stamp_s, now_s); v != Verdict::kAccepted) return v;
  Eigen::Matrix3d R;
  if (!rotation(m.orientation, R)) return Verdict::kInvalid;
  if (!covariance_ok(matrix<6>(m.covariance))) return Verdict::kBadCovariance;
  return Verdict::kAccepted;
}

Verdict to_library(const Context& c, const PoseWithCovariance& m, const sensing::UavOdometry& odom,
                   double now_s, sensing::AprilTagMeasurement& out) {
  if (const Verdict v = check_apriltag(c, m, now_s); v != Verdict::kAccepted) return v;
  if (!sensing::odometry_ok(odom)) return Verdict::kNoOdometry;
  Eigen::Matrix3d R_k;
  rotation(m.orientation, R_k);
  out = sensing::AprilTagMeasurement{};
  out.t_meas = m.header.stamp_s;
  out.t_arrival = now_s;
  out.valid = true;
  out.status = sensing::MeasurementStatus::kOk;
  out.p_k_pad = vec(m.position);
  out.R_k_pad = R_k;
  out.cov_k = matrix<6>(m.covariance);
  sensing::compose_with_odometry(odom, c.apriltag_mount, out.p_k_pad, out.R_k_pad, out.cov_k,
                                 out.p_w_pad, out.R_w_pad, out.cov_w);
  out.euler_w_pad = math::euler_from_rotation(out.R_w_pad);
  out.range_m = out.p_k_pad.norm();
  return Verdict::kAccepted;
}

Verdict to_library(const Context& c, const PoseWithCovariance& m, double now_s,
                   sensing::UvdarMeasurement& out) {
  if (m.header.frame_id != c.frames.world) return Verdict::kWrongFrame;
  if (!finite(m.position)) return Verdict::kNonFinite;
  if (const Verdict v = check_stamp(c, m.header.stamp_s, now_s); v != Verdict::kAccepted) return v;
  const Matrix6d cov = matrix<6>(m.covariance);
  if (!covariance_ok(Eigen::Matrix3d(cov.block<3, 3>(0, 0)))) return Verdict::kBadCovariance;
  // The yaw is used when its variance is given (> 0); the UVDAR filter without the
  // constellation's orientation publishes -1 there.
  const bool has_yaw = std::isfinite(cov(5, 5)) && cov(5, 5) > 0.0;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  if (has_yaw && (!finite(m.orientation) || !rotation(m.orientation, R))) return Verdict::kInvalid;
  out = sensing::UvdarMeasurement{};
  out.t_meas = m.header.stamp_s;
  out.t_arrival = now_s;
  out.valid = true;
  out.status = sensing::MeasurementStatus::kOk;
  out.p_w_pad = vec(m.position);
  out.cov_p_w = cov.block<3, 3>(0, 0);
  out.has_yaw = has_yaw;
  if (has_yaw) {
    out.yaw_w_pad = math::euler_from_rotation(R).z();
    out.var_yaw = cov(5, 5);
  }
  return Verdict::kAccepted;
}

Verdict to_library(const Context& c, const Range& m, double now_s, onboard::RangeReturn& out) {
  if (m.header.frame_id != c.frames.uav_body) return Verdict::kWrongFrame;
  if (std::isnan(m.range_m)) return Verdict::kNonFinite;
  if (const Verdict v = check_stamp(c, m.header.stamp_s, now_s); v != Verdict::kAccepted) return v;
  out = onboard::RangeReturn{};
  out.t_s = m.header.stamp_s;
  // REP 117: +-Inf (or a reading outside the sensor's limits) is "no return".
  out.valid = std::isfinite(m.range_m) && m.range_m >= m.min_range_m && m.range_m <= m.max_range_m;
  out.distance_m = out.valid ? m.range_m : kNaN;
  return Verdict::kAccepted;
}

Verdict check_uav_imu(const Context& c, const Imu& m, double now_s) {
  if (m.header.frame_id != c.frames.uav_body) return Verdict::kWrongFrame;
  if (!std::isfinite(m.linear_acceleration.z)) return Verdict::kNonFinite;
  return check_stamp(c, m.header.stamp_s, now_s);
}

// --- from the library ------------------------------------------------------------------------

Odometry to_message(const Context& c, const sensing::UavOdometry& m) {
  Odometry o;
  o.header = {m.t_meas, c.frames.world};
  o.child_frame_id = c.frames.uav_body;
  o.position = vec(m.p_w_c);
  o.orientation = quat(m.R_w_c);
  o.pose_covariance = array<6>(Matrix6d(m.cov_pose_w));
  o.linear_velocity = vec(Eigen::Vector3d(m.R_w_c.transpose() * m.v_w_c));
  o.angular_velocity = vec(m.omega_c);
  const Eigen::Matrix3d cov_v_b = m.R_w_c.transpose() * m.cov_v_w * m.R_w_c;
  // The body rate's variance: the filtered gyro's white noise (UavOdometryParams), which the
  // library's odometry does not carry.
  const double r2 = c.odometry_white_rate_radps * c.odometry_white_rate_radps;
  o.twist_covariance = block_cov(cov_v_b, Eigen::Matrix3d::Identity() * r2);
  return o;
}

NavSatFix to_message(const Context& c, const sensing::UsvGnssMeasurement& m) {
  NavSatFix f;
  f.header = {m.t_meas, c.frames.usv_body};
  f.status = 0;
  c.enu.Reverse(m.p_w_antenna.x(), m.p_w_antenna.y(), m.p_w_antenna.z(), f.latitude_deg,
                f.longitude_deg, f.altitude_m);
  f.position_covariance = array<3>(Eigen::Matrix3d(m.cov_p_w));
  f.position_covariance_type = 3;  // COVARIANCE_TYPE_KNOWN
  return f;
}

TwistWithCovariance velocity_message(const Context& c, const sensing::UsvGnssMeasurement& m) {
  TwistWithCovariance v;
  v.header = {m.t_meas, c.frames.world};
  v.linear = vec(m.v_w_antenna);
  Matrix6d cov = Matrix6d::Zero();
  cov.block<3, 3>(0, 0) = m.cov_v_w;
  cov.block<3, 3>(3, 3).diagonal().setConstant(-1.0);  // no angular velocity
  v.covariance = array<6>(cov);
  return v;
}

Imu to_message(const Context& c, const sensing::UsvImuMeasurement& m) {
  Imu i;
  i.header = {m.t_meas, c.frames.usv_body};
  i.orientation = {m.q_w_b.x(), m.q_w_b.y(), m.q_w_b.z(), m.q_w_b.w()};
  i.orientation_covariance = array<3>(Eigen::Matrix3d(m.cov_att_w));
  i.angular_velocity = vec(m.omega_b);
  i.angular_velocity_covariance = array<3>(Eigen::Matrix3d(m.cov_omega_b));
  if (m.has_specific_force) {
    i.linear_acceleration = vec(m.f_b);
    i.linear_acceleration_covariance = array<3>(Eigen::Matrix3d(m.cov_f_b));
  } else {
    i.linear_acceleration_covariance[0] = -1.0;
  }
  return i;
}

PoseWithCovariance to_message(const Context& c, const sensing::AprilTagMeasurement& m) {
  PoseWithCovariance p;
  p.header = {m.t_meas, c.frames.camera};
  p.position = vec(m.p_k_pad);
  p.orientation = quat(m.R_k_pad);
  p.covariance = array<6>(Matrix6d(m.cov_k));
  return p;
}

PoseWithCovariance to_message(const Context& c, const sensing::UvdarMeasurement& m) {
  PoseWithCovariance p;
  p.header = {m.t_meas, c.frames.world};
  p.position = vec(m.p_w_pad);
  Matrix6d cov = Matrix6d::Zero();
  cov.block<3, 3>(0, 0) = m.cov_p_w;
  cov(3, 3) = cov(4, 4) = -1.0;
  cov(5, 5) = m.has_yaw ? m.var_yaw : -1.0;
  p.covariance = array<6>(cov);
  p.orientation = m.has_yaw ? quat(math::rot_z(m.yaw_w_pad)) : Quat{};
  return p;
}

Range to_message(const Context& c, const onboard::RangeReturn& m, double min_m, double max_m) {
  Range r;
  r.header = {m.t_s, c.frames.uav_body};
  r.min_range_m = min_m;
  r.max_range_m = max_m;
  r.range_m = m.valid ? m.distance_m : kInf;
  return r;
}

Imu uav_imu_message(const Context& c, double t_s, double specific_force_z_mps2) {
  Imu i;
  i.header = {t_s, c.frames.uav_body};
  i.orientation_covariance[0] = -1.0;
  i.angular_velocity_covariance[0] = -1.0;
  i.linear_acceleration.z = specific_force_z_mps2;
  return i;
}

}  // namespace deckland::ros_facade::detail
