#include "deckland/baseline/wave_spectrum.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace deckland::baseline {

int SpectrumParams::buffer_samples() const {
  return static_cast<int>(std::lround(sample_rate_hz / resolution_hz));
}

void SpectrumParams::validate() const {
  auto fail = [](const std::string& what) {
    throw std::invalid_argument("SpectrumParams." + what);
  };
  if (!(sample_rate_hz > 0.0) || !std::isfinite(sample_rate_hz)) {
    fail("sample_rate_hz: expected > 0, got " + std::to_string(sample_rate_hz));
  }
  if (!(resolution_hz > 0.0) || !std::isfinite(resolution_hz) || resolution_hz >= sample_rate_hz) {
    fail("resolution_hz: expected in (0, sample_rate_hz), got " + std::to_string(resolution_hz));
  }
  const double n = sample_rate_hz / resolution_hz;
  if (n > 1.0e5) fail("resolution_hz: buffer of more than 1e5 samples");
  if (!(threshold >= 0.0) || !(threshold < 1.0)) {
    fail("threshold: expected in [0, 1), got " + std::to_string(threshold));
  }
  if (max_components < 1 || max_components > kMaxWaveComponents) {
    fail("max_components: expected 1.." + std::to_string(kMaxWaveComponents) + ", got " +
         std::to_string(max_components));
  }
  if (!(min_frequency_hz >= 0.0) || !(max_frequency_hz > min_frequency_hz) ||
      !(max_frequency_hz <= 0.5 * sample_rate_hz)) {
    fail("min/max_frequency_hz: expected 0 <= min < max <= sample_rate_hz / 2");
  }
  if (max_frequency_hz - min_frequency_hz < 2.0 * resolution_hz) {
    fail("min/max_frequency_hz: the band must span at least two bins");
  }
}

SpectrumParams windowed_spectrum_params() {
  SpectrumParams p;
  p.threshold = 0.05;
  p.hann_window = true;
  p.remove_mean = true;
  p.zero_pad = true;
  p.local_maxima = true;
  p.min_frequency_hz = 0.03;
  p.max_frequency_hz = 1.0;
  return p;
}

SpectrumAnalyzer::SpectrumAnalyzer(const SpectrumParams& params) : params_(params) {
  params_.validate();
  n_ = params_.buffer_samples();
  window_.assign(static_cast<std::size_t>(n_), 1.0);
  centred_.assign(static_cast<std::size_t>(n_), 0.0);
  const auto bins = static_cast<std::size_t>(n_ / 2 + 1);
  amplitude_.assign(bins, 0.0);
  phase_.assign(bins, 0.0);
  order_.assign(bins, 0);
}

bool SpectrumAnalyzer::analyze(std::span<const double> samples, double t_first_s,
                               ComponentSet& out) {
  out.size = 0;
  out.t_ref_s = t_first_s;
  out.mean = 0.0;
  bins_ = 0;
  const int m = static_cast<int>(samples.size());
  if (m < 8 || m > n_ || !std::isfinite(t_first_s)) return false;
  double sum = 0.0;
  for (double x : samples) {
    if (!std::isfinite(x)) return false;
    sum += x;
  }
  const double mean = params_.remove_mean ? sum / m : 0.0;
  out.mean = sum / m;
  if (params_.hann_window && window_len_ != m) {
    for (int j = 0; j < m; ++j) {
      window_[static_cast<std::size_t>(j)] =
          0.5 * (1.0 - std::cos(2.0 * std::numbers::pi * j / (m - 1)));
    }
    window_len_ = m;
  }
  double wsum = 0.0;
  for (int j = 0; j < m; ++j) {
    const double w = params_.hann_window ? window_[static_cast<std::size_t>(j)] : 1.0;
    wsum += w;
    centred_[static_cast<std::size_t>(j)] = w * (samples[static_cast<std::size_t>(j)] - mean);
  }

  // Bins k >= 1 with k fs / L in the band, below Nyquist (k <= L / 2 - 1, as the original).
  const int L = params_.zero_pad ? n_ : m;
  bin_hz_ = params_.sample_rate_hz / L;
  first_bin_ = std::max(1, static_cast<int>(std::ceil(params_.min_frequency_hz / bin_hz_ - 1e-9)));
  const int last_bin =
      std::min(L / 2 - 1, static_cast<int>(std::floor(params_.max_frequency_hz / bin_hz_ + 1e-9)));
  bins_ = std::max(0, last_bin - first_bin_ + 1);
  for (int b = 0; b < bins_; ++b) {
    const double a = -2.0 * std::numbers::pi * (first_bin_ + b) / L;
    const double cr = std::cos(a), ci = std::sin(a);
    double zr = 1.0, zi = 0.0;  // exp(i a j), rotated sample by sample
    double re = 0.0, im = 0.0;
    for (int j = 0; j < m; ++j) {
      const double x = centred_[static_cast<std::size_t>(j)];
      re += x * zr;
      im += x * zi;
      const double nr = zr * cr - zi * ci;
      zi = zr * ci + zi * cr;
      zr = nr;
    }
    amplitude_[static_cast<std::size_t>(b)] = 2.0 * std::hypot(re, im) / wsum;
    phase_[static_cast<std::size_t>(b)] = std::atan2(im, re);
  }

  // Candidates: every bin, or the local maxima strictly inside the band (edge bins as guards).
  int candidates = 0;
  for (int b = 0; b < bins_; ++b) {
    const double a = amplitude_[static_cast<std::size_t>(b)];
    if (params_.local_maxima && (b == 0 || b + 1 >= bins_ ||
                                 !(a > amplitude_[static_cast<std::size_t>(b - 1)] &&
                                   a >= amplitude_[static_cast<std::size_t>(b + 1)]))) {
      continue;
    }
    order_[static_cast<std::size_t>(candidates++)] = b;
  }
  if (candidates == 0) return true;
  const int take = std::min(candidates, params_.max_components);
  const auto first = order_.begin();
  std::partial_sort(first, first + take, first + candidates, [&](int x, int y) {
    const double ax = amplitude_[static_cast<std::size_t>(x)];
    const double ay = amplitude_[static_cast<std::size_t>(y)];
    return ax > ay || (ax == ay && x < y);
  });
  // A numerical zero is not a component (a constant signal leaves ~1e-16 in every bin).
  double sum_sq = 0.0;
  for (double x : samples) sum_sq += (x - out.mean) * (x - out.mean);
  const double largest = amplitude_[static_cast<std::size_t>(order_[0])];
  if (!(largest > 1e-9 * std::sqrt(sum_sq / m) + 1e-12 * (std::abs(out.mean) + 1.0))) return true;
  const double floor = params_.threshold * largest;
  int count = 0;
  for (int i = 0; i < take; ++i) {
    const int b = order_[static_cast<std::size_t>(i)];
    const double a = amplitude_[static_cast<std::size_t>(b)];
    // Strictly above the threshold (fft_estimate.cpp); the largest always passes.
    if (!(a > floor) && i > 0) break;
    WaveComponent& c = out.components[static_cast<std::size_t>(count++)];
    c.frequency_hz = bin_frequency_hz(b);
    c.amplitude = a;
    c.phase_rad = phase_[static_cast<std::size_t>(b)];
  }
  out.size = count;
  return true;
}

}  // namespace deckland::baseline
