// The oscillator-bank Kalman filter of the MPC-NE baseline (issue 5, "Must show": its
// oscillator KF recovering a known two-sine signal).
#include "deckland/baseline/oscillator_kf.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

#include "deckland/baseline/wave_spectrum.hpp"

namespace deckland::baseline {
namespace {

constexpr double kPi = std::numbers::pi;

/// y(t) = 0.1 + 0.8 sin(2 pi 0.15 t) + 0.3 cos(2 pi 0.32 t + 0.5)
double truth(double t) {
  return 0.1 + 0.8 * std::sin(2.0 * kPi * 0.15 * t) + 0.3 * std::cos(2.0 * kPi * 0.32 * t + 0.5);
}

ComponentSet set_of(std::initializer_list<WaveComponent> cs, double t_ref) {
  ComponentSet s;
  for (const WaveComponent& c : cs) s.components[static_cast<std::size_t>(s.size++)] = c;
  s.t_ref_s = t_ref;
  return s;
}

TEST(OscillatorKfParams, Validation) {
  EXPECT_NO_THROW(OscillatorKfParams{}.validate());
  OscillatorKfParams p;
  p.r = 0.0;
  EXPECT_THROW(OscillatorBankKf{p}, std::invalid_argument);
  p = OscillatorKfParams{};
  p.q = std::nan("");
  EXPECT_THROW(OscillatorBankKf{p}, std::invalid_argument);
}

// The pipeline on a known signal: the (windowed) FFT of 40 s of noisy samples finds the two
// frequencies, the filter (the original's roll settings: r = 0.05 at 35 Hz, q = 0.01) then
// tracks 40 s more. The oscillators'
// amplitudes, the offset and the 1 s forecast must match the noise-free signal.
TEST(OscillatorBankKf, RecoversKnownTwoSineSignal) {
  const double fs = 10.0, dt = 1.0 / fs, sigma = 0.05;
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, sigma);
  std::vector<double> buf;
  OscillatorBankKf kf;
  kf.start(0.0, truth(0.0) + noise(rng));
  buf.push_back(truth(0.0));
  int k = 1;
  for (; k < 400; ++k) {
    const double t = k * dt;
    const double y = truth(t) + noise(rng);
    ASSERT_TRUE(kf.predict_to(t));
    ASSERT_TRUE(kf.update(y));
    buf.push_back(y);
  }
  SpectrumAnalyzer an{windowed_spectrum_params()};
  ComponentSet set;
  ASSERT_TRUE(an.analyze(buf, 0.0, set));
  ASSERT_EQ(set.size, 2);
  ASSERT_TRUE(kf.reconfigure(set));
  ASSERT_EQ(kf.oscillators(), 2);
  EXPECT_NEAR(kf.omega(0), 2.0 * kPi * 0.15, 2.0 * kPi * 0.005);
  EXPECT_NEAR(kf.omega(1), 2.0 * kPi * 0.32, 2.0 * kPi * 0.005);

  double sq_err = 0.0, sq_sig = 0.0, sq_now = 0.0;
  int n_err = 0;
  for (; k < 800; ++k) {
    const double t = k * dt;
    ASSERT_TRUE(kf.predict_to(t));
    ASSERT_TRUE(kf.update(truth(t) + noise(rng)));
    if (k >= 600) {  // after 20 s of filtering
      double y1, v1, var1;
      kf.forecast(1.0, y1, v1, var1);
      sq_err += (y1 - truth(t + 1.0)) * (y1 - truth(t + 1.0));
      sq_now += (kf.output() - truth(t)) * (kf.output() - truth(t));
      sq_sig += (truth(t + 1.0) - 0.1) * (truth(t + 1.0) - 0.1);
      ++n_err;
      // The forecast rate matches the derivative of the forecast.
      double y2, v2, var2;
      kf.forecast(1.0 + 1e-5, y2, v2, var2);
      EXPECT_NEAR((y2 - y1) / 1e-5, v1, 1e-3);
      EXPECT_GT(var1, kf.output_variance());
    }
  }
  const double rms_forecast = std::sqrt(sq_err / n_err);
  const double rms_signal = std::sqrt(sq_sig / n_err);  // ~0.60
  EXPECT_LT(rms_forecast, 0.1 * rms_signal) << "1 s forecast RMS " << rms_forecast;
  EXPECT_LT(std::sqrt(sq_now / n_err), 0.1 * rms_signal);
  // Amplitudes of the two oscillators and the offset.
  const int i15 = std::abs(kf.omega(0) - 2.0 * kPi * 0.15) < 0.01 ? 0 : 1;
  EXPECT_NEAR(kf.amplitude(i15), 0.8, 0.08);
  EXPECT_NEAR(kf.amplitude(1 - i15), 0.3, 0.05);
  EXPECT_NEAR(kf.offset(), 0.1, 0.05);
}

// Started with the wrong amplitude and phase, the filter converges to the truth.
TEST(OscillatorBankKf, ConvergesFromWrongInitialPhase) {
  OscillatorBankKf kf;
  kf.start(0.0, 0.0);
  // Truth: 0.5 cos(2 pi 0.2 t + 1.0); initial guess: 0.25 cos(2 pi 0.2 t - 0.5).
  ASSERT_TRUE(kf.reconfigure(set_of({{0.2, 0.25, -0.5}}, 0.0)));
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.02);
  double max_late_err = 0.0;
  for (int k = 1; k <= 600; ++k) {
    const double t = 0.1 * k;
    const double y = 0.5 * std::cos(2.0 * kPi * 0.2 * t + 1.0);
    kf.predict_to(t);
    kf.update(y + noise(rng));
    if (k > 400) max_late_err = std::max(max_late_err, std::abs(kf.output() - y));
  }
  EXPECT_LT(max_late_err, 0.06);
  EXPECT_NEAR(kf.amplitude(0), 0.5, 0.03);
}

// Without measurements, the time update is the exact oscillator flow.
TEST(OscillatorBankKf, ExactTransition) {
  OscillatorBankKf kf;
  kf.start(0.0, 0.3);
  ASSERT_TRUE(kf.reconfigure(set_of({{0.17, 0.7, 0.4}, {0.41, 0.2, -2.0}}, -3.0)));
  auto model = [](double t) {
    return 0.3 + 0.7 * std::cos(2.0 * kPi * 0.17 * (t + 3.0) + 0.4) +
           0.2 * std::cos(2.0 * kPi * 0.41 * (t + 3.0) - 2.0);
  };
  EXPECT_NEAR(kf.output(), model(0.0), 1e-12);
  double y, v, var;
  kf.forecast(2.345, y, v, var);
  EXPECT_NEAR(y, model(2.345), 1e-12);
  ASSERT_TRUE(kf.predict_to(1.0));
  ASSERT_TRUE(kf.predict_to(2.345));
  EXPECT_NEAR(kf.output(), model(2.345), 1e-12);
  EXPECT_NEAR(kf.output_rate(), (model(2.345 + 1e-6) - model(2.345 - 1e-6)) / 2e-6, 1e-6);
  // The covariance grows by q per nominal step on each of the 5 states.
  EXPECT_GT(kf.output_variance(), 0.0);
  EXPECT_FALSE(kf.predict_to(1.0));  // backwards
  EXPECT_FALSE(kf.predict_to(std::nan("")));
  EXPECT_NEAR(kf.time(), 2.345, 1e-15);
}

// Reconfiguration keeps matching oscillators (and the offset) and initialises new ones.
TEST(OscillatorBankKf, ReconfigureCarriesMatchingOscillators) {
  OscillatorBankKf kf;
  kf.start(0.0, 1.0);
  ASSERT_TRUE(kf.reconfigure(set_of({{0.20, 0.5, 0.0}, {0.30, 0.1, 0.0}}, 0.0)));
  kf.predict_to(1.0);
  kf.update(0.7);
  const double s20 = kf.state()(1), v20 = kf.state()(2), p20 = kf.covariance()(1, 1);
  const double offset = kf.offset();
  // New set: 0.2004 Hz matches 0.20 (within the original's 1 mHz), 0.5 Hz is new, 0.30 Hz is
  // dropped.
  ASSERT_TRUE(kf.reconfigure(set_of({{0.5, 0.2, 0.3}, {0.2004, 0.6, 2.0}}, 0.0)));
  ASSERT_EQ(kf.oscillators(), 2);
  EXPECT_NEAR(kf.offset(), offset, 1e-15);
  EXPECT_NEAR(kf.omega(1), 2.0 * kPi * 0.2004, 1e-12);
  EXPECT_DOUBLE_EQ(kf.state()(3), s20);
  EXPECT_DOUBLE_EQ(kf.state()(4), v20);
  EXPECT_DOUBLE_EQ(kf.covariance()(3, 3), p20);
  // The new 0.5 Hz oscillator starts from the component at the filter time (t = 1).
  const double theta = 2.0 * kPi * 0.5 * 1.0 + 0.3;
  EXPECT_NEAR(kf.state()(1), 0.2 * std::cos(theta), 1e-12);
  EXPECT_NEAR(kf.state()(2), -0.2 * 2.0 * kPi * 0.5 * std::sin(theta), 1e-12);
  EXPECT_DOUBLE_EQ(kf.covariance()(1, 3), 0.0);
  EXPECT_DOUBLE_EQ(kf.covariance()(1, 1), kf.params().p0_oscillator);  // the original's 1.0
  // 0.21 Hz is another oscillator for the original (its trunc(1000 f) differs).
  ASSERT_TRUE(kf.reconfigure(set_of({{0.21, 0.6, 2.0}}, 0.0)));
  EXPECT_DOUBLE_EQ(kf.covariance()(1, 1), kf.params().p0_oscillator);
  // An empty set leaves an offset-only filter.
  ASSERT_TRUE(kf.reconfigure(ComponentSet{}));
  EXPECT_EQ(kf.oscillators(), 0);
  EXPECT_NEAR(kf.output(), offset, 1e-15);
}

TEST(OscillatorBankKf, NanInputsAreRejected) {
  OscillatorBankKf kf;
  EXPECT_FALSE(kf.update(1.0));  // not started
  kf.start(std::nan(""), 1.0);
  EXPECT_FALSE(kf.started());
  kf.start(0.0, 1.0);
  ASSERT_TRUE(kf.started());
  EXPECT_FALSE(kf.update(std::nan("")));
  EXPECT_NEAR(kf.output(), 1.0, 1e-15);
  ComponentSet bad = set_of({{0.2, std::nan(""), 0.0}}, 0.0);
  EXPECT_FALSE(kf.reconfigure(bad));
  EXPECT_EQ(kf.oscillators(), 0);
  ComponentSet zero_f = set_of({{0.0, 1.0, 0.0}}, 0.0);
  EXPECT_FALSE(kf.reconfigure(zero_f));
}

}  // namespace
}  // namespace deckland::baseline
