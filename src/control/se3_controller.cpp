#include "deckland/control/se3_controller.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "deckland/math/rotation.hpp"

namespace deckland::control {
namespace {

void require(bool ok, const std::string& what) {
  if (!ok) {
    throw std::invalid_argument("Se3ControllerParams: " + what);
  }
}

bool finite_nonneg(const Eigen::Vector3d& v) {
  return v.allFinite() && (v.array() >= 0.0).all();
}

}  // namespace

Eigen::Matrix3d attitude_from_thrust_and_heading(const Eigen::Vector3d& b3d, double heading_rad) {
  const Eigen::Vector3d b1c(std::cos(heading_rad), std::sin(heading_rad), 0.0);
  // b1d in span(b1c, e3) and orthogonal to b3d: its ground projection points along the
  // heading, so the ZYX yaw of R_d is the heading.
  Eigen::Vector3d b1d = b1c;
  b1d.z() = -b1c.dot(b3d) / b3d.z();
  b1d.normalize();
  const Eigen::Vector3d b2d = b3d.cross(b1d);
  Eigen::Matrix3d R;
  R.col(0) = b1d;
  R.col(1) = b2d;
  R.col(2) = b3d;
  return R;
}

Se3Controller::Se3Controller(const Se3ControllerParams& p) : params_(p) {
  require(std::isfinite(p.mass_kg) && p.mass_kg > 0.0,
          "mass_kg must be > 0, got " + std::to_string(p.mass_kg));
  require(std::isfinite(p.gravity_mps2) && p.gravity_mps2 > 0.0, "gravity_mps2 must be > 0");
  require(finite_nonneg(p.kp) && finite_nonneg(p.kv) && finite_nonneg(p.ki) && finite_nonneg(p.kq),
          "gains kp, kv, ki, kq must be finite and >= 0");
  require(finite_nonneg(p.integral_limit_mps2), "integral_limit_mps2 must be >= 0");
  require(std::isfinite(p.max_tilt_rad) && p.max_tilt_rad > 0.0 &&
              p.max_tilt_rad < 0.5 * std::numbers::pi,
          "max_tilt_rad must be in (0, pi/2), got " + std::to_string(p.max_tilt_rad));
  require(std::isfinite(p.thrust_min_n) && std::isfinite(p.thrust_max_n) && p.thrust_min_n > 0.0 &&
              p.thrust_max_n > p.thrust_min_n,
          "need 0 < thrust_min_n < thrust_max_n");
  require(p.thrust_max_n > p.mass_kg * p.gravity_mps2,
          "thrust_max_n must exceed the weight m g, got " + std::to_string(p.thrust_max_n));
  require(std::isfinite(p.min_vertical_thrust_ratio) && p.min_vertical_thrust_ratio >= 0.0 &&
              p.min_vertical_thrust_ratio < 1.0,
          "min_vertical_thrust_ratio must be in [0, 1), got " +
              std::to_string(p.min_vertical_thrust_ratio));
  require(std::isfinite(p.max_body_rate_radps) && p.max_body_rate_radps > 0.0,
          "max_body_rate_radps must be > 0");
}

Se3Output Se3Controller::update(const UavState& x, const Reference& ref, double dt_s) {
  const Se3ControllerParams& p = params_;
  Se3Output out;
  const bool state_ok =
      x.p_w.allFinite() && x.v_w.allFinite() && x.R_w_b.allFinite() && x.omega_b.allFinite();
  const bool ref_ok = ref.p_w.allFinite() && ref.v_w.allFinite() && ref.a_w.allFinite() &&
                      ref.j_w.allFinite() && std::isfinite(ref.heading_rad) &&
                      std::isfinite(ref.heading_rate_radps);
  if (!state_ok || !ref_ok || !std::isfinite(dt_s)) {
    out.status.invalid_input = true;
    out.thrust_n = std::clamp(p.mass_kg * p.gravity_mps2, p.thrust_min_n, p.thrust_max_n);
    out.R_w_d = state_ok ? x.R_w_b : Eigen::Matrix3d::Identity();
    return out;
  }
  const Eigen::Vector3d e_p = x.p_w - ref.p_w;
  const Eigen::Vector3d e_v = x.v_w - ref.v_w;
  if (dt_s > 0.0) {
    integral_w_ += (p.ki.array() * e_p.array()).matrix() * dt_s;
    integral_w_ = integral_w_.cwiseMax(-p.integral_limit_mps2).cwiseMin(p.integral_limit_mps2);
  }
  const Eigen::Vector3d a_fb =
      -(p.kp.array() * e_p.array()).matrix() - (p.kv.array() * e_v.array()).matrix() - integral_w_;
  Eigen::Vector3d f_d =
      p.mass_kg * (a_fb + ref.a_w - disturbance_w_ + Eigen::Vector3d(0.0, 0.0, p.gravity_mps2));

  // Tilt limit: keep the vertical component, shrink the horizontal one.
  const double tan_tilt = std::tan(p.max_tilt_rad);
  const double fz_min = std::max(p.thrust_min_n * std::cos(p.max_tilt_rad),
                                 p.min_vertical_thrust_ratio * p.mass_kg * p.gravity_mps2);
  if (f_d.z() < fz_min) {
    f_d.z() = fz_min;
    out.status.tilt_limited = true;
  }
  const double f_h = std::hypot(f_d.x(), f_d.y());
  const double f_h_max = f_d.z() * tan_tilt;
  if (f_h > f_h_max) {
    f_d.x() *= f_h_max / f_h;
    f_d.y() *= f_h_max / f_h;
    out.status.tilt_limited = true;
  }
  // Collective thrust along the current body z (Lee eq. 13) with saturation.
  const Eigen::Vector3d b3 = x.R_w_b.col(2);
  double thrust = f_d.dot(b3);
  if (thrust < p.thrust_min_n || thrust > p.thrust_max_n) {
    thrust = std::clamp(thrust, p.thrust_min_n, p.thrust_max_n);
    out.status.thrust_saturated = true;
  }
  const Eigen::Vector3d b3d = f_d.normalized();
  const Eigen::Matrix3d R_d = attitude_from_thrust_and_heading(b3d, ref.heading_rad);

  // Attitude error (Lee eq. 10) and the body-rate command.
  const Eigen::Matrix3d E = R_d.transpose() * x.R_w_b - x.R_w_b.transpose() * R_d;
  const Eigen::Vector3d e_R = 0.5 * math::vee(E);
  Eigen::Vector3d omega_cmd = -(p.kq.array() * e_R.array()).matrix();
  if (p.use_rate_feedforward && !out.status.tilt_limited) {
    // Differential flatness: the jerk normal to b3d turns the thrust direction,
    // d(b3d)/dt = (I - b3d b3d^T) m j / |f_d|. The magnitude is the desired force's, not the
    // thrust along the current b3: a UAV tilted away from b3d has a small f_d . b3, and
    // dividing by it turned the feed-forward into a positive feedback (a 60 deg error gave
    // 2x the rate, which grew the error). A limited f_d no longer follows the reference's
    // acceleration, so its jerk says nothing about how b3d turns: no feed-forward then.
    const double thrust_ff = std::max(f_d.norm(), fz_min);
    const Eigen::Vector3d h = (p.mass_kg / thrust_ff) * (ref.j_w - b3d.dot(ref.j_w) * b3d);
    const Eigen::Vector3d omega_d_d(-h.dot(R_d.col(1)), h.dot(R_d.col(0)),
                                    ref.heading_rate_radps * b3d.z());
    omega_cmd += x.R_w_b.transpose() * R_d * omega_d_d;
  }
  const double rate = omega_cmd.norm();
  if (rate > p.max_body_rate_radps) {
    omega_cmd *= p.max_body_rate_radps / rate;
    out.status.rate_limited = true;
  }
  out.thrust_n = thrust;
  out.omega_cmd_b = omega_cmd;
  out.R_w_d = R_d;
  out.f_d_w = f_d;
  out.e_R = e_R;
  return out;
}

}  // namespace deckland::control
