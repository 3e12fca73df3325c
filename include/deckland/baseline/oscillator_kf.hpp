#pragma once
/// @file
/// The per-DOF wave observer of the MPC-NE baseline (Gupta et al., RA-L 2023): a linear
/// Kalman filter over a bank of harmonic oscillators plus an offset, one filter per deck
/// degree of freedom (heave, roll, pitch).
///
/// State x = [c, s_1, s_1', ..., s_n, s_n'] (n <= 20): the offset c (a random walk) and, for
/// each identified angular frequency w_i, an oscillator
///   d/dt [s_i; s_i'] = [0 1; -w_i^2 0] [s_i; s_i'],
/// discretised exactly over dt:
///   [s; s'](t + dt) = [cos(w dt), sin(w dt) / w; -w sin(w dt), cos(w dt)] [s; s'](t).
/// Measurement y = c + sum_i s_i + v, var(v) = r_grid. The settings are the authors' code
/// (GitHub parakhm95/usv_estiplan, src/wave_prediction.cpp with config/kalman_roll.yaml,
/// kalman_pitch.yaml, kalman_z.yaml; issue 14):
///  - process noise as a spectral density Qc = q I on every oscillator state (position and
///    rate alike) and q_offset on the offset, discretised as the original does,
///      Qd = (Phi Qc Phi' + Qc) dt / 2,
///    per 2 x 2 block here (Phi is block-diagonal);
///  - r is the variance of one tag sample at the original's 35 Hz (experiment.launch
///    `sampling_freq`). Our grid is slower (step_s), so each grid sample carries the
///    information of 35 step_s of theirs: r_grid = r / (35 Hz step_s) keeps the filter's
///    continuous-time noise ratio, and so its bandwidth, the original's;
///  - the offset starts at the first sample with variance p0_offset (`p_k_2n`), a new
///    oscillator with variance p0_oscillator on both states (the original resets a new slot's
///    covariance diagonal to 1.0);
///  - frequencies equal to the original's 1 mHz truncation are the same oscillator.
/// Deliberate differences from the original, each a bug there: the offset is kept across
/// updates (with `online_tune` the original resets it to 0 at every tag), a new oscillator's
/// phase is the DFT's cosine phase carried to the filter time (the original reads it as a sine
/// phase at "now"), and each update uses the grid's real time step (the original assumes
/// 1 / 35 s between tags).
///
/// Reconfiguration (when a new FFT changes the frequencies): the offset and every
/// oscillator whose frequency matches an old one within match_tolerance_hz keep their
/// state and covariance (cross-covariances among kept states too; the frequency takes
/// the new value); a new oscillator starts from the DFT's amplitude and phase. No allocation
/// anywhere.

#include <Eigen/Core>
#include <array>
#include <span>

#include "deckland/baseline/wave_spectrum.hpp"

namespace deckland::baseline {

struct OscillatorKfParams {
  double r = 0.05;  ///< variance of one sample at measurement_rate_hz, `r: 0.05` (all DOFs)
  double measurement_rate_hz = 35.0;  ///< the rate r refers to (experiment.launch) [Hz]
  /// Spectral density of the oscillator states' process noise, `q: 0.01` (kalman_roll.yaml,
  /// kalman_pitch.yaml; kalman_z.yaml: 0.001, heave_defaults()) [units^2 / s].
  double q = 0.01;
  double q_offset = 0.001;  ///< the offset's, `q_2n: 0.001` [units^2 / s]
  double step_s = 0.1;      ///< the grid period (1 / 10 Hz) [s]
  /// Two frequencies closer than this are the same oscillator across a reconfiguration: the
  /// original's `trunc(1000 f)` equality, i.e. 1 mHz [Hz].
  double match_tolerance_hz = 0.001;
  double p0_offset = 10.0;     ///< `p_k_2n: 10.0` (kalman_z.yaml: 1.0) [units^2]
  double p0_oscillator = 1.0;  ///< a new slot's covariance diagonal (wave_prediction.cpp)

  /// The heave filter's settings (kalman_z.yaml: q 0.001, p_k_2n 1.0; the rest as roll).
  static OscillatorKfParams heave_defaults();
  /// The variance of one grid sample: r / (measurement_rate_hz step_s) (file comment).
  double grid_r() const { return r / (measurement_rate_hz * step_s); }

  /// @throws std::invalid_argument naming the first invalid field.
  void validate() const;
};

class OscillatorBankKf {
 public:
  static constexpr int kMaxStates = 1 + 2 * kMaxWaveComponents;  ///< 41
  using Vector = Eigen::Matrix<double, kMaxStates, 1>;
  using Matrix = Eigen::Matrix<double, kMaxStates, kMaxStates>;

  /// @throws std::invalid_argument for invalid parameters.
  explicit OscillatorBankKf(const OscillatorKfParams& params = {});

  /// Starts (or restarts) an offset-only filter at time t with offset y0.
  void start(double t_s, double y0);
  bool started() const { return started_; }

  /// Replaces the oscillator bank by the components of `set` (see the file comment). The
  /// new oscillators' initial states are the components evaluated at the filter time.
  /// Requires started(). Returns false (and keeps the filter) for NaN input.
  bool reconfigure(const ComponentSet& set);

  /// Time update to t_s >= time(). Returns false (no change) if t_s is NaN or earlier.
  bool predict_to(double t_s);
  /// Measurement update at the current filter time. Returns false for NaN y.
  bool update(double y);

  /// Output y = c + sum s_i, its rate sum s_i' and its variance, at the filter time.
  double output() const;
  double output_rate() const;
  double output_variance() const;
  /// The same, forecast dt_ahead >= 0 beyond the filter time (no state change). The
  /// variance adds the process noise approximately, as (q_offset + q n) dt_ahead on the output
  /// (the original's forecast carries no variance at all).
  void forecast(double dt_ahead_s, double& y, double& y_rate, double& variance) const;

  double time() const { return t_s_; }
  int oscillators() const { return n_osc_; }
  int states() const { return 1 + 2 * n_osc_; }
  double omega(int i) const { return omega_[static_cast<std::size_t>(i)]; }
  /// Amplitude sqrt(s_i^2 + (s_i' / w_i)^2) of oscillator i.
  double amplitude(int i) const;
  double offset() const { return x_(0); }
  const Vector& state() const { return x_; }
  const Matrix& covariance() const { return P_; }
  const OscillatorKfParams& params() const { return params_; }

 private:
  void transition(double dt, Vector& x) const;
  void transition_covariance(double dt, Matrix& P) const;

  OscillatorKfParams params_;
  bool started_ = false;
  double t_s_ = 0.0;
  int n_osc_ = 0;
  std::array<double, kMaxWaveComponents> omega_{};
  Vector x_ = Vector::Zero();
  Matrix P_ = Matrix::Zero();
  // Workspaces (members so that nothing large lives on the stack).
  Vector x_new_ = Vector::Zero();
  Matrix P_new_ = Matrix::Zero();
  Vector k_ = Vector::Zero();
};

}  // namespace deckland::baseline
