#include "deckland/estimation/usv_estimator.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "deckland/estimation/chi_square.hpp"
#include "deckland/estimation/state_access.hpp"
#include "deckland/math/rotation.hpp"

namespace deckland::estimation {

namespace {

constexpr long kNoStep = std::numeric_limits<long>::max();

void zero_oscillator(StateVector& x, StateMatrix& P, int k) {
  for (int d = 0; d < kNumWaveDofs; ++d) {
    const int o = dof_osc_offset(static_cast<WaveDof>(d)) + 2 * k;
    x.segment<2>(o).setZero();
    P.middleRows<2>(o).setZero();
    P.middleCols<2>(o).setZero();
  }
}

void init_oscillator(const UsvModelParams& p, const WaveFrequencies& f, StateVector& x,
                     StateMatrix& P, int k) {
  zero_oscillator(x, P, k);
  const std::array<const DofModelParams*, kNumWaveDofs> dofs{&p.surge, &p.sway, &p.heave, &p.roll,
                                                             &p.pitch};
  const double w = f.omega_radps[static_cast<std::size_t>(k)];
  if (!(w > 0.0)) return;
  for (int d = 0; d < kNumWaveDofs; ++d) {
    const int o = dof_osc_offset(static_cast<WaveDof>(d)) + 2 * k;
    const double q = oscillator_noise_psd(*dofs[static_cast<std::size_t>(d)], w,
                                          p.wave_damping_ratio, f.active());
    const double var = oscillator_stationary_variance(q, w, p.wave_damping_ratio);
    P(o, o) = var;
    P(o + 1, o + 1) = w * w * var;
  }
}

/// Keeps an oscillator's amplitude and phase when its frequency changes from w_old to
/// w_new: xi = A cos(phi), xi_dot = -w A sin(phi), so xi_dot scales with w.
void rescale_oscillator(StateVector& x, StateMatrix& P, int k, double w_old, double w_new) {
  const double s = w_new / w_old;
  for (int d = 0; d < kNumWaveDofs; ++d) {
    const int o = dof_osc_offset(static_cast<WaveDof>(d)) + 2 * k + 1;
    x(o) *= s;
    P.row(o) *= s;
    P.col(o) *= s;
  }
}

}  // namespace

const char* channel_name(Channel c) {
  switch (c) {
    case Channel::kGnssPosition:
      return "gnss_position";
    case Channel::kGnssVelocity:
      return "gnss_velocity";
    case Channel::kImuAttitude:
      return "imu_attitude";
    case Channel::kImuRate:
      return "imu_rate";
    case Channel::kImuSpecificForce:
      return "imu_specific_force";
    case Channel::kTagPose:
      return "apriltag_pose";
    case Channel::kUvdarPosition:
      return "uvdar_position";
    case Channel::kUvdarYaw:
      return "uvdar_yaw";
    case Channel::kDeckRange:
      return "deck_range";
    case Channel::kCount:
      break;
  }
  return "unknown";
}

UsvEstimator::UsvEstimator(const UsvEstimatorParams& p)
    : params_(p),
      identifier_(p.identifier),
      encounter_({p.encounter_velocity_tau_s, p.identifier.omega_min_radps, p.gravity_mps2},
                 p.initial_frequencies) {
  validate(p.model);
  auto bad = [](const std::string& what) {
    throw std::invalid_argument("UsvEstimatorParams." + what);
  };
  if (!(p.dt_s > 0.0) || !std::isfinite(p.dt_s) || p.dt_s > 0.1) bad("dt_s must be in (0, 0.1]");
  if (!(p.max_delay_s >= 0.0) || !std::isfinite(p.max_delay_s) || p.max_delay_s > 5.0)
    bad("max_delay_s must be in [0, 5]");
  if (p.measurement_capacity < 16 || p.measurement_capacity > 100000)
    bad("measurement_capacity must be in [16, 100000]");
  if (!(p.gate_probability > 0.5 && p.gate_probability < 1.0))
    bad("gate_probability must be in (0.5, 1)");
  if (p.max_consecutive_rejections < 1) bad("max_consecutive_rejections must be >= 1");
  if (!(p.reidentify_period_s > 0.0)) bad("reidentify_period_s must be > 0");
  if (!(p.frequency_change_tol_radps >= 0.0)) bad("frequency_change_tol_radps must be >= 0");
  if (!p.r_b_pad.allFinite()) bad("r_b_pad must be finite");
  if (!(p.specific_force_model_std_mps2 >= 0.0)) bad("specific_force_model_std_mps2 must be >= 0");
  if (!(p.gravity_mps2 > 0.0)) bad("gravity_mps2 must be > 0");
  if (!(p.imu_heading_white_std_rad >= 0.0) || !std::isfinite(p.imu_heading_white_std_rad)) {
    throw std::invalid_argument("UsvEstimatorParams.imu_heading_white_std_rad must be >= 0");
  }
  if (!(p.gnss_white_std_h_m >= 0.0) || !(p.gnss_white_std_v_m >= 0.0) ||
      !std::isfinite(p.gnss_white_std_h_m) || !std::isfinite(p.gnss_white_std_v_m))
    bad("gnss_white_std_*_m must be finite and >= 0");
  if (!std::isfinite(p.heave_equilibrium_m)) bad("heave_equilibrium_m must be finite");
  for (double s : {p.init_position_std_m, p.init_velocity_std_mps, p.init_attitude_std_rad,
                   p.init_yaw_std_rad, p.init_rate_std_radps, p.init_heave_equilibrium_std_m,
                   p.init_trim_std_rad, p.init_gyro_bias_std_radps}) {
    if (!(s >= 0.0) || !std::isfinite(s)) bad("init_*_std must be finite and >= 0");
  }
  for (double w : p.initial_frequencies.omega_radps) {
    if (!std::isfinite(w) || w < 0.0 || w > 20.0)
      bad("initial_frequencies must be in [0, 20] rad/s (0 = inactive)");
  }
  if (!(p.measurement_noise_scale > 0.0) || !std::isfinite(p.measurement_noise_scale)) {
    bad("measurement_noise_scale must be a positive factor");
  }
  freq_ = p.initial_frequencies;
  model_ = discretize(p.model, freq_, p.dt_s);
  refresh_accel_rows();
  const auto hist = static_cast<std::size_t>(std::ceil(p.max_delay_s / p.dt_s)) + 2;
  history_.resize(hist);
  queue_.reserve(static_cast<std::size_t>(p.measurement_capacity));
  for (int m = 1; m <= 6; ++m) {
    gate_[static_cast<std::size_t>(m)] = chi_square_quantile(p.gate_probability, m);
  }
  last_nis_.fill(std::numeric_limits<double>::quiet_NaN());
}

void UsvEstimator::refresh_accel_rows() {
  const StateMatrix A = continuous_A(params_.model, freq_);
  accel_rows_.row(0) = A.row(sidx::kVx);
  accel_rows_.row(1) = A.row(sidx::kVy);
  accel_rows_.row(2) = A.row(sidx::kVz);
  // The IMU does not see the drift acceleration: its specific force is g times the boat's
  // tilt plus the acceleration, and the AHRS tilt error (0.5 deg, sensing::UsvImuParams) puts
  // g x 0.5 deg = 0.09 m/s^2 into the horizontal channel, as much as the drift's own
  // 0.1 m/s^2. Fed to the state, that offset would become a velocity error; the drift
  // acceleration is observed through the velocity it makes (GNSS, tags, UVDAR).
  accel_rows_.col(sidx::kAx).setZero();
  accel_rows_.col(sidx::kAy).setZero();
  n_accel_cols_ = 0;
  for (int j = 0; j < kNs; ++j) {
    if (!accel_rows_.col(j).isZero(0.0)) accel_cols_[static_cast<std::size_t>(n_accel_cols_++)] = j;
  }
}

StateMatrix UsvEstimator::initial_covariance() const {
  const UsvEstimatorParams& p = params_;
  StateVector d = StateVector::Zero();
  auto sq = [](double s) { return s * s; };
  d(sidx::kX) = d(sidx::kY) = d(sidx::kZ) = sq(p.init_position_std_m);
  d(sidx::kVx) = d(sidx::kVy) = d(sidx::kVz) = sq(p.init_velocity_std_mps);
  d(sidx::kAx) = sq(p.model.surge.drift_accel_std);  // stationary
  d(sidx::kAy) = sq(p.model.sway.drift_accel_std);
  d(sidx::kRoll) = d(sidx::kPitch) = sq(p.init_attitude_std_rad);
  d(sidx::kYaw) = sq(p.init_yaw_std_rad);
  d(sidx::kRollRate) = d(sidx::kPitchRate) = d(sidx::kYawRate) = sq(p.init_rate_std_radps);
  d(sidx::kZ0) = sq(p.init_heave_equilibrium_std_m);
  d(sidx::kRoll0) = d(sidx::kPitch0) = sq(p.init_trim_std_rad);
  d(sidx::kGnssBias) = d(sidx::kGnssBias + 1) = sq(p.model.gnss_bias_std_h_m);
  d(sidx::kGnssBias + 2) = sq(p.model.gnss_bias_std_v_m);
  for (int i = 0; i < 3; ++i) d(sidx::kGyroBias + i) = sq(p.init_gyro_bias_std_radps);
  d(sidx::kHeadingBias) = sq(p.model.heading_bias_std_rad);
  StateMatrix P = d.asDiagonal();
  StateVector x = StateVector::Zero();
  for (int k = 0; k < kMaxOscillators; ++k) init_oscillator(p.model, freq_, x, P, k);
  return P;
}

void UsvEstimator::initialize(double t, const math::EulerState& cog) {
  StateVector x0 = StateVector::Zero();
  set_cog(x0, cog);
  x0(sidx::kZ0) = params_.heave_equilibrium_m;
  initialize(t, x0, initial_covariance());
}

void UsvEstimator::initialize(double t, const StateVector& x0, const StateMatrix& P0) {
  if (!std::isfinite(t) || !x0.allFinite() || !P0.allFinite()) {
    throw std::invalid_argument("UsvEstimator::initialize: non-finite time, state or covariance");
  }
  initialized_ = true;
  t0_ = t;
  step_ = 0;
  first_step_ = 0;
  time_ = t;
  x_ = x0;
  P_ = 0.5 * (P0 + P0.transpose());
  encounter_.reset_velocity(Eigen::Vector2d(x0(sidx::kVx), x0(sidx::kVy)));
  for (HistoryEntry& h : history_) h.step = std::numeric_limits<long>::min();
  queue_.clear();
  replay_from_ = kNoStep;
  store_history(0);
}

long UsvEstimator::step_of(double t) const {
  return std::lround((t - t0_) / params_.dt_s);
}

void UsvEstimator::store_history(long step) {
  HistoryEntry& h = history_[static_cast<std::size_t>(step % static_cast<long>(history_.size()))];
  h.step = step;
  h.x = x_;
  h.P = P_;
}

void UsvEstimator::advance_to(double t_now) {
  if (!std::isfinite(t_now)) return;
  maybe_identify(t_now);
  if (!initialized_) return;
  long K = static_cast<long>(std::floor((t_now - t0_) / params_.dt_s + 1e-9));
  K = std::max(K, step_);
  long start = step_;
  if (replay_from_ <= step_) {
    start = replay_from_ - 1;
    const HistoryEntry& h =
        history_[static_cast<std::size_t>(start % static_cast<long>(history_.size()))];
    x_ = h.x;
    P_ = h.P;
  }
  replay_from_ = kNoStep;
  auto it = std::upper_bound(queue_.begin(), queue_.end(), start,
                             [](long s, const Entry& e) { return s < e.step; });
  for (long k = start + 1; k <= K; ++k) {
    model_.propagate_mean(x_);
    model_.propagate_covariance(P_);
    x_(sidx::kYaw) = math::wrap_angle(x_(sidx::kYaw));
    for (; it != queue_.end() && it->step == k; ++it) apply(*it);
    store_history(k);
  }
  const double t_prev = time_;
  step_ = K;
  time_ = t0_ + static_cast<double>(K) * params_.dt_s;
  // The oscillators follow the encounter frequencies as the boat's velocity changes.
  encounter_.observe_velocity(Eigen::Vector2d(x_(sidx::kVx), x_(sidx::kVy)), time_ - t_prev);
  if (encounter_.directional()) apply_frequencies(encounter_.encounter());
  // Forget measurements that can no longer be replayed (lazily, to avoid shifting often).
  if (queue_.size() > queue_.capacity() / 2) {
    const long oldest = std::max(first_step_, step_ - static_cast<long>(history_.size()) + 1);
    auto end =
        std::find_if(queue_.begin(), queue_.end(), [&](const Entry& e) { return e.step > oldest; });
    queue_.erase(queue_.begin(), end);
  }
}

void UsvEstimator::maybe_identify(double t_now) {
  if (!params_.identify_inline || !identification_due(t_now)) return;
  const WaveIdResult r = identifier_.identify(last_imu_t_);
  if (!r.valid) return;  // not enough history yet: try again at the next call
  last_id_time_ = t_now;
  adopt_identification(r);
}

bool UsvEstimator::identification_due(double t_now) const {
  return params_.identify_frequencies && std::isfinite(last_imu_t_) &&
         t_now - last_id_time_ >= params_.reidentify_period_s;
}

void UsvEstimator::snapshot_identification(double t_now, WaveIdentificationJob& job) {
  job.prepare(identifier_, last_imu_t_, t_now);
  last_id_time_ = t_now;
}

void UsvEstimator::adopt_identification(const WaveIdResult& r) {
  if (!r.valid) {
    last_id_time_ = -std::numeric_limits<double>::infinity();
    return;
  }
  last_id_ = r;
  ++identifications_;
  encounter_.identified(r, freq_);
  apply_frequencies(encounter_.encounter());
}

void UsvEstimator::set_frequencies(const WaveFrequencies& f_in) {
  encounter_.set_fixed(reorder_to_slots(freq_, f_in));
  apply_frequencies(encounter_.encounter());
}

void UsvEstimator::apply_frequencies(const WaveFrequencies& f) {
  bool changed = false;
  for (int k = 0; k < kMaxOscillators; ++k) {
    const double a = freq_.omega_radps[static_cast<std::size_t>(k)];
    const double b = f.omega_radps[static_cast<std::size_t>(k)];
    if ((a > 0.0) != (b > 0.0) || std::abs(a - b) > params_.frequency_change_tol_radps)
      changed = true;
  }
  if (!changed) return;
  const WaveFrequencies old = freq_;
  freq_ = f;
  model_ = discretize(params_.model, freq_, params_.dt_s);
  refresh_accel_rows();
  for (int k = 0; k < kMaxOscillators; ++k) {
    const double w_was = old.omega_radps[static_cast<std::size_t>(k)];
    const double w_now = freq_.omega_radps[static_cast<std::size_t>(k)];
    const bool was = w_was > 0.0;
    const bool now = w_now > 0.0;
    if (was && now) {
      if (w_was == w_now) continue;
      rescale_oscillator(x_, P_, k, w_was, w_now);
      for (HistoryEntry& h : history_) rescale_oscillator(h.x, h.P, k, w_was, w_now);
      continue;
    }
    if (was == now) continue;
    auto fix = [&](StateVector& x, StateMatrix& P) {
      if (now) {
        init_oscillator(params_.model, freq_, x, P, k);
      } else {
        zero_oscillator(x, P, k);
      }
    };
    fix(x_, P_);
    for (HistoryEntry& h : history_) fix(h.x, h.P);
  }
}

math::EulerState UsvEstimator::cog_state() const {
  return cog_of(x_);
}

Matrix12 UsvEstimator::cog_covariance() const {
  Matrix12 C;
  for (int i = 0; i < 12; ++i) {
    for (int j = 0; j < 12; ++j) {
      C(i, j) = P_(kCogIndex[static_cast<std::size_t>(i)], kCogIndex[static_cast<std::size_t>(j)]);
    }
  }
  return C;
}

}  // namespace deckland::estimation
