#include "deckland/sensing/noise.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace deckland::sensing {

namespace {
[[noreturn]] void fail(const char* what, const std::string& msg) {
  throw std::invalid_argument(std::string(what) + ": " + msg);
}
bool is_prob(double p) {
  return std::isfinite(p) && p >= 0.0 && p <= 1.0;
}
}  // namespace

SampleClock::SampleClock(double rate_hz, double t0_s) {
  if (!std::isfinite(rate_hz) || rate_hz <= 0.0) {
    throw std::invalid_argument("SampleClock: rate_hz must be finite and > 0, got " +
                                std::to_string(rate_hz));
  }
  if (!std::isfinite(t0_s)) throw std::invalid_argument("SampleClock: t0_s must be finite");
  period_s_ = 1.0 / rate_hz;
  t0_s_ = t0_s;
  next_s_ = t0_s;
}

bool SampleClock::is_due(double t_s) const {
  // A small tolerance lets t = k * dt of a simulator hit the instants despite rounding.
  return std::isfinite(t_s) && !(t_s + 1e-6 * period_s_ < next_s_);
}

bool SampleClock::due(double t_s) {
  // Instants are t0 + n / rate computed from the index (no accumulated rounding).
  if (!is_due(t_s)) return false;
  const double eps = 1e-6 * period_s_;
  const double n_now = std::floor((t_s + eps - t0_s_) / period_s_);
  index_ = std::max(index_ + 1.0, n_now + 1.0);
  next_s_ = t0_s_ + index_ * period_s_;
  return true;
}

BiasParams BiasParams::gauss_markov(double sigma_ss, double tau_s) {
  BiasParams p;
  p.initial_sigma = sigma_ss;
  p.tau_s = tau_s;
  p.density = (std::isfinite(tau_s) && tau_s > 0.0) ? sigma_ss * std::sqrt(2.0 / tau_s) : 0.0;
  return p;
}

BiasParams BiasParams::random_walk(double initial_sigma, double density) {
  BiasParams p;
  p.initial_sigma = initial_sigma;
  p.density = density;
  p.tau_s = kInf;
  return p;
}

double BiasParams::steady_state_sigma() const {
  if (!std::isfinite(tau_s)) return density > 0.0 ? kInf : initial_sigma;
  return density * std::sqrt(tau_s / 2.0);
}

void validate(const BiasParams& p, const char* what) {
  if (!std::isfinite(p.initial_sigma) || p.initial_sigma < 0.0)
    fail(what, "initial_sigma must be finite and >= 0");
  if (!std::isfinite(p.density) || p.density < 0.0) fail(what, "density must be finite and >= 0");
  if (std::isnan(p.tau_s) || p.tau_s <= 0.0)
    fail(what, "tau_s must be > 0 (infinity = random walk)");
}

GaussMarkov::GaussMarkov(const BiasParams& p, std::mt19937_64& rng) : p_(p) {
  value_ = p_.initial_sigma > 0.0 ? p_.initial_sigma * n01_(rng) : 0.0;
}

void GaussMarkov::propagate(double dt_s, std::mt19937_64& rng) {
  if (!std::isfinite(dt_s) || dt_s <= 0.0 || p_.density <= 0.0) {
    if (std::isfinite(dt_s) && dt_s > 0.0 && std::isfinite(p_.tau_s))
      value_ *= std::exp(-dt_s / p_.tau_s);  // pure decay
    return;
  }
  const double q = p_.density * p_.density;
  if (!std::isfinite(p_.tau_s)) {
    value_ += std::sqrt(q * dt_s) * n01_(rng);
    return;
  }
  const double phi = std::exp(-dt_s / p_.tau_s);
  // Exact: Var = q tau / 2 (1 - phi^2).
  const double sd = std::sqrt(0.5 * q * p_.tau_s * (1.0 - phi * phi));
  value_ = phi * value_ + sd * n01_(rng);
}

SmoothGaussMarkov::SmoothGaussMarkov(const BiasParams& p, std::mt19937_64& rng) {
  if (!std::isfinite(p.tau_s)) {
    // A constant bias is fine; a random walk has no second-order stationary form.
    if (p.density > 0.0) fail("SmoothGaussMarkov", "tau_s must be finite for a driven drift");
    if (p.initial_sigma > 0.0) value_ = p.initial_sigma * n01_(rng);
    return;
  }
  w0_ = natural_frequency(p);
  const double sigma = p.steady_state_sigma();
  q_ = 4.0 * w0_ * w0_ * w0_ * sigma * sigma;
  if (p.initial_sigma > 0.0) {
    value_ = p.initial_sigma * n01_(rng);
    rate_ = w0_ * p.initial_sigma * n01_(rng);
  }
}

void SmoothGaussMarkov::discretise(double dt_s) {
  dt_cached_ = dt_s;
  const double w = w0_, e = std::exp(-w * dt_s);
  phi_[0][0] = e * (1.0 + w * dt_s);
  phi_[0][1] = e * dt_s;
  phi_[1][0] = -e * w * w * dt_s;
  phi_[1][1] = e * (1.0 - w * dt_s);
  // Q_d = q int_0^dt [phi12(s); phi22(s)] [phi12(s) phi22(s)] ds with phi12 = s e^(-w s) and
  // phi22 = (1 - w s) e^(-w s): composite Simpson (the integrands are smooth on [0, dt]).
  constexpr int kIntervals = 16;
  const double h = dt_s / kIntervals;
  double qaa = 0.0, qab = 0.0, qbb = 0.0;
  for (int i = 0; i <= kIntervals; ++i) {
    const double s = i * h;
    const double wt = (i == 0 || i == kIntervals) ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0);
    const double ex = std::exp(-w * s);
    const double a = s * ex, b = (1.0 - w * s) * ex;
    qaa += wt * a * a;
    qab += wt * a * b;
    qbb += wt * b * b;
  }
  const double k = q_ * h / 3.0;
  qaa *= k;
  qab *= k;
  qbb *= k;
  l11_ = std::sqrt(qaa);
  l21_ = l11_ > 0.0 ? qab / l11_ : 0.0;
  l22_ = std::sqrt(std::max(0.0, qbb - l21_ * l21_));
}

void SmoothGaussMarkov::propagate(double dt_s, std::mt19937_64& rng) {
  if (!std::isfinite(dt_s) || dt_s <= 0.0) return;
  if (dt_s != dt_cached_) discretise(dt_s);
  const double v = phi_[0][0] * value_ + phi_[0][1] * rate_;
  const double r = phi_[1][0] * value_ + phi_[1][1] * rate_;
  if (q_ > 0.0) {
    const double n1 = n01_(rng), n2 = n01_(rng);
    value_ = v + l11_ * n1;
    rate_ = r + l21_ * n1 + l22_ * n2;
  } else {
    value_ = v;
    rate_ = r;
  }
}

Drift::Drift(const BiasParams& p, int order, std::mt19937_64& rng) : order_(order) {
  if (order == 1) {
    first_ = GaussMarkov(p, rng);
  } else if (order == 2) {
    second_ = SmoothGaussMarkov(p, rng);
  } else {
    fail("Drift", "order must be 1 or 2, got " + std::to_string(order));
  }
}

void Drift::propagate(double dt_s, std::mt19937_64& rng) {
  if (order_ == 2) {
    second_.propagate(dt_s, rng);
  } else {
    first_.propagate(dt_s, rng);
  }
}

void validate(const LatencyParams& p, const char* what) {
  if (!std::isfinite(p.min_s) || p.min_s < 0.0) fail(what, "latency min_s must be finite and >= 0");
  if (!std::isfinite(p.mean_s) || p.mean_s < p.min_s) fail(what, "latency mean_s must be >= min_s");
  if (!std::isfinite(p.std_s) || p.std_s < 0.0) fail(what, "latency std_s must be finite and >= 0");
  if (p.std_s > 0.0 && p.mean_s <= p.min_s)
    fail(what, "latency std_s > 0 needs mean_s > min_s (shifted Gamma)");
}

double sample_latency(const LatencyParams& p, std::mt19937_64& rng) {
  if (p.std_s <= 0.0) return p.mean_s;
  const double excess = p.mean_s - p.min_s;
  const double shape = (excess / p.std_s) * (excess / p.std_s);
  const double scale = p.std_s * p.std_s / excess;
  std::gamma_distribution<double> g(shape, scale);
  return p.min_s + g(rng);
}

double BurstLossParams::expected_loss_fraction() const {
  if (mean_bad_s <= 0.0) return p_loss_good;
  if (!std::isfinite(mean_good_s)) return p_loss_good;
  const double pi_bad = mean_bad_s / (mean_good_s + mean_bad_s);
  return (1.0 - pi_bad) * p_loss_good + pi_bad * p_loss_bad;
}

void validate(const BurstLossParams& p, const char* what) {
  if (!is_prob(p.p_loss_good)) fail(what, "p_loss_good must be in [0, 1]");
  if (!is_prob(p.p_loss_bad)) fail(what, "p_loss_bad must be in [0, 1]");
  if (std::isnan(p.mean_good_s) || p.mean_good_s <= 0.0) fail(what, "mean_good_s must be > 0");
  if (!std::isfinite(p.mean_bad_s) || p.mean_bad_s < 0.0)
    fail(what, "mean_bad_s must be finite and >= 0");
}

BurstLossProcess::BurstLossProcess(const BurstLossParams& p, double t0_s, std::mt19937_64& rng)
    : p_(p) {
  const bool bursts = p_.mean_bad_s > 0.0 && std::isfinite(p_.mean_good_s);
  if (!bursts) {
    bad_ = false;
    state_until_s_ = kInf;
    return;
  }
  const double pi_bad = p_.mean_bad_s / (p_.mean_good_s + p_.mean_bad_s);
  bad_ = u01_(rng) < pi_bad;
  // Exponential sojourns are memoryless: the residual time is again exponential.
  state_until_s_ = t0_s + draw_sojourn(bad_, rng);
}

double BurstLossProcess::draw_sojourn(bool bad, std::mt19937_64& rng) {
  const double mean = bad ? p_.mean_bad_s : p_.mean_good_s;
  std::exponential_distribution<double> e(1.0 / mean);
  return e(rng);
}

bool BurstLossProcess::lost(double t_s, std::mt19937_64& rng) {
  if (std::isfinite(t_s)) {
    while (t_s >= state_until_s_) {
      bad_ = !bad_;
      state_until_s_ += draw_sojourn(bad_, rng);
    }
  }
  const double p = bad_ ? p_.p_loss_bad : p_.p_loss_good;
  if (p <= 0.0) return false;
  if (p >= 1.0) return true;
  return u01_(rng) < p;
}

}  // namespace deckland::sensing
