/// @file
/// The MPC-NE baseline's pad pose filter (pose_cv_kf.hpp).
#include "deckland/baseline/pose_cv_kf.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace deckland::baseline {
namespace {

using Cov = PoseCvKf::Cov;

Cov transition(double h) {
  Cov F = Cov::Identity();
  for (int i = 0; i < 4; ++i) F(i, 4 + i) = h;
  return F;
}

}  // namespace

void PoseCvKfParams::validate() const {
  auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      throw std::invalid_argument(std::string("PoseCvKfParams.") + name +
                                  ": expected a positive number, got " + std::to_string(v));
    }
  };
  positive(r_xy, "r_xy");
  positive(r_z, "r_z");
  positive(r_heading, "r_heading");
  positive(q_xy, "q_xy");
  positive(q_z, "q_z");
  positive(q_heading, "q_heading");
  positive(q_v_xy, "q_v_xy");
  positive(q_v_z, "q_v_z");
  positive(q_heading_rate, "q_heading_rate");
  positive(step_s, "step_s");
  positive(p0, "p0");
  if (!(water_drag >= 0.0) || !std::isfinite(water_drag)) {
    throw std::invalid_argument("PoseCvKfParams.water_drag: expected >= 0, got " +
                                std::to_string(water_drag));
  }
}

PoseCvKf::PoseCvKf(const PoseCvKfParams& params) : params_(params) {
  params_.validate();
  Qc_.diagonal() << params_.q_xy, params_.q_xy, params_.q_z, params_.q_heading, params_.q_v_xy,
      params_.q_v_xy, params_.q_v_z, params_.q_heading_rate;
}

void PoseCvKf::start(double t_s, const Eigen::Vector3d& p_w, double heading_rad) {
  started_ = std::isfinite(t_s) && p_w.allFinite() && std::isfinite(heading_rad);
  if (!started_) return;
  t_s_ = t_s;
  x_.setZero();
  x_.head<3>() = p_w;
  x_(kPsi) = heading_rad;
  P_ = params_.p0 * Cov::Identity();
}

void PoseCvKf::step_state(double h, State& x) const {
  const double c = std::cos(x(kPsi)), s = std::sin(x(kPsi));
  // Body-lateral velocity v_b,y = -s vx + c vy, damped; surge is not.
  const double v_lat = -s * x(kVx) + c * x(kVy);
  const double a_lat = -params_.water_drag * v_lat;
  for (int i = 0; i < 4; ++i) x(i) += h * x(4 + i);
  x(kVx) += h * (-s * a_lat);
  x(kVy) += h * (c * a_lat);
}

void PoseCvKf::step_covariance(double h, Cov& P) const {
  const Cov F = transition(h);
  P = (F * P * F.transpose() + 0.5 * h * (F * Qc_ * F.transpose() + Qc_)).eval();
}

void PoseCvKf::propagate_state(double dt, State& x) const {
  double left = dt;
  while (left > 1e-12) {
    const double h = std::min(left, params_.step_s);
    step_state(h, x);
    left -= h;
  }
}

bool PoseCvKf::update(double t_s, const Eigen::Vector3d& p_w, double heading_rad) {
  if (!started_ || !std::isfinite(t_s) || t_s < t_s_ || !p_w.allFinite() ||
      !std::isfinite(heading_rad)) {
    return false;
  }
  double left = t_s - t_s_;
  while (left > 1e-12) {
    const double h = std::min(left, params_.step_s);
    step_state(h, x_);
    step_covariance(h, P_);
    left -= h;
  }
  t_s_ = t_s;
  // The heading measurement unwrapped to the state's branch.
  const double two_pi = 2.0 * std::numbers::pi;
  const double psi = heading_rad + two_pi * std::round((x_(kPsi) - heading_rad) / two_pi);
  const Eigen::Vector4d z(p_w.x(), p_w.y(), p_w.z(), psi);
  const Eigen::Vector4d innov = z - x_.head<4>();
  Eigen::Matrix4d S = P_.topLeftCorner<4, 4>();
  S.diagonal() += Eigen::Vector4d(params_.r_xy, params_.r_xy, params_.r_z, params_.r_heading);
  const Eigen::LLT<Eigen::Matrix4d> llt(S);
  if (llt.info() != Eigen::Success) return false;
  // K = P H' S^-1 with H = [I 0]: P H' = P.leftCols<4>().
  const Eigen::Matrix<double, kN, 4> PHt = P_.leftCols<4>();
  const Eigen::Matrix<double, kN, 4> K = llt.solve(PHt.transpose()).transpose();
  x_ += K * innov;
  P_ -= K * PHt.transpose();
  P_ = (0.5 * (P_ + P_.transpose())).eval();
  return true;
}

bool PoseCvKf::predict(double t_s, State& out) const {
  if (!started_ || !std::isfinite(t_s) || t_s < t_s_) return false;
  out = x_;
  propagate_state(t_s - t_s_, out);
  return true;
}

double PoseCvKf::xy_variance(double t_s) const {
  if (!started_ || !std::isfinite(t_s)) return std::numeric_limits<double>::quiet_NaN();
  const double dt = std::max(0.0, t_s - t_s_);
  Cov P = P_;
  step_covariance(dt, P);
  return P(kX, kX) + P(kY, kY);
}

}  // namespace deckland::baseline
