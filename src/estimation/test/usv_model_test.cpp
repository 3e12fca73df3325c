#include "deckland/estimation/usv_model.hpp"

#include <gtest/gtest.h>

#include <unsupported/Eigen/MatrixFunctions>

#include <cmath>
#include <numbers>

namespace deckland::estimation {
namespace {

WaveFrequencies three() {
  return WaveFrequencies{{1.0, 1.3, 1.6}};
}

TEST(UsvModel, DiscreteTransitionIsMatrixExponential) {
  const UsvModelParams p;
  const double dt = 0.1;
  const DiscreteModel d = discretize(p, three(), dt);
  const StateMatrix A = continuous_A(p, three());
  const StateMatrix F = (A * dt).exp();
  EXPECT_LT((d.dense_F() - F).cwiseAbs().maxCoeff(), 1e-10);
}

TEST(UsvModel, BlockPropagationEqualsDenseProduct) {
  const DiscreteModel d = discretize(UsvModelParams{}, three(), 0.05);
  StateMatrix P = StateMatrix::Random();
  P = (P * P.transpose()).eval();
  StateVector x = StateVector::Random();
  const StateMatrix F = d.dense_F();
  const StateMatrix expected_P = F * P * F.transpose() + d.dense_Q();
  const StateVector expected_x = F * x;
  d.propagate_covariance(P);
  d.propagate_mean(x);
  EXPECT_LT((P - expected_P).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((x - expected_x).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_TRUE(P == P.transpose()) << "the covariance step must leave P exactly symmetric";
}

TEST(UsvModel, CovarianceStepSkipsOnlyTheZerosOfF) {
  // The sparse step indexes F's nonzeros: most of each block is zero, and a hand-edited F
  // (index_nonzeros() again) is followed, including an entry that was zero before.
  DiscreteModel d = discretize(UsvModelParams{}, three(), 0.01);
  int nonzeros = 0;
  for (const SparseBlock& b : d.F_nonzeros) nonzeros += b.row_begin.back();
  EXPECT_LT(nonzeros, kNumBlocks * kBlock * kBlock / 2);
  EXPECT_GT(nonzeros, kNs);  // at least the diagonal and the couplings
  d.F_rest(0, 8) = 0.3;      // yaw <- heading bias: zero in the model
  d.index_nonzeros();
  StateMatrix P = StateMatrix::Random();
  P = (P * P.transpose()).eval();
  const StateMatrix F = d.dense_F();
  const StateMatrix expected = F * P * F.transpose() + d.dense_Q();
  d.propagate_covariance(P);
  EXPECT_LT((P - expected).cwiseAbs().maxCoeff(), 1e-12 * expected.cwiseAbs().maxCoeff());
}

TEST(UsvModel, ProcessNoiseMatchesIntegralForm) {
  // Qd = int_0^dt e^{A s} Qc e^{A^T s} ds, by the trapezoid rule on a fine grid.
  const UsvModelParams p;
  const double dt = 0.1;
  const DiscreteModel d = discretize(p, three(), dt);
  const BlockModel<kRestoringBlock> b = restoring_block(p.roll, three(), p.wave_damping_ratio);
  const int n = 2000;
  Eigen::Matrix<double, kRestoringBlock, kRestoringBlock> Q =
      Eigen::Matrix<double, kRestoringBlock, kRestoringBlock>::Zero();
  for (int i = 0; i <= n; ++i) {
    const double s = dt * i / n;
    const Eigen::Matrix<double, kRestoringBlock, kRestoringBlock> E = (b.A * s).exp();
    const double w = (i == 0 || i == n) ? 0.5 : 1.0;
    Q += w * (dt / n) * E * b.Qc * E.transpose();
  }
  EXPECT_LT((d.Q_r[1] - Q).cwiseAbs().maxCoeff(), 1e-6 * Q.cwiseAbs().maxCoeff() + 1e-15);
}

TEST(UsvModel, OscillatorIsUndampedCosineWithoutDamping) {
  // A single oscillator with zeta -> small: xi(t) = cos(w t) from [1, 0].
  UsvModelParams p;
  p.wave_damping_ratio = 1e-9;
  const double w = 1.2;
  const WaveFrequencies f{{w, 0.0, 0.0}};
  const DiscreteModel d = discretize(p, f, 0.1);
  StateVector x = StateVector::Zero();
  x(sidx::kOscZ) = 1.0;
  for (int k = 1; k <= 100; ++k) {
    d.propagate_mean(x);
    EXPECT_NEAR(x(sidx::kOscZ), std::cos(w * 0.1 * k), 1e-6);
  }
}

TEST(UsvModel, HeaveSteadyStateResponseMatchesTransferFunction) {
  // Forcing xi = cos(w t) drives eta_ddot + d eta_dot + wn^2 eta = xi:
  // amplitude 1 / |wn^2 - w^2 + j d w|.
  UsvModelParams p;
  p.wave_damping_ratio = 1e-9;
  const double w = 1.3;
  const DiscreteModel d = discretize(p, WaveFrequencies{{w, 0.0, 0.0}}, 0.01);
  StateVector x = StateVector::Zero();
  x(sidx::kOscZ) = 1.0;
  double peak = 0.0;
  for (int k = 0; k < 6000; ++k) {
    d.propagate_mean(x);
    if (k > 3000) peak = std::max(peak, std::abs(x(sidx::kZ)));
  }
  const double wn = p.heave.omega_n_radps, dmp = p.heave.damping_1ps;
  const double expected = 1.0 / std::hypot(wn * wn - w * w, dmp * w);
  EXPECT_NEAR(peak, expected, 0.01 * expected);
}

TEST(UsvModel, StationaryOscillatorVarianceGivesRequestedDofStd) {
  // Lyapunov steady state of the heave block with one oscillator and no other noise:
  // var(eta) ~ wave_std^2 (narrow-band approximation, damping ratio 0.02).
  UsvModelParams p;
  p.wave_damping_ratio = 0.02;
  p.heave.accel_noise_psd = 0.0;
  p.heave.equilibrium_rw_psd = 0.0;
  const double w = 1.25;
  const DiscreteModel d = discretize(p, WaveFrequencies{{w, 0.0, 0.0}}, 0.1);
  Eigen::Matrix<double, kRestoringBlock, kRestoringBlock> P =
      Eigen::Matrix<double, kRestoringBlock, kRestoringBlock>::Zero();
  for (int k = 0; k < 20000; ++k) P = d.F_r[0] * P * d.F_r[0].transpose() + d.Q_r[0];
  EXPECT_NEAR(std::sqrt(P(0, 0)), p.heave.wave_std, 0.05 * p.heave.wave_std);
}

TEST(UsvModel, DriftAccelerationIsAStationarySingerStateThatDrivesOnlyTheVelocity) {
  UsvModelParams p;
  const DiscreteModel d = discretize(p, WaveFrequencies{{0.0, 0.0, 0.0}}, 0.1);
  constexpr int a = kHorizontalBlock - 1;
  static_assert(sidx::kAx == sidx::kX + a && sidx::kAy == sidx::kY + a);
  // Alone in the block (no white part, no oscillators), the Lyapunov steady state of a is
  // sigma^2, and a moves the velocity, never the other way round.
  Eigen::Matrix<double, kHorizontalBlock, kHorizontalBlock> P =
      Eigen::Matrix<double, kHorizontalBlock, kHorizontalBlock>::Zero();
  for (int k = 0; k < 2000; ++k) P = d.F_h[0] * P * d.F_h[0].transpose() + d.Q_h[0];
  const double sigma = p.surge.drift_accel_std;
  EXPECT_NEAR(std::sqrt(P(a, a)), sigma, 1e-3 * sigma);
  EXPECT_GT(d.F_h[0](1, a), 0.0);
  EXPECT_EQ(d.F_h[0](a, 1), 0.0);
  EXPECT_NEAR(d.F_h[0](a, a), std::exp(-0.1 / p.surge.drift_accel_tau_s), 1e-12);
  // Its PSD at 1 Hz stays under the recorded VRX WAM-V deck's horizontal acceleration there
  // (4.4e-4 (m/s^2)^2/Hz, data/vrx_wamv_deck_states.csv), while its zero-frequency PSD is 4x
  // the old white 0.05 m^2/s^3 (a turn of the square path).
  const double tau = p.surge.drift_accel_tau_s, w1 = 2.0 * 3.14159265358979 * 1.0;
  const double psd_1hz = 2.0 * sigma * sigma * tau / (1.0 + w1 * w1 * tau * tau);
  EXPECT_LT(psd_1hz + p.surge.accel_noise_psd, 4.4e-4);
  EXPECT_GT(2.0 * sigma * sigma * tau, 0.05);
}

TEST(UsvModel, RejectsBadParameters) {
  UsvModelParams p;
  p.surge.omega_n_radps = 1.0;
  EXPECT_THROW(validate(p), std::invalid_argument);
  p = UsvModelParams{};
  p.heave.drift_accel_std = 0.1;  // only surge and sway have it
  p.heave.drift_accel_tau_s = 5.0;
  EXPECT_THROW(validate(p), std::invalid_argument);
  p = UsvModelParams{};
  p.sway.drift_accel_tau_s = 0.0;  // a drift needs a correlation time
  EXPECT_THROW(validate(p), std::invalid_argument);
  p = UsvModelParams{};
  p.heave.omega_n_radps = 0.0;
  EXPECT_THROW(validate(p), std::invalid_argument);
  p = UsvModelParams{};
  p.wave_damping_ratio = std::nan("");
  EXPECT_THROW(validate(p), std::invalid_argument);
  EXPECT_THROW(discretize(UsvModelParams{}, three(), 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace deckland::estimation
