#include "deckland/sensing/uav_odometry.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "deckland/math/rotation.hpp"

namespace deckland::sensing {

namespace {
void check_nonneg(double v, const char* what) {
  if (!std::isfinite(v) || v < 0.0)
    throw std::invalid_argument(std::string(what) + " must be finite and >= 0");
}
double ss2(const BiasParams& p) {
  const double s = p.steady_state_sigma();
  return std::isfinite(s) ? s * s : p.initial_sigma * p.initial_sigma;
}
}  // namespace

UavOdometryModel::UavOdometryModel(const UavOdometryParams& params, std::uint64_t seed, double t0_s)
    : params_(params), rng_(seed), clock_(params.rate_hz, t0_s), t_last_s_(t0_s) {
  check_nonneg(params_.sigma_pos_white_m, "UavOdometryParams.sigma_pos_white_m");
  check_nonneg(params_.sigma_vel_white_mps, "UavOdometryParams.sigma_vel_white_mps");
  check_nonneg(params_.sigma_att_white_rad, "UavOdometryParams.sigma_att_white_rad");
  check_nonneg(params_.sigma_rate_white_radps, "UavOdometryParams.sigma_rate_white_radps");
  validate(params_.pos_bias_h, "UavOdometryParams.pos_bias_h");
  validate(params_.pos_bias_v, "UavOdometryParams.pos_bias_v");
  validate(params_.vel_bias, "UavOdometryParams.vel_bias");
  validate(params_.tilt_bias, "UavOdometryParams.tilt_bias");
  validate(params_.yaw_bias, "UavOdometryParams.yaw_bias");
  validate(params_.latency, "UavOdometryParams.latency");
  validate(params_.dropout, "UavOdometryParams.dropout");
  const int n = params_.drift_order;
  if (n != 1 && n != 2) {
    throw std::invalid_argument("UavOdometryParams.drift_order must be 1 or 2, got " +
                                std::to_string(n));
  }
  pos_bias_[0] = Drift(params_.pos_bias_h, n, rng_);
  pos_bias_[1] = Drift(params_.pos_bias_h, n, rng_);
  pos_bias_[2] = Drift(params_.pos_bias_v, n, rng_);
  for (auto& b : vel_bias_) b = Drift(params_.vel_bias, n, rng_);
  att_bias_[0] = Drift(params_.tilt_bias, n, rng_);
  att_bias_[1] = Drift(params_.tilt_bias, n, rng_);
  att_bias_[2] = Drift(params_.yaw_bias, n, rng_);
  dropout_ = BurstLossProcess(params_.dropout, t0_s, rng_);
}

std::optional<UavOdometry> UavOdometryModel::step(double t_s, const BodyTruth& uav) {
  if (!clock_.due(t_s)) return std::nullopt;
  UavOdometry m;
  m.seq = seq_++;
  m.t_meas = t_s;
  m.t_arrival = t_s;
  const double dt = t_s - t_last_s_;
  t_last_s_ = t_s;
  for (auto& b : pos_bias_) b.propagate(dt, rng_);
  for (auto& b : vel_bias_) b.propagate(dt, rng_);
  for (auto& b : att_bias_) b.propagate(dt, rng_);

  if (!uav.p_w.allFinite() || !is_rotation(uav.R_w_x) || !uav.v_w.allFinite() ||
      !uav.omega_x.allFinite()) {
    m.status = MeasurementStatus::kInvalidInput;
    return m;
  }
  if (dropout_.lost(t_s, rng_)) {
    m.status = MeasurementStatus::kDropout;
    return m;
  }
  Eigen::Vector3d dp, dv, dth, dw;
  for (int i = 0; i < 3; ++i) {
    dp[i] = pos_bias_[i].value() + params_.sigma_pos_white_m * n01_(rng_);
    dv[i] = vel_bias_[i].value() + pos_bias_[i].rate() + params_.sigma_vel_white_mps * n01_(rng_);
    dth[i] = att_bias_[i].value() + params_.sigma_att_white_rad * n01_(rng_);
    dw[i] = params_.sigma_rate_white_radps * n01_(rng_);
  }
  m.p_w_c = uav.p_w + dp;
  m.v_w_c = uav.v_w + dv;
  m.R_w_c = so3_exp(dth) * uav.R_w_x;
  m.euler_w_c = math::euler_from_rotation(m.R_w_c);
  m.omega_c = uav.omega_x + dw;

  const double pw2 = params_.sigma_pos_white_m * params_.sigma_pos_white_m;
  const double aw2 = params_.sigma_att_white_rad * params_.sigma_att_white_rad;
  m.cov_pose_w.setZero();
  m.cov_pose_w.diagonal() << pw2 + ss2(params_.pos_bias_h), pw2 + ss2(params_.pos_bias_h),
      pw2 + ss2(params_.pos_bias_v), aw2 + ss2(params_.tilt_bias), aw2 + ss2(params_.tilt_bias),
      aw2 + ss2(params_.yaw_bias);
  m.cov_pose_frame_w = m.cov_pose_w;
  m.cov_pose_frame_w.diagonal().head<3>().setConstant(pw2);
  const double vw2 = params_.sigma_vel_white_mps * params_.sigma_vel_white_mps;
  m.cov_v_w = Eigen::Matrix3d::Identity() * (vw2 + ss2(params_.vel_bias));
  if (params_.drift_order == 2) {  // + the position drift's rate
    const auto rate2 = [](const BiasParams& b) {
      const double s = SmoothGaussMarkov::rate_std(b);
      return s * s;
    };
    m.cov_v_w.diagonal() += Eigen::Vector3d(rate2(params_.pos_bias_h), rate2(params_.pos_bias_h),
                                            rate2(params_.pos_bias_v));
  }
  m.t_arrival = t_s + sample_latency(params_.latency, rng_);
  m.valid = true;
  m.status = MeasurementStatus::kOk;
  return m;
}

}  // namespace deckland::sensing
