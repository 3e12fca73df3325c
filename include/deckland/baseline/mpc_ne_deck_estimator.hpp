#pragma once
/// @file
/// The deck estimator and predictor of the MPC-NE baseline (Gupta et al., RA-L 2023, as
/// compared in §5.6 of the paper), as its authors' code builds it (GitHub
/// parakhm95/usv_estiplan; issue 14): AprilTag only (no GNSS approach, no USV data over the
/// link), the pad's x, y and heading tracked by a constant-velocity pose filter, and the waves
/// identified online by an FFT and tracked by one oscillator-bank Kalman filter per deck
/// degree of freedom.
///
/// Pipeline:
///  1. Each valid AprilTagMeasurement gives the pad pose in W at t_meas (the world-frame
///     fields p_w_pad, euler_w_pad, already composed with the UAV odometry). It updates the
///     pose filter (PoseCvKf: x, y, z, heading) at t_meas. Heave is p_w_pad.z, roll and pitch
///     are euler_w_pad.x, .y.
///  2. The three wave signals are resampled on a uniform grid at f_s (SpectrumParams) by linear
///     interpolation between consecutive detections. Ticks inside a gap between detections
///     longer than max_interp_gap_s are not bridged: the filters only predict there and the
///     buffer receives the filter's prediction (so the buffer stays uniform). A gap longer
///     than reset_after_s restarts everything (default: never, as the original, which keeps
///     extrapolating through any loss of the tag).
///  3. The grid samples feed (a) a sliding buffer of N = f_s / df samples per DOF (100 s at
///     the original's 0.01 Hz) and (b) the DOF's OscillatorBankKf (predict to the tick,
///     update with the sample).
///  4. Every fft_period_s (the original's 5 s) from the first detection, once the buffer spans
///     min_fill_s (default one period: the original's first useful FFT runs on what 5 s
///     buffered), the SpectrumAnalyzer picks each DOF's components and the filter is
///     reconfigured with them. Before the first FFT the filters are offset-only and
///     identified() is false.
///  5. predict(t0) forecasts to t0 + k 0.1 s, k = 0..N (the MPC horizon): x, y, heading and
///     their rates from the pose filter, heave, roll, pitch and their rates from the wave
///     filters.
///
/// Heave: the original's experiment.launch starts the roll and pitch filters only, though its
/// z filter is configured (kalman_z.yaml). We run it, with those settings: the comparison
/// lands on decks that heave by metres, and the pose filter's constant-velocity z would lag
/// them, which would be a weakened baseline, not the authors' design intent (their landing
/// cost needs the deck's future).
///
/// Nothing allocates after construction; add() and predict() never throw.

#include <array>
#include <limits>
#include <vector>

#include "deckland/baseline/oscillator_kf.hpp"
#include "deckland/baseline/pose_cv_kf.hpp"
#include "deckland/baseline/wave_spectrum.hpp"
#include "deckland/planner/deck_prediction.hpp"
#include "deckland/sensing/measurements.hpp"

namespace deckland::baseline {

/// The three filtered deck degrees of freedom.
enum class DeckDof : int { kHeave = 0, kRoll = 1, kPitch = 2 };
inline constexpr int kDeckDofs = 3;

struct MpcNeDeckParams {
  /// The spectral settings: Hann window, mean removal, zero padding to the 100 s buffer and
  /// local maxima above 5 % (windowed_spectrum_params()), not the original's rectangular
  /// window over the growing buffer with its 20 strongest raw bins (SpectrumParams{}). The
  /// original's are a defect we do not copy: while its buffer fills (the first 100 s, when
  /// every landing of the paper's MPC-NE happened: "within 60 s") each FFT moves every bin,
  /// its oscillators restart every 5 s from leakage bins, and the forecast is worse than none
  /// (measured on a clean 0.5 m, 0.18 Hz heave with 3 cm tag noise, 35-90 s: 0.40 m RMS over
  /// the 2 s horizon against 0.008 m windowed; on a 1 cm calm sea it predicted heave rates of
  /// 5 m/s, which sent the UAV climbing). The schedule (100 s buffer, an FFT every 5 s from
  /// the first period, at most 20 components) is the original's.
  SpectrumParams spectrum = windowed_spectrum_params();
  /// Roll and pitch (kalman_roll.yaml, kalman_pitch.yaml); kf.step_s must equal the grid
  /// period 1 / spectrum.sample_rate_hz.
  OscillatorKfParams kf{};
  OscillatorKfParams kf_heave = OscillatorKfParams::heave_defaults();  ///< kalman_z.yaml
  PoseCvKfParams pose{};                                               ///< kalman_pose.yaml
  double fft_period_s = 5.0;  ///< `fft_interval: 5.0` (fft_config.yaml) [s]
  /// Buffer span before the first FFT [s]: one FFT period (see step 4 of the file comment).
  double min_fill_s = 5.0;
  /// Longest detection gap bridged by interpolation [s]. Design choice: 0.5 s, a few missed
  /// 15 Hz detections (the tag model's mean burst loss is 0.5 s).
  double max_interp_gap_s = 0.5;
  /// A gap longer than this restarts the estimator (buffers and filters) [s]. Infinity: the
  /// original never restarts (its predictors extrapolate through any gap).
  double reset_after_s = std::numeric_limits<double>::infinity();

  /// @throws std::invalid_argument naming the first invalid field.
  void validate() const;
};

/// What add() did with a measurement.
enum class TagUse {
  kUsed,        ///< accepted (it may or may not complete grid ticks)
  kStarted,     ///< first detection, or the first after a reset: estimator (re)started
  kInvalid,     ///< valid == false or NaN in the pad pose: ignored
  kOutOfOrder,  ///< t_meas not after the last accepted detection: ignored
};

class MpcNeDeckEstimator {
 public:
  /// Allocates the buffers (here only). @throws std::invalid_argument for invalid params.
  explicit MpcNeDeckEstimator(const MpcNeDeckParams& params = {});

  /// Feeds one detection, in arrival order. Never throws.
  TagUse add(const sensing::AprilTagMeasurement& tag);

  /// Fills `out` with the pad prediction at t0 + k kStepS, k = 0..N. Returns false (and
  /// out.valid = false) if no detection was accepted yet or t0 is NaN.
  bool predict(double t0_s, planner::DeckPrediction& out) const;
  planner::DeckPrediction predict(double t0_s) const;

  /// True once the first FFT has configured the filters (the waves are identified).
  bool identified() const { return fft_count_ > 0; }
  bool started() const { return started_; }
  /// t_meas of the last accepted detection [s] (NaN before the first).
  double last_measurement_time() const { return last_t_; }
  /// Number of FFTs run since the last (re)start, and the time of the last one [s].
  int fft_count() const { return fft_count_; }
  double last_fft_time() const { return last_fft_t_; }
  /// Grid samples currently in the sliding buffer (at most N).
  int buffer_size() const { return count_; }
  /// Components of the last FFT and the filter of a DOF.
  const ComponentSet& components(DeckDof dof) const { return sets_[static_cast<std::size_t>(dof)]; }
  const OscillatorBankKf& filter(DeckDof dof) const { return kf_[static_cast<std::size_t>(dof)]; }
  const PoseCvKf& pose_filter() const { return pose_; }
  const MpcNeDeckParams& params() const { return params_; }
  void reset();

 private:
  void start(const sensing::AprilTagMeasurement& tag);
  void tick(double t_tick, bool bridged, const std::array<double, kDeckDofs>& y);
  void run_fft();

  MpcNeDeckParams params_;
  SpectrumAnalyzer analyzer_;
  int capacity_ = 0;
  double period_s_ = 0.1;
  std::array<std::vector<double>, kDeckDofs> ring_{};
  std::vector<double> scratch_;
  int head_ = 0;   ///< next write position in the rings
  int count_ = 0;  ///< samples in the rings
  std::array<OscillatorBankKf, kDeckDofs> kf_;
  PoseCvKf pose_;
  std::array<ComponentSet, kDeckDofs> sets_{};

  bool started_ = false;
  double t_grid0_s_ = 0.0;   ///< time of grid tick 0
  long long next_tick_ = 0;  ///< index of the next grid tick to produce
  double next_fft_t_s_ = 0.0;
  int fft_count_ = 0;
  double last_fft_t_ = 0.0;
  // The last accepted detection.
  double last_t_;
  std::array<double, kDeckDofs> last_y_{};
};

}  // namespace deckland::baseline
