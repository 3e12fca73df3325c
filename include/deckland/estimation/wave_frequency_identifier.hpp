#pragma once
/// @file
/// Online identification of the dominant wave (encounter) frequencies from the USV's
/// own IMU history (DESIGN.md §8, paper §5.2): a Hann-windowed periodogram over a
/// sliding window, evaluated by a direct DFT on a grid of candidate frequencies, and
/// peak picking.
///
/// Why a direct DFT and not an FFT: the window holds ~600 samples (60 s at 10 Hz) and the
/// wave band 0.3-3 rad/s needs only a few hundred candidates; the direct sum costs
/// ~2.4e5 complex multiply-adds per identification (every few seconds), it accepts the
/// irregular time stamps of samples that came over a lossy link without resampling, and
/// it samples the spectrum on a grid much finer than 2 pi / window (the equivalent of
/// zero padding). The phasors are advanced by one complex multiplication per candidate.
///
/// Channels: two tilt channels (the estimator sends the deck normal's x and y components
/// in W, the surface slope the boat follows; any pair of tilt angles works for a boat that
/// keeps its heading) and, when the IMU sends it, the vertical specific force [m/s^2]. Each channel
/// is detrended (linear least squares), windowed, and its periodogram normalised by its windowed
/// energy, so that the channels weigh equally; the sum is searched for local maxima. A peak's
/// frequency is refined by a Gaussian (log-parabolic) fit through the three grid points around it.
///
/// Directional (Doppler) search. A moving boat meets each component at its encounter
/// frequency omega_e = |omega - k d.v| (deep water, k = omega^2 / g; Fossen 2011, Handbook of
/// Marine Craft Hydrodynamics and Motion Control, §8.2 "frequency of encounter"). At 2 m/s
/// the shift k U is ~0.3 rad/s, and a square path changes it at every turn, so a plain
/// periodogram over a window that spans a turn smears every peak, and its frequencies are
/// those of the last legs, not of the next one. When each sample carries the boat's
/// horizontal position x(t) in W and the track is long enough, the identifier instead
/// matches each candidate to the phase a component of intrinsic frequency omega travelling
/// along direction d has at the moving boat, k d.x(t) - omega t (the Gerstner phase, eq.
/// 27-28): the periodogram kernel is exp(-i (omega tau - k d.(x(tau) - x_0))). The search
/// runs over a coarse grid of directions and every coarse_stride-th candidate, keeps for
/// each candidate its best direction, picks the peaks, and refines each peak's frequency
/// and direction on the fine grid. The result is then the intrinsic (earth-fixed)
/// frequency and the direction of travel of each peak: the estimator turns them into
/// encounter frequencies with its current velocity (encounter_frequency below), so that the
/// oscillators are right from the first second of a new leg. On one straight leg the
/// direction is ambiguous (its mirror image about the track gives the same phases, and so
/// the same encounter frequency on that leg); a window that spans a turn resolves it.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <limits>

#include "deckland/estimation/usv_model.hpp"

namespace deckland::estimation {

inline constexpr int kMaxIdentifierSamples = 4096;
inline constexpr int kMaxCandidateFrequencies = 1024;
inline constexpr int kIdentifierChannels = 3;  ///< roll, pitch, vertical specific force
inline constexpr int kMaxWaveDirections = 360;

/// Encounter frequency |omega - (omega^2 / g) d.v| [rad/s] of a deep-water component of
/// intrinsic frequency omega [rad/s] travelling along direction_rad (from +x toward +y in W),
/// seen from a boat moving with horizontal velocity v_xy [m/s] (Fossen 2011, §8.2).
double encounter_frequency(double omega_radps, double direction_rad, const Eigen::Vector2d& v_xy,
                           double gravity_mps2);

struct WaveIdentifierParams {
  double window_s = 60.0;              ///< sliding window length [s] (resolution ~2 pi / window)
  double sample_rate_hz = 10.0;        ///< decimation of the incoming IMU samples [Hz]
  double omega_min_radps = 0.3;        ///< lowest candidate (period ~21 s) [rad/s]
  double omega_max_radps = 3.0;        ///< highest candidate (period ~2.1 s) [rad/s]
  int num_candidates = 400;            ///< grid points in [omega_min, omega_max]
  double min_separation_radps = 0.15;  ///< two peaks closer than this are one peak [rad/s]
  double relative_threshold = 0.1;     ///< a peak must have this fraction of the largest's power
  double min_coverage = 0.8;           ///< fraction of the window that the samples must span
  /// Directional (Doppler) search when every sample in the window has a position and the
  /// track bends: its smaller principal extent (the square root of the smaller eigenvalue
  /// of the positions' covariance) is at least min_track_width_m [m]. On a straight track
  /// every intrinsic frequency has a direction that gives the encounter frequency seen
  /// there, so only the latter is observable. An L of two 40 s legs at 2 m/s is ~20 m wide;
  /// a drift line with GNSS noise and wave orbits, < 1 m.
  bool directional = true;
  double min_track_width_m = 5.0;
  /// Window of the directional search [s]. It must hold several headings: over one leg and
  /// a turn, another (omega, direction) often meets nearly the same encounter frequencies on
  /// both headings (a near-ambiguity that a third heading resolves). 120 s spans three legs
  /// of a square path with 80 m sides at 2 m/s.
  double directional_window_s = 120.0;
  int num_directions = 48;     ///< coarse direction grid over 360 deg (7.5 deg)
  int coarse_stride = 4;       ///< every n-th candidate in the coarse search (still ~4x finer
                               ///< than the window's resolution 2 pi / 60 s)
  double gravity_mps2 = 9.81;  ///< deep-water dispersion k = omega^2 / g
};

/// Result of one identification. Frequencies are ordered by decreasing spectral power;
/// unused entries are 0 (an inactive oscillator).
struct WaveIdResult {
  bool valid = false;
  WaveFrequencies frequencies{};
  std::array<double, kMaxOscillators> power{0.0, 0.0, 0.0};  ///< normalised periodogram value
  int peaks = 0;
  int samples_used = 0;
  /// True if the directional search ran: the frequencies are then intrinsic (earth-fixed)
  /// and direction_rad holds each peak's direction of travel (from +x toward +y in W).
  /// False: the frequencies are those met over the window (encounter frequencies).
  bool directional = false;
  std::array<double, kMaxOscillators> direction_rad{0.0, 0.0, 0.0};
};

class WaveFrequencyIdentifier {
 public:
  /// @throws std::invalid_argument for a non-positive window or rate, a window holding more
  ///         than kMaxIdentifierSamples samples, or a bad candidate grid.
  explicit WaveFrequencyIdentifier(const WaveIdentifierParams& params = {});

  /// Offers a sample at time t [s]. Samples closer than 1 / sample_rate_hz to the last
  /// stored one, older than it, or with a non-finite t are not stored (returns false). A
  /// non-finite channel value marks that channel missing in this sample. p_xy_w is the
  /// boat's horizontal position in W at t [m] (non-finite: unknown; a window with an
  /// unknown position is searched without directions).
  bool add_sample(double t, double roll_rad, double pitch_rad, double vertical_accel_mps2,
                  const Eigen::Vector2d& p_xy_w =
                      Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN()));

  /// Identifies up to kMaxOscillators peaks from the samples in [t_end - window, t_end].
  /// Not valid if the samples span less than min_coverage of the window.
  WaveIdResult identify(double t_end) const;

  /// Replaces this identifier's samples by those of `other` from t_start on (no
  /// allocation): a snapshot for an identification elsewhere (wave_identification_job.hpp).
  /// @throws std::invalid_argument if the two have different sample rates.
  void copy_samples_from(const WaveFrequencyIdentifier& other, double t_start);

  void clear();
  int size() const { return count_; }
  const WaveIdentifierParams& params() const { return params_; }

 private:
  struct Sample {
    double t = 0.0;
    std::array<double, kIdentifierChannels> v{};
    std::array<bool, kIdentifierChannels> ok{};
    Eigen::Vector2d p_xy = Eigen::Vector2d::Zero();
    bool has_p = false;
  };
  /// A sample of the window: time since the window's start, position relative to the
  /// window's first sample, Hann weight and the windowed, detrended channels (the residual,
  /// after the directional search subtracted the components it found).
  struct Point {
    double tau = 0.0, hann = 0.0;
    Eigen::Vector2d p_rel = Eigen::Vector2d::Zero();
    std::array<double, kIdentifierChannels> y{};
    std::array<bool, kIdentifierChannels> ok{};
  };
  struct Window {
    int n = 0;
    bool has_positions = false;
    std::array<bool, kIdentifierChannels> use{};
    std::array<double, kIdentifierChannels> energy{};
  };
  const Sample& at(int i) const;  ///< i = 0 is the oldest
  /// Fills points_ with the samples in [t_end - window, t_end]; false if too few.
  bool prepare(double t_end, double window_s, Window& w) const;
  bool track_bends(const Window& w) const;
  /// Normalised periodogram summed over the channels at candidates j_begin + n * stride
  /// (n < count) for waves travelling along `direction` (a unit vector), or with no
  /// Doppler phase if `direction` is zero.
  void spectrum(const Window& w, const Eigen::Vector2d& direction, int j_begin, int count,
                int stride, double* total) const;
  /// Removes from points_ the least-squares fit of one component (per channel).
  void subtract_component(const Window& w, double omega, const Eigen::Vector2d& direction) const;
  double omega_at(double j) const;

  WaveIdentifierParams params_;
  std::array<Sample, kMaxIdentifierSamples> ring_{};
  /// Scratch of identify() (so that it does not allocate): identify() is const but not
  /// safe to call from two threads on one object.
  mutable std::array<Point, kMaxIdentifierSamples> points_{};
  int head_ = 0;  ///< index of the oldest
  int count_ = 0;
  double last_t_ = 0.0;
};

}  // namespace deckland::estimation
