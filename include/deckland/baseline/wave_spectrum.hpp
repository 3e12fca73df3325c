#pragma once
/// @file
/// Wave-component identification of the MPC-NE baseline (Gupta et al., "Landing a UAV in
/// harsh winds and turbulent open waters", IEEE RA-L 2023; compared in §5.6 of the paper):
/// a discrete Fourier transform of a sliding buffer of one tag-derived deck signal (roll,
/// pitch or heave), and the selection of its strongest components.
///
/// The defaults are the authors' code (GitHub parakhm95/usv_estiplan, src/fft_estimate.cpp and
/// config/fft_config.yaml; issue 14): a buffer of fs / 0.01 Hz samples (100 s), no mean
/// removal (the DC bin is skipped), no window (`hanning_window: false`), no zero padding (the
/// DFT has as many points as the buffer holds), and the 20 strongest raw bins whose amplitude
/// exceeds 2 % of the largest bin (`fft_threshold: 0.02`; raw bins, not local maxima, so the
/// leakage neighbours of one peak can take several slots, as in the original). Our earlier
/// choices (a Hann window, mean removal, zero padding to the full buffer, local maxima above
/// 5 %, a 0.03-1 Hz band) stay reachable through the fields.
///
/// Transform. The buffer holds the last m samples x_0..x_{m-1} (oldest first) of the signal
/// resampled at f_s; its capacity is N = f_s / df samples (1000 at 10 Hz and 0.01 Hz: 100 s).
/// The DFT length L is m (zero_pad false: bins at k f_s / m, coarse while the buffer fills, as
/// the original's) or N (zero_pad true: bins at k df). With the optional mean removal and
/// window w_n (rectangular: w = 1):
///   X_k = sum_{n<m} w_n (x_n - mean) exp(-2 pi i k n / L),  1 <= k, k f_s / L in the band,
/// evaluated directly per bin by a rotating phasor (O(bins m), no trig in the inner loop). A
/// component x(t) = A cos(2 pi f t' + phi), t' = t - t_0, has X_k ~ (A / 2) e^{i phi} sum w_n at
/// its bin, so
///   A_k = 2 |X_k| / sum w_n,   phi_k = arg X_k,   referenced to t_0 (the oldest sample).
///
/// Selection. Candidates are every bin of the band (raw) or its local maxima (A_k > A_{k-1}
/// and A_k >= A_{k+1}); the components are the candidates above threshold * (largest
/// candidate), the strongest max_components of them, sorted by decreasing amplitude.
#include <array>
#include <span>
#include <vector>

namespace deckland::baseline {

inline constexpr int kMaxWaveComponents = 20;  ///< published cap on the components per DOF

struct SpectrumParams {
  /// Rate of the uniformly resampled tag signals [Hz]. Design choice: 10 Hz is under the
  /// AprilTag detector's 15 Hz (sensing/apriltag.hpp), so nearly every sample is bracketed by
  /// fresh detections, and its 5 Hz Nyquist is far above the wave band. (The original buffers
  /// one sample per tag message at its camera's 35 Hz and ignores the time stamps.)
  double sample_rate_hz = 10.0;
  double resolution_hz = 0.01;  ///< df, `freq_accuracy: 0.01` (fft_config.yaml): N = fs / df
  double threshold = 0.02;      ///< of the largest candidate, `fft_threshold: 0.02`
  int max_components = kMaxWaveComponents;  ///< `WAVE_COMPONENTS = 20` (fft_estimate.cpp)
  bool hann_window = false;                 ///< `hanning_window: false`
  bool remove_mean = false;                 ///< the original skips the DC bin only
  bool zero_pad = false;                    ///< the original's DFT is as long as the buffer
  bool local_maxima = false;                ///< the original sorts raw bins
  /// Band searched [Hz]: the original takes bins 1 .. L/2 - 1 (above DC, below Nyquist).
  double min_frequency_hz = 0.0;
  double max_frequency_hz = 5.0;

  /// Buffer capacity N = round(sample_rate_hz / resolution_hz).
  int buffer_samples() const;
  /// @throws std::invalid_argument naming the first invalid field.
  void validate() const;
};

/// Our earlier choices (issue 5): a Hann window, mean removal, zero padding to N, local maxima
/// above 5 % in 0.03-1 Hz. Kept for tests and for comparison with the original settings.
SpectrumParams windowed_spectrum_params();

/// x(t) = amplitude cos(2 pi frequency (t - t_ref) + phase), t_ref given by the ComponentSet.
struct WaveComponent {
  double frequency_hz = 0.0;
  double amplitude = 0.0;  ///< in the signal's units (m or rad)
  double phase_rad = 0.0;
};

struct ComponentSet {
  std::array<WaveComponent, kMaxWaveComponents> components{};
  int size = 0;
  double t_ref_s = 0.0;  ///< time of the oldest buffer sample [s]
  double mean = 0.0;     ///< mean of the analysed samples (removed before the DFT)
};

class SpectrumAnalyzer {
 public:
  /// Allocates the twiddle table, the window and the amplitude spectrum (here only).
  /// @throws std::invalid_argument for invalid parameters.
  explicit SpectrumAnalyzer(const SpectrumParams& params);

  /// Analyses the m = samples.size() newest samples (oldest first), sample n taken at
  /// t_first_s + n / sample_rate_hz. m must be in [8, N]; otherwise, or with a NaN sample,
  /// out.size = 0 and false is returned. Never throws, never allocates.
  bool analyze(std::span<const double> samples, double t_first_s, ComponentSet& out);

  /// A_k of the last analysis for its bins 0 .. size - 1 (bin b at bin_frequency_hz(b)).
  std::span<const double> amplitude_spectrum() const {
    return std::span<const double>(amplitude_.data(), static_cast<std::size_t>(bins_));
  }
  /// Frequency of bin b of the last analysis [Hz].
  double bin_frequency_hz(int b) const { return (first_bin_ + b) * bin_hz_; }
  const SpectrumParams& params() const { return params_; }

 private:
  SpectrumParams params_;
  int n_ = 0;
  // The last analysis: its first DFT bin, bin count and bin spacing.
  int first_bin_ = 0;
  int bins_ = 0;
  double bin_hz_ = 0.0;
  std::vector<double> window_;     ///< the window of the current length
  std::vector<double> centred_;    ///< windowed (mean-free) samples
  std::vector<double> amplitude_;  ///< A_k over the band (capacity N / 2 + 1)
  std::vector<double> phase_;      ///< phi_k over the band
  std::vector<int> order_;         ///< candidate bins, sorted by amplitude
  int window_len_ = 0;
};

}  // namespace deckland::baseline
