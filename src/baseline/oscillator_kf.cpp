#include "deckland/baseline/oscillator_kf.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace deckland::baseline {

void OscillatorKfParams::validate() const {
  auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      throw std::invalid_argument(std::string("OscillatorKfParams.") + name +
                                  ": expected a positive number, got " + std::to_string(v));
    }
  };
  positive(r, "r");
  positive(measurement_rate_hz, "measurement_rate_hz");
  positive(q, "q");
  positive(q_offset, "q_offset");
  positive(step_s, "step_s");
  positive(match_tolerance_hz, "match_tolerance_hz");
  positive(p0_offset, "p0_offset");
  positive(p0_oscillator, "p0_oscillator");
}

OscillatorKfParams OscillatorKfParams::heave_defaults() {
  OscillatorKfParams p;
  p.q = 0.001;
  p.p0_offset = 1.0;
  return p;
}

OscillatorBankKf::OscillatorBankKf(const OscillatorKfParams& params) : params_(params) {
  params_.validate();
}

void OscillatorBankKf::start(double t_s, double y0) {
  started_ = std::isfinite(t_s) && std::isfinite(y0);
  t_s_ = started_ ? t_s : 0.0;
  n_osc_ = 0;
  x_.setZero();
  P_.setZero();
  if (started_) {
    x_(0) = y0;
    P_(0, 0) = params_.p0_offset;
  }
}

bool OscillatorBankKf::reconfigure(const ComponentSet& set) {
  if (!started_ || set.size < 0 || set.size > kMaxWaveComponents || !std::isfinite(set.t_ref_s)) {
    return false;
  }
  for (int i = 0; i < set.size; ++i) {
    const WaveComponent& c = set.components[static_cast<std::size_t>(i)];
    if (!(c.frequency_hz > 0.0) || !std::isfinite(c.frequency_hz) || !std::isfinite(c.amplitude) ||
        !std::isfinite(c.phase_rad)) {
      return false;
    }
  }
  // Map new oscillator i -> old oscillator (or -1), each old one used at most once.
  std::array<int, kMaxWaveComponents> from{};
  std::array<bool, kMaxWaveComponents> used{};
  used.fill(false);
  const double tol_w = 2.0 * std::numbers::pi * params_.match_tolerance_hz;
  for (int i = 0; i < set.size; ++i) {
    const double w =
        2.0 * std::numbers::pi * set.components[static_cast<std::size_t>(i)].frequency_hz;
    int best = -1;
    double best_d = tol_w;
    for (int j = 0; j < n_osc_; ++j) {
      const double d = std::abs(omega_[static_cast<std::size_t>(j)] - w);
      if (!used[static_cast<std::size_t>(j)] && d <= best_d) {
        best = j;
        best_d = d;
      }
    }
    from[static_cast<std::size_t>(i)] = best;
    if (best >= 0) used[static_cast<std::size_t>(best)] = true;
  }
  // Old state index of new state index (offset 0 -> 0), -1 for a fresh state.
  auto old_index = [&](int s) {
    if (s == 0) return 0;
    const int i = (s - 1) / 2;
    const int o = from[static_cast<std::size_t>(i)];
    return o < 0 ? -1 : 1 + 2 * o + (s - 1) % 2;
  };
  const int n_new = 1 + 2 * set.size;
  x_new_.setZero();
  P_new_.setZero();
  for (int a = 0; a < n_new; ++a) {
    const int oa = old_index(a);
    if (oa < 0) continue;
    x_new_(a) = x_(oa);
    for (int b = 0; b < n_new; ++b) {
      const int ob = old_index(b);
      if (ob >= 0) P_new_(a, b) = P_(oa, ob);
    }
  }
  for (int i = 0; i < set.size; ++i) {
    const WaveComponent& c = set.components[static_cast<std::size_t>(i)];
    const double w = 2.0 * std::numbers::pi * c.frequency_hz;
    omega_[static_cast<std::size_t>(i)] = w;
    if (from[static_cast<std::size_t>(i)] >= 0) continue;
    const double theta = w * (t_s_ - set.t_ref_s) + c.phase_rad;
    const int s = 1 + 2 * i;
    x_new_(s) = c.amplitude * std::cos(theta);
    x_new_(s + 1) = -c.amplitude * w * std::sin(theta);
    P_new_(s, s) = params_.p0_oscillator;
    P_new_(s + 1, s + 1) = params_.p0_oscillator;
  }
  n_osc_ = set.size;
  x_ = x_new_;
  P_ = P_new_;
  return true;
}

void OscillatorBankKf::transition(double dt, Vector& x) const {
  for (int i = 0; i < n_osc_; ++i) {
    const double w = omega_[static_cast<std::size_t>(i)];
    const double c = std::cos(w * dt), s = std::sin(w * dt);
    const int k = 1 + 2 * i;
    const double p = x(k), v = x(k + 1);
    x(k) = c * p + s / w * v;
    x(k + 1) = -w * s * p + c * v;
  }
}

void OscillatorBankKf::transition_covariance(double dt, Matrix& P) const {
  // P <- F P F' with F block-diagonal: rotate row pairs, then column pairs.
  const int n = states();
  for (int i = 0; i < n_osc_; ++i) {
    const double w = omega_[static_cast<std::size_t>(i)];
    const double c = std::cos(w * dt), s = std::sin(w * dt);
    const int k = 1 + 2 * i;
    for (int col = 0; col < n; ++col) {
      const double a = P(k, col), b = P(k + 1, col);
      P(k, col) = c * a + s / w * b;
      P(k + 1, col) = -w * s * a + c * b;
    }
    for (int row = 0; row < n; ++row) {
      const double a = P(row, k), b = P(row, k + 1);
      P(row, k) = c * a + s / w * b;
      P(row, k + 1) = -w * s * a + c * b;
    }
  }
}

bool OscillatorBankKf::predict_to(double t_s) {
  if (!started_ || !std::isfinite(t_s) || t_s < t_s_) return false;
  const double dt = t_s - t_s_;
  if (dt > 0.0) {
    transition(dt, x_);
    transition_covariance(dt, P_);
    // Qd = (Phi Qc Phi' + Qc) dt / 2 (file comment): per oscillator block, with
    // Phi = [c, s / w; -w s, c], Phi Phi' = [c^2 + s^2 / w^2, c s (1 / w - w); ., w^2 s^2 + c^2].
    const double h = 0.5 * params_.q * dt;
    P_(0, 0) += params_.q_offset * dt;
    for (int i = 0; i < n_osc_; ++i) {
      const double w = omega_[static_cast<std::size_t>(i)];
      const double c = std::cos(w * dt), sn = std::sin(w * dt);
      const int k = 1 + 2 * i;
      P_(k, k) += h * (1.0 + c * c + sn * sn / (w * w));
      P_(k + 1, k + 1) += h * (1.0 + w * w * sn * sn + c * c);
      const double off = h * c * sn * (1.0 / w - w);
      P_(k, k + 1) += off;
      P_(k + 1, k) += off;
    }
  }
  t_s_ = t_s;
  return true;
}

bool OscillatorBankKf::update(double y) {
  if (!started_ || !std::isfinite(y)) return false;
  const int n = states();
  // H = [1, 1, 0, 1, 0, ...]: the offset and every oscillator position.
  k_.setZero();
  double hx = x_(0);
  for (int a = 0; a < n; ++a) k_(a) = P_(a, 0);
  for (int i = 0; i < n_osc_; ++i) {
    const int s = 1 + 2 * i;
    hx += x_(s);
    for (int a = 0; a < n; ++a) k_(a) += P_(a, s);
  }
  // k_ = P H'; S = H P H' + r.
  double hph = k_(0);
  for (int i = 0; i < n_osc_; ++i) hph += k_(1 + 2 * i);
  const double S = hph + params_.grid_r();
  if (!(S > 0.0) || !std::isfinite(S)) return false;
  const double innov = y - hx;
  // x += K innov with K = P H' / S; P -= K (H P) = (P H')(P H')' / S (P symmetric).
  for (int a = 0; a < n; ++a) x_(a) += k_(a) / S * innov;
  for (int a = 0; a < n; ++a) {
    for (int b = 0; b < n; ++b) P_(a, b) -= k_(a) * k_(b) / S;
  }
  // Keep P symmetric against round-off.
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      const double m = 0.5 * (P_(a, b) + P_(b, a));
      P_(a, b) = m;
      P_(b, a) = m;
    }
  }
  return true;
}

double OscillatorBankKf::output() const {
  double y = x_(0);
  for (int i = 0; i < n_osc_; ++i) y += x_(1 + 2 * i);
  return y;
}

double OscillatorBankKf::output_rate() const {
  double v = 0.0;
  for (int i = 0; i < n_osc_; ++i) v += x_(2 + 2 * i);
  return v;
}

double OscillatorBankKf::output_variance() const {
  double var = P_(0, 0);
  for (int i = 0; i < n_osc_; ++i) {
    const int s = 1 + 2 * i;
    var += 2.0 * P_(0, s);
    for (int j = 0; j < n_osc_; ++j) var += P_(s, 1 + 2 * j);
  }
  return var;
}

void OscillatorBankKf::forecast(double dt_ahead_s, double& y, double& y_rate,
                                double& variance) const {
  const double dt = std::isfinite(dt_ahead_s) ? std::max(dt_ahead_s, 0.0) : 0.0;
  y = x_(0);
  y_rate = 0.0;
  // h = F' H': the output row propagated backwards, h'P h the output variance.
  std::array<double, kMaxStates> h{};
  h[0] = 1.0;
  for (int i = 0; i < n_osc_; ++i) {
    const double w = omega_[static_cast<std::size_t>(i)];
    const double c = std::cos(w * dt), s = std::sin(w * dt);
    const int k = 1 + 2 * i;
    const double p = x_(k), v = x_(k + 1);
    y += c * p + s / w * v;
    y_rate += -w * s * p + c * v;
    h[static_cast<std::size_t>(k)] = c;
    h[static_cast<std::size_t>(k + 1)] = s / w;
  }
  const int n = states();
  double var = 0.0;
  for (int a = 0; a < n; ++a) {
    double row = 0.0;
    for (int b = 0; b < n; ++b) row += P_(a, b) * h[static_cast<std::size_t>(b)];
    var += h[static_cast<std::size_t>(a)] * row;
  }
  variance = var + dt * (params_.q_offset + params_.q * n_osc_);
}

double OscillatorBankKf::amplitude(int i) const {
  if (i < 0 || i >= n_osc_) return 0.0;
  const int k = 1 + 2 * i;
  const double w = omega_[static_cast<std::size_t>(i)];
  return std::hypot(x_(k), x_(k + 1) / w);
}

}  // namespace deckland::baseline
