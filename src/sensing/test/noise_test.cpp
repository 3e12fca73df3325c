#include "deckland/sensing/noise.hpp"

#include "deckland/sensing/measurements.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <stdexcept>
#include <vector>

#include "stats.hpp"

namespace deckland::sensing {
namespace {

using test::moments;

TEST(SampleClock, FiresAtTheRateAndSkipsRatherThanBunches) {
  SampleClock c(10.0, 0.0);
  int n = 0;
  for (int k = 0; k < 1000; ++k) n += c.due(k * 0.01) ? 1 : 0;  // 10 s at 100 Hz
  EXPECT_EQ(n, 100);
  SampleClock coarse(10.0, 0.0);
  n = 0;
  for (int k = 0; k < 20; ++k) n += coarse.due(k * 0.5) ? 1 : 0;  // caller slower than sensor
  EXPECT_EQ(n, 20);                                               // one per call, never several
  EXPECT_FALSE(coarse.due(kNaN));
  EXPECT_THROW({ SampleClock c0(0.0); }, std::invalid_argument);
  EXPECT_THROW({ SampleClock cn(kNaN); }, std::invalid_argument);
}

TEST(SampleClock, IsDueTellsWithoutTakingTheSample) {
  SampleClock c(50.0, 0.0);
  int n = 0;
  for (int k = 0; k < 300; ++k) {
    const double t = k * 0.01;
    const bool asked = c.is_due(t);
    EXPECT_EQ(asked, c.is_due(t));  // asking again changes nothing
    EXPECT_EQ(asked, c.due(t)) << "t = " << t;
    n += asked ? 1 : 0;
  }
  EXPECT_EQ(n, 150);  // 3 s at 50 Hz
  EXPECT_FALSE(c.is_due(kNaN));
}

TEST(GaussMarkov, RandomWalkVarianceGrowsLinearlyWithTime) {
  const double q = 0.2;  // density [unit/sqrt(s)]
  const BiasParams p = BiasParams::random_walk(0.0, q);
  const int kRuns = 4000;
  std::mt19937_64 rng(7);
  std::vector<double> at10, at40;
  for (int r = 0; r < kRuns; ++r) {
    GaussMarkov b(p, rng);
    for (int k = 0; k < 400; ++k) {
      b.propagate(0.1, rng);
      if (k == 99) at10.push_back(b.value());
    }
    at40.push_back(b.value());
  }
  const auto m10 = moments(at10), m40 = moments(at40);
  EXPECT_NEAR(m10.var, q * q * 10.0, test::var_tol(kRuns) * q * q * 10.0);
  EXPECT_NEAR(m40.var, q * q * 40.0, test::var_tol(kRuns) * q * q * 40.0);
  EXPECT_NEAR(m40.var / m10.var, 4.0, 4.0 * 2.0 * test::var_tol(kRuns));
  EXPECT_NEAR(m40.mean, 0.0, 5.0 * std::sqrt(q * q * 40.0 / kRuns));
}

TEST(GaussMarkov, StationaryVarianceAndCorrelationTime) {
  const double sigma = 2.0, tau = 5.0;
  const BiasParams p = BiasParams::gauss_markov(sigma, tau);
  EXPECT_NEAR(p.steady_state_sigma(), sigma, 1e-12);
  const int kRuns = 4000;
  std::mt19937_64 rng(11);
  std::vector<double> x0, x_tau, prod;
  for (int r = 0; r < kRuns; ++r) {
    GaussMarkov b(p, rng);  // starts stationary
    const double a = b.value();
    for (int k = 0; k < 50; ++k) b.propagate(0.1, rng);  // 5 s = tau
    x0.push_back(a);
    x_tau.push_back(b.value());
    prod.push_back(a * b.value());
  }
  EXPECT_NEAR(moments(x0).var, sigma * sigma, test::var_tol(kRuns) * sigma * sigma);
  EXPECT_NEAR(moments(x_tau).var, sigma * sigma, test::var_tol(kRuns) * sigma * sigma);
  // E[b(0) b(tau)] = sigma^2 e^-1.
  EXPECT_NEAR(moments(prod).mean / (sigma * sigma), std::exp(-1.0), 0.08);
}

TEST(SmoothGaussMarkov, StationaryMomentsAndCorrelationMatchTheSecondOrderProcess) {
  const double sigma = 0.15, tau = 30.0, w0 = 2.0 / tau;
  const BiasParams p = BiasParams::gauss_markov(sigma, tau);
  const int kRuns = 4000;
  std::mt19937_64 rng(17);
  std::vector<double> x0, rate0, x_tau, rate_tau, prod;
  for (int r = 0; r < kRuns; ++r) {
    SmoothGaussMarkov b(p, rng);  // starts stationary
    x0.push_back(b.value());
    rate0.push_back(b.rate());
    const double a = b.value();
    // 3 s at 100 Hz, then 27 s in one step: the exact discretisation does not care.
    for (int k = 0; k < 300; ++k) b.propagate(0.01, rng);
    b.propagate(27.0, rng);
    x_tau.push_back(b.value());
    rate_tau.push_back(b.rate());
    prod.push_back(a * b.value());
  }
  const double tol = test::var_tol(kRuns);
  EXPECT_NEAR(moments(x0).var, sigma * sigma, tol * sigma * sigma);
  EXPECT_NEAR(moments(x_tau).var, sigma * sigma, tol * sigma * sigma);
  EXPECT_NEAR(moments(rate0).var, w0 * w0 * sigma * sigma, tol * w0 * w0 * sigma * sigma);
  EXPECT_NEAR(moments(rate_tau).var, w0 * w0 * sigma * sigma, tol * w0 * w0 * sigma * sigma);
  // E[b(0) b(tau)] = sigma^2 (1 + w0 tau) e^(-w0 tau) = 3 e^-2 sigma^2.
  EXPECT_NEAR(moments(prod).mean / (sigma * sigma), 3.0 * std::exp(-2.0), 0.06);
}

TEST(SmoothGaussMarkov, IsSmoothWhereTheFirstOrderProcessIsARandomWalk) {
  // Same sigma and tau; increments over 10 ms (the UAV odometry's 100 Hz).
  const double sigma = 0.15, tau = 30.0, h = 0.01;
  const BiasParams p = BiasParams::gauss_markov(sigma, tau);
  std::mt19937_64 rng(5);
  GaussMarkov first(p, rng);
  SmoothGaussMarkov second(p, rng);
  double s1 = 0.0, s2 = 0.0, s_rate = 0.0;
  const int n = 100000;
  for (int k = 0; k < n; ++k) {
    const double a1 = first.value(), a2 = second.value(), r2 = second.rate();
    first.propagate(h, rng);
    second.propagate(h, rng);
    s1 += (first.value() - a1) * (first.value() - a1);
    s2 += (second.value() - a2) * (second.value() - a2);
    const double e = second.value() - a2 - r2 * h;  // the increment is the rate times h
    s_rate += e * e;
  }
  const double rms1 = std::sqrt(s1 / n), rms2 = std::sqrt(s2 / n);
  std::printf(
      "10 ms increments: first order %.2e, second order %.2e (rate-predicted residual %.2e)\n",
      rms1, rms2, std::sqrt(s_rate / n));
  EXPECT_NEAR(rms1, sigma * std::sqrt(2.0 * h / tau), 0.05 * rms1);
  EXPECT_NEAR(rms2, (2.0 / tau) * sigma * h, 0.1 * rms2);
  EXPECT_LT(rms2, 0.05 * rms1);
  EXPECT_LT(std::sqrt(s_rate / n), 0.1 * rms2);
}

TEST(SmoothGaussMarkov, NeedsAFiniteCorrelationTime) {
  std::mt19937_64 rng(1);
  EXPECT_THROW({ SmoothGaussMarkov b(BiasParams::random_walk(0.1, 0.1), rng); },
               std::invalid_argument);
  SmoothGaussMarkov none(BiasParams::none(), rng);
  none.propagate(1.0, rng);
  EXPECT_EQ(none.value(), 0.0);
}

TEST(Latency, ShiftedGammaHasTheConfiguredMomentsAndBound) {
  const LatencyParams p{0.005, 0.030, 0.020};
  std::mt19937_64 rng(3);
  std::vector<double> d;
  for (int i = 0; i < 40000; ++i) d.push_back(sample_latency(p, rng));
  const auto m = moments(d);
  for (double v : d) ASSERT_GE(v, p.min_s);
  EXPECT_NEAR(m.mean, p.mean_s, 5.0 * p.std_s / std::sqrt(40000.0));
  EXPECT_NEAR(m.std(), p.std_s, 0.05 * p.std_s);
  EXPECT_DOUBLE_EQ(sample_latency(LatencyParams{0.0, 0.04, 0.0}, rng), 0.04);
  EXPECT_THROW(validate(LatencyParams{0.05, 0.04, 0.0}, "x"), std::invalid_argument);
  EXPECT_THROW(validate(LatencyParams{0.05, 0.05, 0.01}, "x"), std::invalid_argument);
}

TEST(BurstLoss, LossFractionAndBurstLengthMatchTheParameters) {
  const BurstLossParams p{0.02, 0.9, 30.0, 1.0};
  EXPECT_NEAR(p.expected_loss_fraction(), (30.0 * 0.02 + 1.0 * 0.9) / 31.0, 1e-12);
  std::mt19937_64 rng(5);
  BurstLossProcess proc(p, 0.0, rng);
  const double dt = 0.02;
  const int n = 1000000;  // 20000 s
  int lost = 0, bursts = 0, bad_samples = 0;
  bool prev_bad = proc.in_burst();
  for (int k = 0; k < n; ++k) {
    lost += proc.lost(k * dt, rng) ? 1 : 0;
    if (proc.in_burst()) ++bad_samples;
    if (proc.in_burst() && !prev_bad) ++bursts;
    prev_bad = proc.in_burst();
  }
  EXPECT_NEAR(static_cast<double>(lost) / n, p.expected_loss_fraction(), 0.006);
  ASSERT_GT(bursts, 300);
  EXPECT_NEAR(bad_samples * dt / bursts, p.mean_bad_s, 0.15 * p.mean_bad_s);
  // Without bursts it is Bernoulli.
  BurstLossProcess iid(BurstLossParams{0.1, 1.0, kInf, 0.0}, 0.0, rng);
  lost = 0;
  for (int k = 0; k < 100000; ++k) lost += iid.lost(k * dt, rng) ? 1 : 0;
  EXPECT_NEAR(lost / 1e5, 0.1, 5.0 * std::sqrt(0.1 * 0.9 / 1e5));
  EXPECT_THROW(validate(BurstLossParams{1.5, 1.0, 1.0, 1.0}, "x"), std::invalid_argument);
}

}  // namespace
}  // namespace deckland::sensing
