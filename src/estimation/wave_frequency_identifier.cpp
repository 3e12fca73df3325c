#include "deckland/estimation/wave_frequency_identifier.hpp"

#include <Eigen/Dense>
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
  if (!(p.directional_window_s > 0.0) || !std::isfinite(p.directional_window_s) ||
      p.directional_window_s * p.sample_rate_hz + 1.0 > kMaxIdentifierSamples)
    bad("directional_window_s must be > 0, with directional_window_s * sample_rate_hz within "
        "kMaxIdentifierSamples");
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
  if (!(p.min_track_width_m >= 0.0) || !std::isfinite(p.min_track_width_m))
    bad("min_track_width_m must be >= 0");
  if (p.num_directions < 4 || p.num_directions > kMaxWaveDirections)
    bad("num_directions must be in [4, kMaxWaveDirections]");
  if (p.coarse_stride < 1 || p.coarse_stride * 8 > p.num_candidates)
    bad("coarse_stride must be in [1, num_candidates / 8]");
  if (!(p.gravity_mps2 > 0.0) || !std::isfinite(p.gravity_mps2)) bad("gravity_mps2 must be > 0");
}

void WaveFrequencyIdentifier::clear() {
  head_ = 0;
  count_ = 0;
  last_t_ = 0.0;
}

void WaveFrequencyIdentifier::copy_samples_from(const WaveFrequencyIdentifier& other,
                                                double t_start) {
  if (other.params_.sample_rate_hz != params_.sample_rate_hz) {
    throw std::invalid_argument("WaveFrequencyIdentifier::copy_samples_from: sample rates differ");
  }
  int first = 0;
  while (first < other.count_ && other.at(first).t < t_start) ++first;
  head_ = 0;
  count_ = 0;
  for (int i = first; i < other.count_; ++i)
    ring_[static_cast<std::size_t>(count_++)] = other.at(i);
  last_t_ = other.last_t_;
}

const WaveFrequencyIdentifier::Sample& WaveFrequencyIdentifier::at(int i) const {
  return ring_[static_cast<std::size_t>((head_ + i) % kMaxIdentifierSamples)];
}

double encounter_frequency(double omega_radps, double direction_rad, const Eigen::Vector2d& v_xy,
                           double gravity_mps2) {
  const Eigen::Vector2d d(std::cos(direction_rad), std::sin(direction_rad));
  return std::abs(omega_radps - omega_radps * omega_radps / gravity_mps2 * d.dot(v_xy));
}

bool WaveFrequencyIdentifier::add_sample(double t, double roll, double pitch, double accel,
                                         const Eigen::Vector2d& p_xy_w) {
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
  s.has_p = p_xy_w.allFinite();
  if (s.has_p) s.p_xy = p_xy_w;
  if (count_ == kMaxIdentifierSamples) {
    head_ = (head_ + 1) % kMaxIdentifierSamples;
    --count_;
  }
  ring_[static_cast<std::size_t>((head_ + count_) % kMaxIdentifierSamples)] = s;
  ++count_;
  last_t_ = t;
  return true;
}

double WaveFrequencyIdentifier::omega_at(double j) const {
  return params_.omega_min_radps +
         j * (params_.omega_max_radps - params_.omega_min_radps) / (params_.num_candidates - 1);
}

void WaveFrequencyIdentifier::spectrum(const Window& w, const Eigen::Vector2d& direction,
                                       int j_begin, int count, int stride, double* total) const {
  using C = std::complex<double>;
  std::array<std::array<C, kMaxCandidateFrequencies>, kIdentifierChannels> X{};
  const double w_b = omega_at(j_begin);
  const double dw = omega_at(j_begin + stride) - w_b;
  const double inv_g = 1.0 / params_.gravity_mps2;
  for (int i = 0; i < w.n; ++i) {
    const Point& pt = points_[static_cast<std::size_t>(i)];
    // Phase phi_n = omega_n tau - (omega_n^2 / g) sd with omega_n = w_b + n dw: its first
    // difference is linear in n, so the phasor exp(-i phi_n) advances by r_n, and r_n by c.
    const double sd = direction.dot(pt.p_rel) * inv_g;
    C z = std::polar(1.0, -(w_b * pt.tau - w_b * w_b * sd));
    C r = std::polar(1.0, -(dw * pt.tau - (2.0 * w_b * dw + dw * dw) * sd));
    const C cr = std::polar(1.0, 2.0 * dw * dw * sd);
    const double y0 = pt.y[0], y1 = pt.y[1], y2 = pt.y[2];
    for (int n = 0; n < count; ++n) {
      const auto un = static_cast<std::size_t>(n);
      X[0][un] += y0 * z;
      X[1][un] += y1 * z;
      X[2][un] += y2 * z;
      z *= r;
      r *= cr;
    }
  }
  for (int n = 0; n < count; ++n) {
    double p = 0.0;
    for (int c = 0; c < kIdentifierChannels; ++c) {
      const std::size_t cc = static_cast<std::size_t>(c);
      if (w.use[cc]) p += std::norm(X[cc][static_cast<std::size_t>(n)]) / w.energy[cc];
    }
    total[n] = p;
  }
}

void WaveFrequencyIdentifier::subtract_component(const Window& w, double omega,
                                                 const Eigen::Vector2d& direction) const {
  // Least squares per channel of y = hann (a cos phi + b sin phi), phi = omega tau - k d.x.
  const double k = omega * omega / params_.gravity_mps2;
  for (int c = 0; c < kIdentifierChannels; ++c) {
    const std::size_t cc = static_cast<std::size_t>(c);
    if (!w.use[cc]) continue;
    double scc = 0, scs = 0, sss = 0, syc = 0, sys = 0;
    for (int i = 0; i < w.n; ++i) {
      const Point& pt = points_[static_cast<std::size_t>(i)];
      if (!pt.ok[cc]) continue;
      const double ph = omega * pt.tau - k * direction.dot(pt.p_rel);
      const double hc = pt.hann * std::cos(ph), hs = pt.hann * std::sin(ph);
      scc += hc * hc;
      scs += hc * hs;
      sss += hs * hs;
      syc += pt.y[cc] * hc;
      sys += pt.y[cc] * hs;
    }
    const double det = scc * sss - scs * scs;
    if (!(det > 0.0)) continue;
    const double a = (sss * syc - scs * sys) / det;
    const double b = (scc * sys - scs * syc) / det;
    for (int i = 0; i < w.n; ++i) {
      Point& pt = points_[static_cast<std::size_t>(i)];
      if (!pt.ok[cc]) continue;
      const double ph = omega * pt.tau - k * direction.dot(pt.p_rel);
      pt.y[cc] -= pt.hann * (a * std::cos(ph) + b * std::sin(ph));
    }
  }
}

namespace {

/// Local maxima of p[0..n), strongest first; returns how many.
int local_maxima(const double* p, int n, std::array<int, kMaxCandidateFrequencies>& peaks) {
  int np = 0;
  for (int j = 1; j + 1 < n; ++j) {
    if (p[j] > 0.0 && p[j] > p[j - 1] && p[j] >= p[j + 1])
      peaks[static_cast<std::size_t>(np++)] = j;
  }
  std::sort(peaks.begin(), peaks.begin() + np, [&](int a, int b) { return p[a] > p[b]; });
  return np;
}

/// Offset in (-0.5, 0.5) of the Gaussian (log-parabola) through (-1, a), (0, b), (1, c).
double gaussian_offset(double a, double b, double c) {
  const double la = std::log(std::max(a, 1e-300));
  const double lb = std::log(std::max(b, 1e-300));
  const double lc = std::log(std::max(c, 1e-300));
  const double den = la - 2.0 * lb + lc;
  return (den < 0.0) ? std::clamp(0.5 * (la - lc) / den, -0.5, 0.5) : 0.0;
}

Eigen::Vector2d unit(double theta) {
  return {std::cos(theta), std::sin(theta)};
}

}  // namespace

bool WaveFrequencyIdentifier::prepare(double t_end, double window_s, Window& w) const {
  w = Window{};
  const double t_start = t_end - window_s;
  int first = 0;
  while (first < count_ && at(first).t < t_start) ++first;
  int last = count_ - 1;
  while (last >= first && at(last).t > t_end) --last;
  w.n = last - first + 1;
  if (w.n < 8) return false;
  if (at(last).t - at(first).t < params_.min_coverage * window_s) return false;

  // Weighted linear detrend (least squares on t - t_start) of each channel.
  std::array<double, kIdentifierChannels> icpt{}, slope{};
  for (int c = 0; c < kIdentifierChannels; ++c) {
    const std::size_t cc = static_cast<std::size_t>(c);
    double s0 = 0, s1 = 0, s2 = 0, sy = 0, sty = 0;
    for (int i = first; i <= last; ++i) {
      const Sample& s = at(i);
      if (!s.ok[cc]) continue;
      const double tau = s.t - t_start;
      s0 += 1;
      s1 += tau;
      s2 += tau * tau;
      sy += s.v[cc];
      sty += tau * s.v[cc];
    }
    if (s0 < w.n / 2 || s0 < 8) continue;
    const double det = s0 * s2 - s1 * s1;
    slope[cc] = (det > 0.0) ? (s0 * sty - s1 * sy) / det : 0.0;
    icpt[cc] = (sy - slope[cc] * s1) / s0;
    w.use[cc] = true;
  }
  // The windowed, detrended channels and their energy (the periodogram's normalisation).
  w.has_positions = params_.directional;
  const Eigen::Vector2d p_ref = at(first).p_xy;
  for (int i = first; i <= last; ++i) {
    const Sample& s = at(i);
    Point& pt = points_[static_cast<std::size_t>(i - first)];
    pt.tau = s.t - t_start;
    pt.hann = 0.5 * (1.0 - std::cos(2.0 * std::numbers::pi * pt.tau / window_s));
    pt.p_rel = s.p_xy - p_ref;
    w.has_positions = w.has_positions && s.has_p;
    for (int c = 0; c < kIdentifierChannels; ++c) {
      const std::size_t cc = static_cast<std::size_t>(c);
      pt.ok[cc] = w.use[cc] && s.ok[cc];
      pt.y[cc] = pt.ok[cc] ? pt.hann * (s.v[cc] - icpt[cc] - slope[cc] * pt.tau) : 0.0;
      w.energy[cc] += pt.y[cc] * pt.y[cc];
    }
  }
  for (int c = 0; c < kIdentifierChannels; ++c) {
    const std::size_t cc = static_cast<std::size_t>(c);
    w.use[cc] = w.use[cc] && w.energy[cc] > 0.0;
  }
  return w.use[0] || w.use[1] || w.use[2];
}

bool WaveFrequencyIdentifier::track_bends(const Window& w) const {
  // The track's smaller principal extent: the square root of the smaller eigenvalue of the
  // covariance of its positions.
  if (!w.has_positions) return false;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  Eigen::Matrix2d second = Eigen::Matrix2d::Zero();
  for (int i = 0; i < w.n; ++i) {
    const Eigen::Vector2d& p = points_[static_cast<std::size_t>(i)].p_rel;
    mean += p;
    second += p * p.transpose();
  }
  mean /= w.n;
  const Eigen::Matrix2d cov = second / w.n - mean * mean.transpose();
  const double tr = cov.trace(), det = cov.determinant();
  const double lambda_min = 0.5 * tr - std::sqrt(std::max(0.25 * tr * tr - det, 0.0));
  return std::sqrt(std::max(lambda_min, 0.0)) >= params_.min_track_width_m;
}

WaveIdResult WaveFrequencyIdentifier::identify(double t_end) const {
  WaveIdResult out;
  if (!std::isfinite(t_end) || count_ < 8) return out;
  // The directional search over the longer window if its track bends, else the plain one.
  Window w;
  const bool directional =
      params_.directional && prepare(t_end, params_.directional_window_s, w) && track_bends(w);
  if (!directional && !prepare(t_end, params_.window_s, w)) return out;
  out.samples_used = w.n;
  int chosen = 0;
  auto add_peak = [&](double omega, double theta, double power) {
    for (int k = 0; k < chosen; ++k) {
      if (std::abs(omega - out.frequencies.omega_radps[static_cast<std::size_t>(k)]) <
          params_.min_separation_radps)
        return;
    }
    const auto uc = static_cast<std::size_t>(chosen++);
    out.frequencies.omega_radps[uc] = omega;
    out.power[uc] = power;
    out.direction_rad[uc] = directional ? std::remainder(theta, 2.0 * std::numbers::pi) : 0.0;
  };

  const int nc = params_.num_candidates;
  std::array<double, kMaxCandidateFrequencies> total{};
  if (!directional) {
    spectrum(w, Eigen::Vector2d::Zero(), 0, nc, 1, total.data());
    std::array<int, kMaxCandidateFrequencies> peaks{};
    const int np = local_maxima(total.data(), nc, peaks);
    for (int q = 0; q < np && chosen < kMaxOscillators; ++q) {
      const auto j = static_cast<std::size_t>(peaks[static_cast<std::size_t>(q)]);
      if (total[j] < params_.relative_threshold * total[static_cast<std::size_t>(peaks[0])]) break;
      add_peak(
          omega_at(static_cast<double>(j) + gaussian_offset(total[j - 1], total[j], total[j + 1])),
          0.0, total[j]);
    }
  } else {
    // Greedy (CLEAN-like): the strongest (omega, direction) of the residual, refined, fitted
    // and subtracted, until kMaxOscillators peaks or a peak below the threshold. Subtracting
    // removes the component's ridge too: on the part of the window that one leg fills,
    // every (omega, direction) with the same encounter frequency is nearly as coherent.
    const int stride = params_.coarse_stride;
    const int count = (nc - 1) / stride + 1;
    const double dtheta = 2.0 * std::numbers::pi / params_.num_directions;
    double p_first = 0.0;
    for (int iter = 0; iter < 2 * kMaxOscillators && chosen < kMaxOscillators; ++iter) {
      double best_p = -1.0, best_th = 0.0;
      int best_j = 0;
      for (int m = 0; m < params_.num_directions; ++m) {
        spectrum(w, unit(m * dtheta), 0, count, stride, total.data());
        for (int j = 1; j + 1 < count; ++j) {
          if (total[static_cast<std::size_t>(j)] > best_p) {
            best_p = total[static_cast<std::size_t>(j)];
            best_j = j;
            best_th = m * dtheta;
          }
        }
      }
      if (iter == 0) p_first = best_p;
      if (!(best_p > 0.0) || best_p < params_.relative_threshold * p_first) break;
      // Fine: candidates j*stride +- (stride + 1), directions within one coarse step.
      constexpr int kFineDirections = 9;
      const int j0 = std::max(0, best_j * stride - stride - 1);
      const int m = std::min(nc, best_j * stride + stride + 2) - j0;
      double power = -1.0, theta = best_th, omega = omega_at(best_j * stride);
      for (int d = 0; d < kFineDirections; ++d) {
        const double th = best_th + dtheta * (2.0 * d / (kFineDirections - 1) - 1.0);
        spectrum(w, unit(th), j0, m, 1, total.data());
        for (int i = 1; i + 1 < m; ++i) {
          const auto ui = static_cast<std::size_t>(i);
          if (total[ui] > power) {
            power = total[ui];
            theta = th;
            omega = omega_at(j0 + i + gaussian_offset(total[ui - 1], total[ui], total[ui + 1]));
          }
        }
      }
      subtract_component(w, omega, unit(theta));
      add_peak(omega, theta, power);
    }
  }
  out.peaks = chosen;
  out.valid = chosen > 0;
  out.directional = directional && chosen > 0;
  return out;
}

}  // namespace deckland::estimation
