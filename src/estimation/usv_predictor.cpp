#include "deckland/estimation/usv_predictor.hpp"

#include <cmath>
#include <stdexcept>
#include <type_traits>

#include "deckland/estimation/state_access.hpp"
#include "deckland/math/rotation.hpp"

namespace deckland::estimation {

math::EulerState pad_state(const StateVector& x, const Eigen::Vector3d& r_b_pad) {
  math::EulerState s = cog_of(x);
  const Eigen::Matrix3d R_w_b = math::rotation_from_euler(s.euler);
  const Eigen::Vector3d omega_b = math::body_rate_from_euler_rate(s.euler, s.euler_rate);
  s.p_w += R_w_b * r_b_pad;
  s.v_w += R_w_b * omega_b.cross(r_b_pad);
  return s;
}

Matrix12 pad_jacobian_cog(const StateVector& x, const Eigen::Vector3d& r_b_pad) {
  // Columns in EulerState order [p, euler, v, euler_rate]: p and v are unit columns.
  namespace idx = math::idx;
  Matrix12 J = Matrix12::Zero();
  for (int j = 0; j < 3; ++j) {
    J(idx::kX + j, idx::kX + j) = 1.0;
    J(idx::kVx + j, idx::kVx + j) = 1.0;
  }
  StateVector xp = x;
  for (int c :
       {idx::kRoll, idx::kPitch, idx::kYaw, idx::kRollRate, idx::kPitchRate, idx::kYawRate}) {
    const int j = kCogIndex[static_cast<std::size_t>(c)];
    const double h = 1e-6 * std::max(1.0, std::abs(x(j)));
    xp(j) = x(j) + h;
    const math::Vector12 a = pad_state(xp, r_b_pad).to_vector();
    xp(j) = x(j) - h;
    const math::Vector12 b = pad_state(xp, r_b_pad).to_vector();
    xp(j) = x(j);
    J.col(c) = (a - b) / (2.0 * h);
  }
  return J;
}

Eigen::Matrix<double, 12, kNs> pad_jacobian(const StateVector& x, const Eigen::Vector3d& r_b_pad) {
  const Matrix12 Jc = pad_jacobian_cog(x, r_b_pad);
  Eigen::Matrix<double, 12, kNs> J = Eigen::Matrix<double, 12, kNs>::Zero();
  for (int c = 0; c < 12; ++c) J.col(kCogIndex[static_cast<std::size_t>(c)]) = Jc.col(c);
  return J;
}

UsvPredictor::UsvPredictor(double step_s) : step_s_(step_s) {
  if (!(step_s > 0.0) || !std::isfinite(step_s)) {
    throw std::invalid_argument("UsvPredictor: step_s must be positive and finite");
  }
}

namespace {
using CogRows = UsvPredictor::CogRows;

/// Calls f(j, rows, offset) for the six DOF blocks j (x, y, z, roll, pitch, rest), whose
/// CoG states are kCogIndex[j] (the block's first state) and kCogIndex[6 + j] (its second).
template <class F>
void for_each_block(const CogRows& S, F&& f) {
  f(0, S.horizontal[0], sidx::kX);
  f(1, S.horizontal[1], sidx::kY);
  f(2, S.restoring[0], sidx::kZ);
  f(3, S.restoring[1], sidx::kRoll);
  f(4, S.restoring[2], sidx::kPitch);
  f(5, S.rest, sidx::kRest);
}
template <class Rows>
constexpr int block_size() {
  return std::remove_cvref_t<Rows>::ColsAtCompileTime;
}

/// The CoG block of F^k P F^kT, S_k P S_k^T, in kCogIndex order, from the rows S = S_k.
Matrix12 cog_block_of_propagated(const CogRows& S, const StateMatrix& P) {
  Eigen::Matrix<double, 12, kNs> SP;
  for_each_block(S, [&](int j, const auto& rows, int o) {
    constexpr int B = block_size<decltype(rows)>();
    SP.row(j).noalias() = rows.row(0) * P.middleRows<B>(o);
    SP.row(6 + j).noalias() = rows.row(1) * P.middleRows<B>(o);
  });
  Matrix12 C;
  for_each_block(S, [&](int j, const auto& rows, int o) {
    constexpr int B = block_size<decltype(rows)>();
    C.col(j).noalias() = SP.middleCols<B>(o) * rows.row(0).transpose();
    C.col(6 + j).noalias() = SP.middleCols<B>(o) * rows.row(1).transpose();
  });
  return C;
}

Matrix12 cog_block(const StateMatrix& P) {
  Matrix12 C;
  for (int i = 0; i < 12; ++i) {
    for (int j = 0; j < 12; ++j) {
      C(i, j) = P(kCogIndex[static_cast<std::size_t>(i)], kCogIndex[static_cast<std::size_t>(j)]);
    }
  }
  return C;
}

/// The pad's state and covariance J P_cog J^T from the state x and the CoG block of its
/// covariance.
void fill(const StateVector& x, const Matrix12& P_cog, const Eigen::Vector3d& r,
          math::EulerState& s, Matrix12& C) {
  s = pad_state(x, r);
  s.euler.z() = math::wrap_angle(s.euler.z());
  const Matrix12 J = pad_jacobian_cog(x, r);
  C = J * P_cog * J.transpose();
  C = (0.5 * (C + C.transpose())).eval();
}
}  // namespace

void UsvPredictor::precompute_cog_propagation() {
  // S_1 = the CoG rows of F; S_{k+1} = S_k F, block by block.
  CogRows S;
  for (int i = 0; i < 2; ++i) {
    const auto u = static_cast<std::size_t>(i);
    S.horizontal[u] = step_model_.F_h[u].topRows<2>();
  }
  for (int i = 0; i < 3; ++i) {
    const auto u = static_cast<std::size_t>(i);
    S.restoring[u] = step_model_.F_r[u].topRows<2>();
  }
  S.rest = step_model_.F_rest.topRows<2>();
  // Q_k: the accumulated process noise, a zero covariance propagated k times.
  StateMatrix P_noise = StateMatrix::Zero();
  for (int k = 0; k < kPredictionSteps; ++k) {
    const auto u = static_cast<std::size_t>(k);
    cog_rows_[u] = S;
    step_model_.propagate_covariance(P_noise);
    cog_noise_[u] = cog_block(P_noise);
    for (int i = 0; i < 2; ++i) {
      const auto b = static_cast<std::size_t>(i);
      S.horizontal[b] = (S.horizontal[b] * step_model_.F_h[b]).eval();
    }
    for (int i = 0; i < 3; ++i) {
      const auto b = static_cast<std::size_t>(i);
      S.restoring[b] = (S.restoring[b] * step_model_.F_r[b]).eval();
    }
    S.rest = (S.rest * step_model_.F_rest).eval();
  }
}

bool UsvPredictor::start_state(const UsvEstimator& est, double t_start, StateVector& x,
                               StateMatrix* P) {
  const double lead = t_start - est.time();
  if (!est.initialized() || !std::isfinite(t_start) || lead < -1e-9 || lead > 1.0) return false;
  const UsvModelParams& mp = est.params().model;
  if (!have_model_ || !(cached_params_ == mp) || !(cached_freq_ == est.frequencies())) {
    step_model_ = discretize(mp, est.frequencies(), step_s_);
    cached_params_ = mp;
    cached_freq_ = est.frequencies();
    precompute_cog_propagation();
    have_model_ = true;
  }
  x = est.x();
  if (P != nullptr) *P = est.P();
  if (lead > 1e-9) {
    const DiscreteModel frac = discretize(mp, est.frequencies(), lead);
    frac.propagate_mean(x);
    if (P != nullptr) frac.propagate_covariance(*P);
  }
  return true;
}

bool UsvPredictor::predict(const UsvEstimator& est, double t_start, PadPrediction& out) {
  out.valid = false;
  StateVector x;
  StateMatrix P;
  if (!start_state(est, t_start, x, &P)) return false;
  const Eigen::Vector3d& r = est.params().r_b_pad;
  out.t0 = t_start;
  fill(x, cog_block(P), r, out.now, out.now_cov);
  for (int i = 0; i < kPredictionSteps; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    step_model_.propagate_mean(x);
    out.t[k] = t_start + (i + 1) * step_s_;
    const Matrix12 P_cog = cog_block_of_propagated(cog_rows_[k], P) + cog_noise_[k];
    fill(x, P_cog, r, out.samples[k], out.cov[k]);
  }
  out.valid = true;
  return true;
}

bool UsvPredictor::predict_motion(const UsvEstimator& est, double t_start,
                                  std::span<math::EulerState> out) {
  StateVector x;
  if (!start_state(est, t_start, x, nullptr)) return false;
  const Eigen::Vector3d& r = est.params().r_b_pad;
  for (math::EulerState& s : out) {
    step_model_.propagate_mean(x);
    s = pad_state(x, r);
  }
  return true;
}

void constant_velocity_prediction(const math::EulerState& now, double t0, double step_s,
                                  PadPrediction& out) {
  out.valid = true;
  out.t0 = t0;
  out.now = now;
  out.now_cov.setZero();
  for (int i = 0; i < kPredictionSteps; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const double h = (i + 1) * step_s;
    math::EulerState s = now;
    s.p_w += now.v_w * h;
    s.euler += now.euler_rate * h;
    s.euler.z() = math::wrap_angle(s.euler.z());
    out.t[k] = t0 + h;
    out.samples[k] = s;
    out.cov[k].setZero();
  }
}

}  // namespace deckland::estimation
