#include "deckland/estimation/wave_frequency_identifier.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>

namespace deckland::estimation {

WaveFrequencyIdentifier::WaveFrequencyIdentifier(const WaveIdentifierParams& p) : params_(p) {
  auto bad = [](const char* what) {
    throw std::invalid_argument(std::string("WaveIdentifierParams: ") + what);
  };
  if (!(p.window_s > 0.0) || !std::isfinite(p.window_s)) bad("window_s must be > 0");
  if (!(p.sample_rate_hz > 0.0) || !std::isfinite(p.sample_rate_hz))
    bad("sample_rate_hz must be > 0");
  if (p.window_s * p.sample_rate_hz + 1.0 > kMaxIdentifierSamples)
    bad("window_s * sample_rate_hz exceeds kMaxIdentifierSamples");
  if (!(p.omega_min_radps > 0.0) || !(p.omega_max_radps > p.omega_min_radps) ||
      !std::isfinite(p.omega_max_radps))
    bad("need 0 < omega_min_radps < omega_max_radps");
  if (p.omega_max_radps >= std::numbers::pi * p.sample_rate_hz)
    bad("omega_max_radps must be below the Nyquist frequency pi * sample_rate_hz");
  if (p.num_candidates < 8 || p.num_candidates > kMaxCandidateFrequencies)
    bad("num_candidates must be in [8, kMaxCandidateFrequencies]");
  if (!(p.min_separation_radps >= 0.0)) bad("min_separation_radps must be >= 0");
  if (!(p.relative_threshold >= 0.0 && p.relative_threshold < 1.0))
    bad("relative_threshold must be in [0, 1)");
  if (!(p.min_coverage > 0.0 && p.min_coverage <= 1.0)) bad("min_coverage must be in (0, 1]");
}

void WaveFrequencyIdentifier::clear() {
  head_ = 0;
  count_ = 0;
  last_t_ = 0.0;
}

const WaveFrequencyIdentifier::Sample& WaveFrequencyIdentifier::at(int i) const {
  return ring_[static_cast<std::size_t>((head_ + i) % kMaxIdentifierSamples)];
}

bool WaveFrequencyIdentifier::add_sample(double t, double roll, double pitch, double accel) {
  if (!std::isfinite(t)) return false;
  if (count_ > 0 && t < last_t_ + (1.0 - 1e-6) / params_.sample_rate_hz) return false;
  Sample s;
  s.t = t;
  s.v = {roll, pitch, accel};
  bool any = false;
  for (int c = 0; c < kIdentifierChannels; ++c) {
    const std::size_t cc = static_cast<std::size_t>(c);
    s.ok[cc] = std::isfinite(s.v[cc]);
    any = any || s.ok[cc];
  }
  if (!any) return false;
  if (count_ == kMaxIdentifierSamples) {
    head_ = (head_ + 1) % kMaxIdentifierSamples;
    --count_;
  }
  ring_[static_cast<std::size_t>((head_ + count_) % kMaxIdentifierSamples)] = s;
  ++count_;
  last_t_ = t;
  return true;
}

WaveIdResult WaveFrequencyIdentifier::identify(double t_end) const {
  WaveIdResult out;
  if (!std::isfinite(t_end) || count_ < 8) return out;
  const double W = params_.window_s;
  const double t_start = t_end - W;
  int first = 0;
  while (first < count_ && at(first).t < t_start) ++first;
  int last = count_ - 1;
  while (last >= first && at(last).t > t_end) --last;
  const int n = last - first + 1;
  if (n < 8) return out;
  if (at(last).t - at(first).t < params_.min_coverage * W) return out;
  out.samples_used = n;

  const int nc = params_.num_candidates;
  const double w0 = params_.omega_min_radps;
  const double dw = (params_.omega_max_radps - w0) / (nc - 1);
  std::array<double, kMaxCandidateFrequencies> total{};

  for (int c = 0; c < kIdentifierChannels; ++c) {
    const std::size_t cc = static_cast<std::size_t>(c);
    // Weighted linear detrend (least squares on t - t_start) over this channel's samples.
    double s0 = 0, s1 = 0, s2 = 0, sy = 0, sty = 0;
    int m = 0;
    for (int i = first; i <= last; ++i) {
      const Sample& s = at(i);
      if (!s.ok[cc]) continue;
      const double tau = s.t - t_start;
      s0 += 1;
      s1 += tau;
      s2 += tau * tau;
      sy += s.v[cc];
      sty += tau * s.v[cc];
      ++m;
    }
    if (m < n / 2 || m < 8) continue;
    const double det = s0 * s2 - s1 * s1;
    const double slope = (det > 0.0) ? (s0 * sty - s1 * sy) / det : 0.0;
    const double icpt = (sy - slope * s1) / s0;

    std::array<std::complex<double>, kMaxCandidateFrequencies> X{};
    double energy = 0.0;
    for (int i = first; i <= last; ++i) {
      const Sample& s = at(i);
      if (!s.ok[cc]) continue;
      const double tau = s.t - t_start;
      const double hann = 0.5 * (1.0 - std::cos(2.0 * std::numbers::pi * tau / W));
      const double y = hann * (s.v[cc] - icpt - slope * tau);
      energy += y * y;
      std::complex<double> z = std::polar(1.0, -w0 * tau);
      const std::complex<double> dz = std::polar(1.0, -dw * tau);
      for (int j = 0; j < nc; ++j) {
        X[static_cast<std::size_t>(j)] += y * z;
        z *= dz;
      }
    }
    if (!(energy > 0.0)) continue;
    for (int j = 0; j < nc; ++j) {
      total[static_cast<std::size_t>(j)] += std::norm(X[static_cast<std::size_t>(j)]) / energy;
    }
  }

  // Local maxima, strongest first.
  std::array<int, kMaxCandidateFrequencies> peaks{};
  int np = 0;
  for (int j = 1; j + 1 < nc; ++j) {
    const double pj = total[static_cast<std::size_t>(j)];
    if (pj > 0.0 && pj > total[static_cast<std::size_t>(j - 1)] &&
        pj >= total[static_cast<std::size_t>(j + 1)]) {
      peaks[static_cast<std::size_t>(np++)] = j;
    }
  }
  if (np == 0) return out;
  std::sort(peaks.begin(), peaks.begin() + np, [&](int a, int b) {
    return total[static_cast<std::size_t>(a)] > total[static_cast<std::size_t>(b)];
  });
  const double p_max = total[static_cast<std::size_t>(peaks[0])];
  int chosen = 0;
  for (int q = 0; q < np && chosen < kMaxOscillators; ++q) {
    const int j = peaks[static_cast<std::size_t>(q)];
    const double pj = total[static_cast<std::size_t>(j)];
    if (pj < params_.relative_threshold * p_max) break;
    // Gaussian interpolation through the log-power of j-1, j, j+1.
    const double a = std::log(std::max(total[static_cast<std::size_t>(j - 1)], 1e-300));
    const double b = std::log(pj);
    const double cc = std::log(std::max(total[static_cast<std::size_t>(j + 1)], 1e-300));
    const double den = a - 2.0 * b + cc;
    const double delta = (den < 0.0) ? std::clamp(0.5 * (a - cc) / den, -0.5, 0.5) : 0.0;
    const double w = w0 + (j + delta) * dw;
    bool far = true;
    for (int k = 0; k < chosen; ++k) {
      if (std::abs(w - out.frequencies.omega_radps[static_cast<std::size_t>(k)]) <
          params_.min_separation_radps)
        far = false;
    }
    if (!far) continue;
    out.frequencies.omega_radps[static_cast<std::size_t>(chosen)] = w;
    out.power[static_cast<std::size_t>(chosen)] = pj;
    ++chosen;
  }
  out.peaks = chosen;
  out.valid = chosen > 0;
  return out;
}

}  // namespace deckland::estimation
