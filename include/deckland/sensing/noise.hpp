#pragma once
/// @file
/// Building blocks shared by the sensor models: sample clocks, first- and second-order
/// Gauss-Markov / random-walk biases, latency distributions and a two-state (Gilbert-Elliott)
/// burst-loss process. All are deterministic given the caller's std::mt19937_64 and allocate
/// nothing.

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

namespace deckland::sensing {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// Produces sample instants t_k = t0 + k / rate. `due(t)` is true at the first call with
/// t >= the next instant; instants skipped by a coarse caller are dropped, never bunched.
class SampleClock {
 public:
  /// @throws std::invalid_argument if rate_hz is not finite and > 0.
  explicit SampleClock(double rate_hz, double t0_s = 0.0);
  bool due(double t_s);  ///< NaN/Inf t is never due.
  /// Whether due(t_s) would be true now, without taking the sample.
  bool is_due(double t_s) const;
  double period_s() const { return period_s_; }
  double next_s() const { return next_s_; }

 private:
  double period_s_;
  double t0_s_;
  double next_s_;
  double index_ = 0.0;  ///< index of next_s_
};

/// First-order Gauss-Markov bias b:  db/dt = -b / tau + w,  E[w w] = q delta(t),  q = density^2.
/// With tau = infinity it is a pure random walk, Var[b(t) - b(0)] = q t.
/// Steady-state std (finite tau) = density * sqrt(tau / 2).
struct BiasParams {
  double initial_sigma = 0.0;  ///< std of b(0) (turn-on bias) [unit]
  double density = 0.0;        ///< driving-noise density [unit / sqrt(s)]
  double tau_s = kInf;         ///< correlation time; infinity = random walk [s]

  /// A stationary Gauss-Markov process with steady-state std sigma_ss and correlation time tau.
  static BiasParams gauss_markov(double sigma_ss, double tau_s);
  /// A random walk starting from N(0, initial_sigma^2).
  static BiasParams random_walk(double initial_sigma, double density);
  static BiasParams none() { return {}; }
  double steady_state_sigma() const;  ///< infinity for a random walk with density > 0
};

/// Checks a BiasParams; `what` names it in the exception message.
void validate(const BiasParams& p, const char* what);

/// A scalar bias following BiasParams, propagated with the exact discretisation.
class GaussMarkov {
 public:
  GaussMarkov() = default;
  GaussMarkov(const BiasParams& p, std::mt19937_64& rng);
  /// Advances by dt >= 0 (no-op for dt <= 0 or non-finite).
  void propagate(double dt_s, std::mt19937_64& rng);
  double value() const { return value_; }

 private:
  BiasParams p_{};
  double value_ = 0.0;
  std::normal_distribution<double> n01_{0.0, 1.0};
};

/// Second-order (critically damped) Gauss-Markov drift b:
///   b'' = -2 w0 b' - w0^2 b + w,   E[w w] = q delta(t),   w0 = 2 / tau,   q = 4 w0^3 sigma^2,
/// the smooth counterpart of GaussMarkov with the same steady-state std sigma and the same
/// integral correlation time tau: its autocorrelation is sigma^2 (1 + w0 |t|) e^(-w0 |t|).
/// Unlike the first-order process, whose path is a random walk at short lags (increments of
/// std sigma sqrt(2 h / tau) over h), it is differentiable: the rate b' has std w0 sigma, an
/// increment over h is about b' h, and the spectrum falls as f^-4 above w0 / (2 pi) instead
/// of f^-2 (Maybeck, Stochastic Models, Estimation and Control, vol. 1, 1979, §4.11; Gelb,
/// Applied Optimal Estimation, 1974, Table 3.8-1: "second-order Markov"). It models the
/// drift of an estimator's output that integrates its own rate (an INS-aided position or
/// attitude), whose error cannot jump.
/// Propagated with the exact discretisation; the transition and the noise factor are
/// recomputed only when dt changes. A driven drift needs a finite tau (a random walk has no
/// stationary second-order form); tau = infinity with density 0 is a constant bias.
class SmoothGaussMarkov {
 public:
  SmoothGaussMarkov() = default;
  /// b(0) ~ N(0, initial_sigma^2) and b'(0) ~ N(0, (w0 initial_sigma)^2), stationary when
  /// initial_sigma is the steady-state sigma (BiasParams::gauss_markov).
  SmoothGaussMarkov(const BiasParams& p, std::mt19937_64& rng);
  /// Advances by dt >= 0 (no-op for dt <= 0 or non-finite).
  void propagate(double dt_s, std::mt19937_64& rng);
  double value() const { return value_; }
  double rate() const { return rate_; }  ///< b' [unit/s]
  /// w0 = 2 / tau [1/s] (0 for tau = infinity: a constant bias).
  static double natural_frequency(const BiasParams& p) {
    return std::isfinite(p.tau_s) ? 2.0 / p.tau_s : 0.0;
  }
  /// Stationary std of the rate b', w0 sigma [unit/s].
  static double rate_std(const BiasParams& p) {
    return std::isfinite(p.tau_s) ? natural_frequency(p) * p.steady_state_sigma() : 0.0;
  }

 private:
  void discretise(double dt_s);

  double w0_ = 0.0;  ///< [1/s]
  double q_ = 0.0;   ///< driving-noise PSD of b'' [unit^2/s^3]
  double value_ = 0.0, rate_ = 0.0;
  double dt_cached_ = -1.0;
  double phi_[2][2]{{1.0, 0.0}, {0.0, 1.0}};  ///< transition over dt_cached_
  double l11_ = 0.0, l21_ = 0.0, l22_ = 0.0;  ///< Cholesky factor of the discrete noise
  std::normal_distribution<double> n01_{0.0, 1.0};
};

/// A drift of either order with the same sigma and tau: 1 = GaussMarkov (rate() is 0, its
/// path has none), 2 = SmoothGaussMarkov.
class Drift {
 public:
  Drift() = default;
  /// @throws std::invalid_argument for an order other than 1 or 2 (or what the process throws).
  Drift(const BiasParams& p, int order, std::mt19937_64& rng);
  void propagate(double dt_s, std::mt19937_64& rng);
  double value() const { return order_ == 2 ? second_.value() : first_.value(); }
  double rate() const { return order_ == 2 ? second_.rate() : 0.0; }

 private:
  int order_ = 1;
  GaussMarkov first_;
  SmoothGaussMarkov second_;
};

/// Latency d = min + G with G ~ Gamma(k, theta), mean = mean_s, std = std_s (a shifted Gamma,
/// the usual fit of 802.11 / processing delays: deterministic part + Gamma-distributed part,
/// e.g. "Packet delay in UAV wireless networks under non-saturated traffic and channel fading",
/// which fits delay as deterministic + Gamma). std_s = 0 gives a constant latency = mean_s.
struct LatencyParams {
  double min_s = 0.0;   ///< lower bound [s]
  double mean_s = 0.0;  ///< mean [s], >= min_s
  double std_s = 0.0;   ///< standard deviation [s]; must be 0 if mean_s == min_s
};
void validate(const LatencyParams& p, const char* what);
double sample_latency(const LatencyParams& p, std::mt19937_64& rng);

/// Two-state (Gilbert-Elliott) loss in continuous time: the channel alternates between a good
/// and a bad state with exponentially distributed sojourns (means mean_good_s, mean_bad_s); a
/// sample is lost with p_loss_good or p_loss_bad in the respective state. The two-state Markov
/// model is the standard model of bursty wireless/UAV packet loss (Zhou et al., "Modeling of
/// packet dropout for UAV wireless communications", ICNC 2012; Carvalho et al., IEEE TCE 2005,
/// for 802.11g). mean_bad_s = 0 disables bursts.
struct BurstLossParams {
  double p_loss_good = 0.0;   ///< random loss probability in the good state
  double p_loss_bad = 1.0;    ///< loss probability inside a burst
  double mean_good_s = kInf;  ///< mean time between bursts [s]
  double mean_bad_s = 0.0;    ///< mean burst duration [s]; 0 = no bursts

  /// Long-run fraction of samples lost (for samples taken independently of the state).
  double expected_loss_fraction() const;
};
void validate(const BurstLossParams& p, const char* what);

class BurstLossProcess {
 public:
  BurstLossProcess() = default;
  /// The state at t0 is drawn from the stationary distribution.
  BurstLossProcess(const BurstLossParams& p, double t0_s, std::mt19937_64& rng);
  /// Advances the channel to t (monotone; earlier t is treated as "now") and draws a loss.
  bool lost(double t_s, std::mt19937_64& rng);
  bool in_burst() const { return bad_; }

 private:
  double draw_sojourn(bool bad, std::mt19937_64& rng);
  BurstLossParams p_{};
  bool bad_ = false;
  double state_until_s_ = kInf;
  std::uniform_real_distribution<double> u01_{0.0, 1.0};
};

/// True if every coefficient of an Eigen object is finite.
template <class Derived>
bool all_finite(const Derived& m) {
  return m.allFinite();
}

}  // namespace deckland::sensing
