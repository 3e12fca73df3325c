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
/// Channels: roll [rad], pitch [rad] and (when the IMU sends it) the vertical specific
/// force [m/s^2]. Each channel is detrended (linear least squares), windowed, and its
/// periodogram normalised by its windowed energy, so that the channels weigh equally;
/// the sum is searched for local maxima. A peak's frequency is refined by a Gaussian
/// (log-parabolic) fit through the three grid points around it.

#include <array>
#include <cstdint>

#include "deckland/estimation/usv_model.hpp"

namespace deckland::estimation {

inline constexpr int kMaxIdentifierSamples = 4096;
inline constexpr int kMaxCandidateFrequencies = 1024;
inline constexpr int kIdentifierChannels = 3;  ///< roll, pitch, vertical specific force

struct WaveIdentifierParams {
  double window_s = 60.0;              ///< sliding window length [s] (resolution ~2 pi / window)
  double sample_rate_hz = 10.0;        ///< decimation of the incoming IMU samples [Hz]
  double omega_min_radps = 0.3;        ///< lowest candidate (period ~21 s) [rad/s]
  double omega_max_radps = 3.0;        ///< highest candidate (period ~2.1 s) [rad/s]
  int num_candidates = 400;            ///< grid points in [omega_min, omega_max]
  double min_separation_radps = 0.15;  ///< two peaks closer than this are one peak [rad/s]
  double relative_threshold = 0.1;     ///< a peak must have this fraction of the largest's power
  double min_coverage = 0.8;           ///< fraction of the window that the samples must span
};

/// Result of one identification. Frequencies are ordered by decreasing spectral power;
/// unused entries are 0 (an inactive oscillator).
struct WaveIdResult {
  bool valid = false;
  WaveFrequencies frequencies{};
  std::array<double, kMaxOscillators> power{0.0, 0.0, 0.0};  ///< normalised periodogram value
  int peaks = 0;
  int samples_used = 0;
};

class WaveFrequencyIdentifier {
 public:
  /// @throws std::invalid_argument for a non-positive window or rate, a window holding more
  ///         than kMaxIdentifierSamples samples, or a bad candidate grid.
  explicit WaveFrequencyIdentifier(const WaveIdentifierParams& params = {});

  /// Offers a sample at time t [s]. Samples closer than 1 / sample_rate_hz to the last
  /// stored one, older than it, or with a non-finite t are not stored (returns false). A
  /// non-finite channel value marks that channel missing in this sample.
  bool add_sample(double t, double roll_rad, double pitch_rad, double vertical_accel_mps2);

  /// Identifies up to kMaxOscillators peaks from the samples in [t_end - window, t_end].
  /// Not valid if the samples span less than min_coverage of the window.
  WaveIdResult identify(double t_end) const;

  void clear();
  int size() const { return count_; }
  const WaveIdentifierParams& params() const { return params_; }

 private:
  struct Sample {
    double t = 0.0;
    std::array<double, kIdentifierChannels> v{};
    std::array<bool, kIdentifierChannels> ok{};
  };
  const Sample& at(int i) const;  ///< i = 0 is the oldest

  WaveIdentifierParams params_;
  std::array<Sample, kMaxIdentifierSamples> ring_{};
  int head_ = 0;  ///< index of the oldest
  int count_ = 0;
  double last_t_ = 0.0;
};

}  // namespace deckland::estimation
