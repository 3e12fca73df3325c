// FFT component selection of the MPC-NE baseline: known multi-sines with noise, the threshold
// and the 20-component cap; the original's settings (raw bins, no window, no zero padding;
// issue 14) and our earlier windowed ones (issue 5).
#include "deckland/baseline/wave_spectrum.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

namespace deckland::baseline {
namespace {

constexpr double kPi = std::numbers::pi;

struct Sine {
  double f, a, phase;
};

std::vector<double> make_signal(const std::vector<Sine>& sines, int n, double fs, double t0,
                                double offset, double noise_sigma, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_sigma);
  std::vector<double> x(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double t = t0 + i / fs;
    double v = offset;
    for (const Sine& s : sines) v += s.a * std::cos(2.0 * kPi * s.f * t + s.phase);
    x[static_cast<std::size_t>(i)] = v + (noise_sigma > 0.0 ? noise(rng) : 0.0);
  }
  return x;
}

double wrap(double a) {
  return std::remainder(a, 2.0 * kPi);
}

TEST(SpectrumParams, BufferFollowsResolution) {
  SpectrumParams p;
  EXPECT_EQ(p.buffer_samples(), 1000);  // 10 Hz / 0.01 Hz: 100 s
  p.sample_rate_hz = 20.0;
  EXPECT_EQ(p.buffer_samples(), 2000);
  EXPECT_NO_THROW(SpectrumParams{}.validate());
  SpectrumParams bad;
  bad.threshold = 1.5;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  bad = SpectrumParams{};
  bad.max_components = 21;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  bad = SpectrumParams{};
  bad.max_frequency_hz = 6.0;  // above Nyquist
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  bad = SpectrumParams{};
  bad.resolution_hz = 0.0;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

// Two on-grid sines plus an offset and noise over the full 100 s buffer: exactly the two
// components, with their frequencies, amplitudes and phases.
TEST(SpectrumAnalyzer, RecoversTwoSinesWithNoise) {
  SpectrumAnalyzer an{SpectrumParams{}};
  const double t0 = 12.3;
  const std::vector<Sine> sines{{0.15, 0.8, 0.3}, {0.32, 0.3, -1.0}};
  const auto x = make_signal(sines, 1000, 10.0, t0, 0.25, 0.05, 1);
  ComponentSet set;
  ASSERT_TRUE(an.analyze(x, t0, set));
  ASSERT_EQ(set.size, 2);
  EXPECT_NEAR(set.t_ref_s, t0, 1e-12);
  EXPECT_NEAR(set.mean, 0.25, 0.01);
  for (int i = 0; i < 2; ++i) {
    const WaveComponent& c = set.components[static_cast<std::size_t>(i)];
    EXPECT_NEAR(c.frequency_hz, sines[static_cast<std::size_t>(i)].f, 1e-9);
    EXPECT_NEAR(c.amplitude, sines[static_cast<std::size_t>(i)].a, 0.02);
    // The phase is referenced to the oldest sample t0.
    const double expected = sines[static_cast<std::size_t>(i)].phase +
                            2.0 * kPi * sines[static_cast<std::size_t>(i)].f * t0;
    EXPECT_NEAR(wrap(c.phase_rad - expected), 0.0, 0.03);
  }
  EXPECT_GT(set.components[0].amplitude, set.components[1].amplitude);  // strongest first
}

// Off-grid frequencies land on the nearest 0.01 Hz bin (windowed, local maxima).
TEST(SpectrumAnalyzer, OffGridFrequencyWithinHalfABin) {
  SpectrumAnalyzer an{windowed_spectrum_params()};
  const auto x =
      make_signal({{0.1234, 0.5, 0.0}, {0.2777, 0.2, 1.0}}, 1000, 10.0, 0.0, 0.0, 0.0, 2);
  ComponentSet set;
  ASSERT_TRUE(an.analyze(x, 0.0, set));
  ASSERT_EQ(set.size, 2);
  EXPECT_NEAR(set.components[0].frequency_hz, 0.1234, 0.005 + 1e-9);
  EXPECT_NEAR(set.components[1].frequency_hz, 0.2777, 0.005 + 1e-9);
  // Hann scalloping loses at most 15 % at half a bin of the 100 s window.
  EXPECT_NEAR(set.components[0].amplitude, 0.5, 0.5 * 0.16);
}

// The 5 % threshold is relative to the largest component: 1.0, 0.2, 0.07 pass, 0.03 fails.
TEST(SpectrumAnalyzer, AmplitudeThreshold) {
  const std::vector<Sine> sines{
      {0.10, 1.0, 0.0}, {0.20, 0.2, 0.5}, {0.35, 0.07, 1.0}, {0.50, 0.03, 2.0}};
  const auto x = make_signal(sines, 1000, 10.0, 0.0, 0.0, 0.01, 3);
  auto count = [&](double threshold) {
    SpectrumParams p;
    p.threshold = threshold;
    SpectrumAnalyzer an{p};
    ComponentSet set;
    EXPECT_TRUE(an.analyze(x, 0.0, set));
    return set;
  };
  const ComponentSet five = count(0.05);
  ASSERT_EQ(five.size, 3);
  EXPECT_NEAR(five.components[0].frequency_hz, 0.10, 1e-9);
  EXPECT_NEAR(five.components[1].frequency_hz, 0.20, 1e-9);
  EXPECT_NEAR(five.components[2].frequency_hz, 0.35, 1e-9);
  const ComponentSet two = count(0.02);
  ASSERT_EQ(two.size, 4);
  EXPECT_NEAR(two.components[3].frequency_hz, 0.50, 1e-9);
  EXPECT_NEAR(two.components[3].amplitude, 0.03, 0.005);
  EXPECT_EQ(count(0.25).size, 1);
}

// 24 well-separated on-grid components, all above the threshold: the cap keeps the 20
// strongest.
TEST(SpectrumAnalyzer, AtMostTwentyStrongest) {
  std::vector<Sine> sines;
  for (int i = 0; i < 24; ++i) {
    // Amplitudes fall with i but the frequencies are shuffled (i * 7 mod 24 slots, 0.04 Hz
    // apart: two Hann main-lobe half-widths of the 100 s window).
    const int slot = (i * 7) % 24;
    sines.push_back({0.04 + 0.04 * slot, 1.0 - 0.03 * i, 0.37 * i});
  }
  const auto x = make_signal(sines, 1000, 10.0, 0.0, 0.0, 0.005, 4);
  SpectrumAnalyzer an{SpectrumParams{}};
  ComponentSet set;
  ASSERT_TRUE(an.analyze(x, 0.0, set));
  ASSERT_EQ(set.size, kMaxWaveComponents);
  for (int i = 0; i < kMaxWaveComponents; ++i) {
    // Component i of the result is the i-th strongest input (the 0.03 amplitude steps are
    // well above the leakage between neighbours 0.036 Hz apart).
    const Sine& s = sines[static_cast<std::size_t>(i)];
    EXPECT_NEAR(set.components[static_cast<std::size_t>(i)].frequency_hz, s.f, 0.005 + 1e-9) << i;
    EXPECT_NEAR(set.components[static_cast<std::size_t>(i)].amplitude, s.a, 0.03) << i;
  }
  // A smaller cap keeps the strongest few.
  SpectrumParams p;
  p.max_components = 3;
  SpectrumAnalyzer an3{p};
  ASSERT_TRUE(an3.analyze(x, 0.0, set));
  ASSERT_EQ(set.size, 3);
  EXPECT_NEAR(set.components[2].frequency_hz, sines[2].f, 0.005 + 1e-9);
}

// While the buffer fills (30 s of 100 s), the zero-padded DFT keeps the 0.01 Hz bins and the
// amplitude normalisation uses the samples present.
TEST(SpectrumAnalyzer, PartialBufferIsZeroPadded) {
  SpectrumAnalyzer an{windowed_spectrum_params()};
  const auto x = make_signal({{0.2, 0.5, 0.4}}, 300, 10.0, 5.0, 1.0, 0.01, 5);
  ComponentSet set;
  ASSERT_TRUE(an.analyze(x, 5.0, set));
  ASSERT_GE(set.size, 1);
  EXPECT_NEAR(set.components[0].frequency_hz, 0.2, 1e-9);
  EXPECT_NEAR(set.components[0].amplitude, 0.5, 0.02);
  EXPECT_EQ(static_cast<int>(an.amplitude_spectrum().size()), 100 - 3 + 1);  // bins 3..100
}

// Components outside the band are ignored (a 2 Hz vibration, a 60 s drift).
TEST(SpectrumAnalyzer, BandLimits) {
  SpectrumAnalyzer an{windowed_spectrum_params()};
  const auto x = make_signal({{0.25, 0.3, 0.0}, {2.0, 1.0, 0.0}, {0.0166, 2.0, 0.0}}, 1000, 10.0,
                             0.0, 0.0, 0.0, 6);
  ComponentSet set;
  ASSERT_TRUE(an.analyze(x, 0.0, set));
  for (int i = 0; i < set.size; ++i) {
    EXPECT_GT(set.components[static_cast<std::size_t>(i)].frequency_hz, 0.03);
    EXPECT_LT(set.components[static_cast<std::size_t>(i)].frequency_hz, 1.0);
  }
  ASSERT_GE(set.size, 1);
  EXPECT_NEAR(set.components[0].frequency_hz, 0.25, 1e-9);
}

// The original's settings (issue 14): the DFT is as long as the buffer, so its bins are
// f_s / m apart while it fills; the bins run from 1 to m / 2 - 1.
TEST(SpectrumAnalyzer, OriginalPartialBufferIsNotZeroPadded) {
  SpectrumAnalyzer an{SpectrumParams{}};
  const auto x = make_signal({{0.2, 0.5, 0.4}}, 300, 10.0, 5.0, 1.0, 0.01, 5);
  ComponentSet set;
  ASSERT_TRUE(an.analyze(x, 5.0, set));
  ASSERT_GE(set.size, 1);
  EXPECT_NEAR(set.components[0].frequency_hz, 0.2, 1e-9);  // bin 6 of 1 / 30 s
  EXPECT_NEAR(set.components[0].amplitude, 0.5, 0.02);
  EXPECT_EQ(static_cast<int>(an.amplitude_spectrum().size()), 149);  // bins 1..149
  EXPECT_NEAR(an.bin_frequency_hz(0), 1.0 / 30.0, 1e-12);
  // The offset stays in the skipped DC bin: no component near 0 Hz.
  for (int i = 0; i < set.size; ++i) {
    EXPECT_GT(set.components[static_cast<std::size_t>(i)].frequency_hz, 0.03);
  }
}

// The original sorts raw bins: an off-grid sine's leakage neighbours (rectangular window)
// take several of the 20 slots, all near the sine, each above 2 % of the peak.
TEST(SpectrumAnalyzer, OriginalRawBinsKeepLeakageNeighbours) {
  const auto x = make_signal({{0.1234, 0.5, 0.0}}, 1000, 10.0, 0.0, 0.0, 0.0, 2);
  SpectrumAnalyzer raw{SpectrumParams{}};
  ComponentSet set;
  ASSERT_TRUE(raw.analyze(x, 0.0, set));
  EXPECT_GT(set.size, 3);
  for (int i = 0; i < set.size; ++i) {
    const WaveComponent& c = set.components[static_cast<std::size_t>(i)];
    EXPECT_GT(c.amplitude, 0.02 * set.components[0].amplitude) << i;
    if (i < 4) {
      EXPECT_NEAR(c.frequency_hz, 0.1234, 0.025) << i;
    }
  }
  SpectrumAnalyzer maxima{windowed_spectrum_params()};
  ASSERT_TRUE(maxima.analyze(x, 0.0, set));
  EXPECT_EQ(set.size, 1);  // one local maximum
}

TEST(SpectrumAnalyzer, InvalidInputGivesNoComponents) {
  SpectrumAnalyzer an{SpectrumParams{}};
  ComponentSet set;
  set.size = 5;
  std::vector<double> x = make_signal({{0.2, 0.5, 0.0}}, 200, 10.0, 0.0, 0.0, 0.0, 7);
  x[50] = std::nan("");
  EXPECT_FALSE(an.analyze(x, 0.0, set));
  EXPECT_EQ(set.size, 0);
  std::vector<double> tiny(5, 1.0);
  EXPECT_FALSE(an.analyze(tiny, 0.0, set));
  std::vector<double> too_long(1001, 0.0);
  EXPECT_FALSE(an.analyze(too_long, 0.0, set));
  EXPECT_FALSE(
      an.analyze(make_signal({{0.2, 0.5, 0.0}}, 200, 10.0, 0.0, 0.0, 0.0, 7), std::nan(""), set));
  // A constant signal: valid, no components.
  std::vector<double> flat(500, 3.0);
  EXPECT_TRUE(an.analyze(flat, 0.0, set));
  EXPECT_EQ(set.size, 0);
  EXPECT_NEAR(set.mean, 3.0, 1e-12);
}

}  // namespace
}  // namespace deckland::baseline
