#include "deckland/estimation/usv_model.hpp"

#include <unsupported/Eigen/MatrixFunctions>

#include <cmath>
#include <complex>
#include <stdexcept>
#include <string>

namespace deckland::estimation {

namespace {

template <int N>
void van_loan(const BlockModel<N>& m, double dt, Eigen::Matrix<double, N, N>& F,
              Eigen::Matrix<double, N, N>& Qd) {
  Eigen::Matrix<double, 2 * N, 2 * N> M = Eigen::Matrix<double, 2 * N, 2 * N>::Zero();
  M.template topLeftCorner<N, N>() = -m.A * dt;
  M.template topRightCorner<N, N>() = m.Qc * dt;
  M.template bottomRightCorner<N, N>() = m.A.transpose() * dt;
  const Eigen::Matrix<double, 2 * N, 2 * N> E = M.exp();
  F = E.template bottomRightCorner<N, N>().transpose();
  Qd = F * E.template topRightCorner<N, N>();
  Qd = 0.5 * (Qd + Qd.transpose()).eval();
}

// Oscillator rows of a block: states [xi, xi_dot] at offset o.
template <int N>
void add_oscillators(BlockModel<N>& m, int osc0, int accel_row, const DofModelParams& dof,
                     const WaveFrequencies& freq, double zeta) {
  const int active = freq.active();
  for (int k = 0; k < kMaxOscillators; ++k) {
    const double w = freq.omega_radps[static_cast<std::size_t>(k)];
    if (!(w > 0.0)) continue;
    const int o = osc0 + 2 * k;
    m.A(o, o + 1) = 1.0;
    m.A(o + 1, o) = -w * w;
    m.A(o + 1, o + 1) = -2.0 * zeta * w;
    m.A(accel_row, o) = 1.0;  // C_wave = 1 (eq. 2)
    m.Qc(o + 1, o + 1) = oscillator_noise_psd(dof, w, zeta, active);
  }
}

void check_dof(const DofModelParams& d, const char* name, bool restoring) {
  const std::string n(name);
  auto bad = [&](const std::string& what) {
    throw std::invalid_argument("UsvModelParams." + n + ": " + what);
  };
  auto finite_nonneg = [&](double v, const char* f) {
    if (!std::isfinite(v) || v < 0.0) bad(std::string(f) + " must be finite and >= 0");
  };
  finite_nonneg(d.omega_n_radps, "omega_n_radps");
  finite_nonneg(d.damping_1ps, "damping_1ps");
  finite_nonneg(d.accel_noise_psd, "accel_noise_psd");
  finite_nonneg(d.wave_std, "wave_std");
  finite_nonneg(d.equilibrium_rw_psd, "equilibrium_rw_psd");
  finite_nonneg(d.drift_accel_std, "drift_accel_std");
  finite_nonneg(d.drift_accel_tau_s, "drift_accel_tau_s");
  if (d.drift_accel_std > 0.0 && !(d.drift_accel_tau_s > 0.0))
    bad("drift_accel_tau_s must be > 0 when drift_accel_std > 0");
  if (restoring && d.drift_accel_std != 0.0)
    bad("drift_accel_std must be 0 (only surge and sway have the drift acceleration)");
  if (!restoring && d.omega_n_radps != 0.0) bad("omega_n_radps must be 0 (no restoring force)");
  if (restoring && !(d.omega_n_radps > 0.0)) bad("omega_n_radps must be > 0");
}

}  // namespace

int WaveFrequencies::active() const {
  int n = 0;
  for (double w : omega_radps) n += (w > 0.0) ? 1 : 0;
  return n;
}

double oscillator_noise_psd(const DofModelParams& dof, double omega, double zeta, int active) {
  if (!(omega > 0.0) || active <= 0) return 0.0;
  const std::complex<double> h_inv(dof.omega_n_radps * dof.omega_n_radps - omega * omega,
                                   dof.damping_1ps * omega);
  const double sigma_eta = dof.wave_std / std::sqrt(static_cast<double>(active));
  const double sigma_xi = sigma_eta * std::abs(h_inv);
  return 4.0 * zeta * omega * omega * omega * sigma_xi * sigma_xi;
}

double oscillator_stationary_variance(double psd, double omega, double zeta) {
  if (!(omega > 0.0) || !(zeta > 0.0)) return 0.0;
  return psd / (4.0 * zeta * omega * omega * omega);
}

BlockModel<kHorizontalBlock> horizontal_block(const DofModelParams& dof,
                                              const WaveFrequencies& freq, double zeta) {
  BlockModel<kHorizontalBlock> m;
  m.A(0, 1) = 1.0;
  m.A(1, 1) = -dof.damping_1ps;
  m.Qc(1, 1) = dof.accel_noise_psd;
  add_oscillators(m, 2, 1, dof, freq, zeta);
  constexpr int a = kHorizontalBlock - 1;  // the Singer acceleration
  if (dof.drift_accel_std > 0.0) {
    m.A(1, a) = 1.0;
    m.A(a, a) = -1.0 / dof.drift_accel_tau_s;
    m.Qc(a, a) = 2.0 * dof.drift_accel_std * dof.drift_accel_std / dof.drift_accel_tau_s;
  } else {
    m.A(a, a) = -1.0;  // unused: decays and drives nothing
  }
  return m;
}

BlockModel<kRestoringBlock> restoring_block(const DofModelParams& dof, const WaveFrequencies& freq,
                                            double zeta) {
  BlockModel<kRestoringBlock> m;
  const double wn2 = dof.omega_n_radps * dof.omega_n_radps;
  m.A(0, 1) = 1.0;
  m.A(1, 0) = -wn2;
  m.A(1, 1) = -dof.damping_1ps;
  m.A(1, 2) = wn2;  // restoring toward the equilibrium eta0
  m.Qc(1, 1) = dof.accel_noise_psd;
  m.Qc(2, 2) = dof.equilibrium_rw_psd;
  add_oscillators(m, 3, 1, dof, freq, zeta);
  return m;
}

BlockModel<kRestBlock> rest_block(const UsvModelParams& p) {
  BlockModel<kRestBlock> m;
  m.A(0, 1) = 1.0;  // yaw_dot = yaw_rate
  m.Qc(1, 1) = p.yaw_rate_rw_psd;
  for (int i = 0; i < 3; ++i) {
    const double sigma = (i < 2) ? p.gnss_bias_std_h_m : p.gnss_bias_std_v_m;
    const double tau = (i < 2) ? p.gnss_bias_tau_h_s : p.gnss_bias_tau_v_s;
    m.A(2 + i, 2 + i) = -1.0 / tau;
    m.Qc(2 + i, 2 + i) = 2.0 * sigma * sigma / tau;  // stationary variance sigma^2
    m.Qc(5 + i, 5 + i) = p.gyro_bias_rw_psd;
  }
  m.A(8, 8) = -1.0 / p.heading_bias_tau_s;
  m.Qc(8, 8) = 2.0 * p.heading_bias_std_rad * p.heading_bias_std_rad / p.heading_bias_tau_s;
  return m;
}

void validate(const UsvModelParams& p) {
  check_dof(p.surge, "surge", false);
  check_dof(p.sway, "sway", false);
  check_dof(p.heave, "heave", true);
  check_dof(p.roll, "roll", true);
  check_dof(p.pitch, "pitch", true);
  auto bad = [](const std::string& what) { throw std::invalid_argument("UsvModelParams." + what); };
  if (!(p.wave_damping_ratio > 0.0) || !(p.wave_damping_ratio < 1.0))
    bad("wave_damping_ratio must be in (0, 1)");
  if (!std::isfinite(p.yaw_rate_rw_psd) || p.yaw_rate_rw_psd < 0.0)
    bad("yaw_rate_rw_psd must be finite and >= 0");
  if (!(p.gnss_bias_tau_h_s > 0.0) || !std::isfinite(p.gnss_bias_tau_h_s) ||
      !(p.gnss_bias_tau_v_s > 0.0) || !std::isfinite(p.gnss_bias_tau_v_s))
    bad("gnss_bias_tau_*_s must be > 0");
  if (!std::isfinite(p.gnss_bias_std_h_m) || p.gnss_bias_std_h_m < 0.0 ||
      !std::isfinite(p.gnss_bias_std_v_m) || p.gnss_bias_std_v_m < 0.0)
    bad("gnss_bias_std_*_m must be finite and >= 0");
  if (!std::isfinite(p.gyro_bias_rw_psd) || p.gyro_bias_rw_psd < 0.0)
    bad("gyro_bias_rw_psd must be finite and >= 0");
  if (!(p.heading_bias_tau_s > 0.0) || !std::isfinite(p.heading_bias_tau_s) ||
      !std::isfinite(p.heading_bias_std_rad) || p.heading_bias_std_rad < 0.0)
    bad("heading_bias_tau_s must be > 0 and heading_bias_std_rad finite and >= 0");
}

DiscreteModel discretize(const UsvModelParams& p, const WaveFrequencies& freq, double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt)) {
    throw std::invalid_argument("estimation::discretize: dt must be positive and finite");
  }
  const double z = p.wave_damping_ratio;
  DiscreteModel d;
  d.dt_s = dt;
  van_loan(horizontal_block(p.surge, freq, z), dt, d.F_h[0], d.Q_h[0]);
  van_loan(horizontal_block(p.sway, freq, z), dt, d.F_h[1], d.Q_h[1]);
  van_loan(restoring_block(p.heave, freq, z), dt, d.F_r[0], d.Q_r[0]);
  van_loan(restoring_block(p.roll, freq, z), dt, d.F_r[1], d.Q_r[1]);
  van_loan(restoring_block(p.pitch, freq, z), dt, d.F_r[2], d.Q_r[2]);
  van_loan(rest_block(p), dt, d.F_rest, d.Q_rest);
  d.index_nonzeros();
  return d;
}

StateMatrix continuous_A(const UsvModelParams& p, const WaveFrequencies& freq) {
  StateMatrix A = StateMatrix::Zero();
  const double z = p.wave_damping_ratio;
  A.block<kHorizontalBlock, kHorizontalBlock>(sidx::kX, sidx::kX) =
      horizontal_block(p.surge, freq, z).A;
  A.block<kHorizontalBlock, kHorizontalBlock>(sidx::kY, sidx::kY) =
      horizontal_block(p.sway, freq, z).A;
  A.block<kRestoringBlock, kRestoringBlock>(sidx::kZ, sidx::kZ) =
      restoring_block(p.heave, freq, z).A;
  A.block<kRestoringBlock, kRestoringBlock>(sidx::kRoll, sidx::kRoll) =
      restoring_block(p.roll, freq, z).A;
  A.block<kRestoringBlock, kRestoringBlock>(sidx::kPitch, sidx::kPitch) =
      restoring_block(p.pitch, freq, z).A;
  A.block<kRestBlock, kRestBlock>(sidx::kRest, sidx::kRest) = rest_block(p).A;
  return A;
}

SparseBlock SparseBlock::of(const Eigen::Matrix<double, kBlock, kBlock>& F) {
  SparseBlock s;
  std::uint8_t n = 0;
  for (int r = 0; r < kBlock; ++r) {
    s.row_begin[static_cast<std::size_t>(r)] = n;
    for (int c = 0; c < kBlock; ++c) {
      if (F(r, c) == 0.0) continue;
      s.col[n] = static_cast<std::uint8_t>(c);
      s.value[n] = F(r, c);
      ++n;
    }
  }
  s.row_begin[kBlock] = n;
  return s;
}

namespace {
using Block = Eigen::Matrix<double, kBlock, kBlock>;

/// The six diagonal blocks of F, and of Qd, in state order; block b starts at state
/// b * kBlock.
std::array<const Block*, kNumBlocks> F_blocks(const DiscreteModel& m) {
  return {&m.F_h[0], &m.F_h[1], &m.F_r[0], &m.F_r[1], &m.F_r[2], &m.F_rest};
}
std::array<const Block*, kNumBlocks> Q_blocks(const DiscreteModel& m) {
  return {&m.Q_h[0], &m.Q_h[1], &m.Q_r[0], &m.Q_r[1], &m.Q_r[2], &m.Q_rest};
}

/// The block-diagonal matrix of the six blocks.
StateMatrix block_diagonal(const std::array<const Block*, kNumBlocks>& blocks) {
  StateMatrix M = StateMatrix::Zero();
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    const int o = static_cast<int>(b) * kBlock;
    M.block<kBlock, kBlock>(o, o) = *blocks[b];
  }
  return M;
}
static_assert(sidx::kY == kBlock && sidx::kZ == 2 * kBlock && sidx::kRoll == 3 * kBlock &&
              sidx::kPitch == 4 * kBlock && sidx::kRest == 5 * kBlock);
}  // namespace

void DiscreteModel::index_nonzeros() {
  const auto F = F_blocks(*this);
  for (std::size_t b = 0; b < F.size(); ++b) F_nonzeros[b] = SparseBlock::of(*F[b]);
}

void DiscreteModel::propagate_mean(StateVector& x) const {
  const auto F = F_blocks(*this);
  for (std::size_t b = 0; b < F.size(); ++b) {
    const int o = static_cast<int>(b) * kBlock;
    x.segment<kBlock>(o) = (*F[b] * x.segment<kBlock>(o)).eval();
  }
}

void DiscreteModel::propagate_covariance(StateMatrix& P) const {
  // F is block-diagonal, so block (i, j) of F P F^T is F_i P_ij F_j^T. The upper blocks
  // (j >= i) are computed over the nonzeros of F_i and F_j and mirrored, so P stays exactly
  // symmetric (the lower blocks of the input are not read). F_i P_ij is taken row by row
  // (a row of F_i picks rows of P_ij), then each entry of (F_i P_ij) F_j^T is a short dot
  // product of one of its rows with one sparse row of F_j.
  using RowBlock = Eigen::Matrix<double, kBlock, kBlock, Eigen::RowMajor>;
  const auto Q = Q_blocks(*this);
  for (int i = 0; i < kNumBlocks; ++i) {
    const SparseBlock& Fi = F_nonzeros[static_cast<std::size_t>(i)];
    const int oi = i * kBlock;
    for (int j = i; j < kNumBlocks; ++j) {
      const SparseBlock& Fj = F_nonzeros[static_cast<std::size_t>(j)];
      const int oj = j * kBlock;
      const RowBlock X = P.block<kBlock, kBlock>(oi, oj);
      RowBlock W;  // F_i P_ij
      for (int r = 0; r < kBlock; ++r) {
        W.row(r).setZero();
        for (int e = Fi.row_begin[static_cast<std::size_t>(r)];
             e < Fi.row_begin[static_cast<std::size_t>(r) + 1]; ++e) {
          W.row(r) +=
              Fi.value[static_cast<std::size_t>(e)] * X.row(Fi.col[static_cast<std::size_t>(e)]);
        }
      }
      for (int r = 0; r < kBlock; ++r) {
        for (int c = (i == j) ? r : 0; c < kBlock; ++c) {
          double u = 0.0;
          for (int e = Fj.row_begin[static_cast<std::size_t>(c)];
               e < Fj.row_begin[static_cast<std::size_t>(c) + 1]; ++e) {
            u += W(r, Fj.col[static_cast<std::size_t>(e)]) * Fj.value[static_cast<std::size_t>(e)];
          }
          if (i == j) u += (*Q[static_cast<std::size_t>(i)])(r, c);
          P(oi + r, oj + c) = u;
          P(oj + c, oi + r) = u;
        }
      }
    }
  }
}

StateMatrix DiscreteModel::dense_F() const {
  return block_diagonal(F_blocks(*this));
}

StateMatrix DiscreteModel::dense_Q() const {
  return block_diagonal(Q_blocks(*this));
}

}  // namespace deckland::estimation
