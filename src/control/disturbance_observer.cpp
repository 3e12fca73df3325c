/// @file
/// The UAV's external-acceleration observer (disturbance_observer.hpp).
#include "deckland/control/disturbance_observer.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace deckland::control {

void DisturbanceObserverParams::validate() const {
  auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      throw std::invalid_argument(std::string("DisturbanceObserverParams.") + name +
                                  ": expected a positive number, got " + std::to_string(v));
    }
  };
  positive(bandwidth_radps, "bandwidth_radps");
  positive(max_accel_mps2, "max_accel_mps2");
  positive(max_gap_s, "max_gap_s");
}

DisturbanceObserver::DisturbanceObserver(const DisturbanceObserverParams& params, double mass_kg,
                                         double gravity_mps2)
    : params_(params), mass_kg_(mass_kg), gravity_mps2_(gravity_mps2) {
  params_.validate();
  if (!(mass_kg > 0.0) || !(gravity_mps2 > 0.0)) {
    throw std::invalid_argument("DisturbanceObserver: mass and gravity must be positive");
  }
}

void DisturbanceObserver::reset() {
  v_hat_.setZero();
  d_hat_.setZero();
  t_last_ = std::numeric_limits<double>::quiet_NaN();
  a_thrust_prev_.setZero();
  frozen_ = false;
}

bool DisturbanceObserver::update(double t_s, const Eigen::Vector3d& v_w,
                                 const Eigen::Matrix3d& R_w_c, double thrust_n) {
  if (!std::isfinite(t_s) || !v_w.allFinite() || !R_w_c.allFinite() || !std::isfinite(thrust_n)) {
    return false;
  }
  const Eigen::Vector3d a_thrust =
      R_w_c.col(2) * (thrust_n / mass_kg_) - Eigen::Vector3d(0.0, 0.0, gravity_mps2_);
  const double dt = t_s - t_last_;
  if (std::isnan(t_last_) || !(dt > 0.0) || dt > params_.max_gap_s) {
    // (Re)start: the velocity state from the measurement, d_hat kept.
    v_hat_ = v_w;
    t_last_ = t_s;
    a_thrust_prev_ = a_thrust;
    return true;
  }
  const double w = params_.bandwidth_radps;
  const Eigen::Vector3d e = v_w - v_hat_;
  // The thrust of the interval: the command held since the previous sample.
  v_hat_ += dt * (a_thrust_prev_ + d_hat_ + 2.0 * w * e);
  if (!frozen_) {
    d_hat_ += dt * (w * w) * e;
    const double c = params_.max_accel_mps2;
    d_hat_ = d_hat_.cwiseMax(-c).cwiseMin(c);
  }
  t_last_ = t_s;
  a_thrust_prev_ = a_thrust;
  return true;
}

}  // namespace deckland::control
