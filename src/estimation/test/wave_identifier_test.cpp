#include "deckland/estimation/wave_frequency_identifier.hpp"
#include "deckland/estimation/wave_identification_job.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

namespace deckland::estimation {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Sine {
  double a_roll, a_pitch, a_accel, omega, phase;
};

// Feeds roll/pitch/accel multi-sines with white noise at `rate` Hz over [0, t_end],
// dropping a fraction of the samples and jittering the time stamps.
void feed(WaveFrequencyIdentifier& id, const std::vector<Sine>& s, double t_end, double rate,
          double noise_std, double drop, double jitter_s, std::uint64_t seed,
          bool accel_only = false) {
  std::mt19937_64 g(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k * (1.0 / rate) <= t_end; ++k) {
    if (u(g) < drop) continue;
    const double t = k / rate + jitter_s * (u(g) - 0.5);
    double r = noise_std * n(g), p = noise_std * n(g), a = 9.81 + 10 * noise_std * n(g);
    for (const Sine& c : s) {
      r += c.a_roll * std::cos(c.omega * t + c.phase);
      p += c.a_pitch * std::cos(c.omega * t + 0.7 * c.phase + 0.4);
      a += c.a_accel * std::cos(c.omega * t + c.phase + 1.0);
    }
    if (accel_only) {
      id.add_sample(t, kNaN, kNaN, a);
    } else {
      id.add_sample(t, r, p, kNaN);
    }
  }
}

// Each true frequency has an identified one within tol, and vice versa.
void expect_match(const WaveIdResult& r, std::vector<double> truth, double tol) {
  ASSERT_TRUE(r.valid);
  ASSERT_EQ(r.peaks, static_cast<int>(truth.size()));
  std::vector<double> got;
  for (int k = 0; k < r.peaks; ++k)
    got.push_back(r.frequencies.omega_radps[static_cast<std::size_t>(k)]);
  std::sort(got.begin(), got.end());
  std::sort(truth.begin(), truth.end());
  for (std::size_t i = 0; i < truth.size(); ++i) {
    EXPECT_NEAR(got[i], truth[i], tol) << "peak " << i;
  }
}

TEST(WaveFrequencyIdentifier, RecoversThreeSinesInNoise) {
  WaveFrequencyIdentifier id;  // 60 s window at 10 Hz
  const std::vector<Sine> s{
      {0.05, 0.03, 0.0, 0.9, 0.3}, {0.04, 0.05, 0.0, 1.3, 1.1}, {0.03, 0.02, 0.0, 1.75, 2.0}};
  feed(id, s, 100.0, 50.0, 0.01, 0.0, 0.0, 1);
  const WaveIdResult r = id.identify(100.0);
  EXPECT_GE(r.samples_used, 595);
  expect_match(r, {0.9, 1.3, 1.75}, 0.02);
}

TEST(WaveFrequencyIdentifier, ResolvesTheVrxModerateComponentsWithALongerWindow) {
  // VRX CWR, T = 5 s, scale 1.5: omega_p * 1.5^{+-1/2} and omega_p.
  WaveIdentifierParams p;
  p.window_s = 120.0;
  WaveFrequencyIdentifier id(p);
  const double wp = 2.0 * std::numbers::pi / 5.0;
  const std::vector<Sine> s{{0.04, 0.04, 0.0, wp * std::sqrt(1.5), 0.1},
                            {0.04, 0.04, 0.0, wp, 2.1},
                            {0.04, 0.04, 0.0, wp / std::sqrt(1.5), 4.0}};
  feed(id, s, 150.0, 20.0, 0.01, 0.0, 0.0, 2);
  expect_match(id.identify(150.0), {wp * std::sqrt(1.5), wp, wp / std::sqrt(1.5)}, 0.02);
}

TEST(WaveFrequencyIdentifier, ToleratesLossAndJitteredTimestamps) {
  WaveFrequencyIdentifier id;
  const std::vector<Sine> s{{0.05, 0.03, 0.0, 0.8, 0.3}, {0.04, 0.05, 0.0, 1.4, 1.1}};
  feed(id, s, 90.0, 50.0, 0.01, 0.3, 0.01, 3);
  expect_match(id.identify(90.0), {0.8, 1.4}, 0.02);
}

TEST(WaveFrequencyIdentifier, SingleSineGivesOnePeak) {
  WaveFrequencyIdentifier id;
  feed(id, {{0.05, 0.05, 0.0, 1.1, 0.5}}, 70.0, 10.0, 0.002, 0.0, 0.0, 4);
  expect_match(id.identify(70.0), {1.1}, 0.01);
}

TEST(WaveFrequencyIdentifier, UsesVerticalSpecificForceAlone) {
  WaveFrequencyIdentifier id;
  feed(id, {{0.0, 0.0, 0.8, 1.2, 0.0}, {0.0, 0.0, 0.5, 1.6, 1.0}}, 80.0, 10.0, 0.005, 0.0, 0.0, 5,
       true);
  expect_match(id.identify(80.0), {1.2, 1.6}, 0.02);
}

TEST(WaveFrequencyIdentifier, NeedsAFullWindow) {
  WaveFrequencyIdentifier id;
  feed(id, {{0.05, 0.05, 0.0, 1.1, 0.5}}, 30.0, 10.0, 0.002, 0.0, 0.0, 6);
  EXPECT_FALSE(id.identify(30.0).valid);  // 30 s of a 60 s window
  EXPECT_FALSE(WaveFrequencyIdentifier().identify(10.0).valid);
}

TEST(WaveFrequencyIdentifier, RejectsBadSamplesAndParameters) {
  WaveFrequencyIdentifier id;
  EXPECT_FALSE(id.add_sample(kNaN, 0.1, 0.1, 9.8));
  EXPECT_FALSE(id.add_sample(1.0, kNaN, kNaN, kNaN));
  EXPECT_TRUE(id.add_sample(1.0, 0.1, kNaN, kNaN));
  EXPECT_FALSE(id.add_sample(1.01, 0.1, 0.1, 9.8));  // faster than 10 Hz
  EXPECT_FALSE(id.add_sample(0.5, 0.1, 0.1, 9.8));   // older
  WaveIdentifierParams p;
  p.window_s = 1000.0;  // 10000 samples > capacity
  EXPECT_THROW(WaveFrequencyIdentifier{p}, std::invalid_argument);
  p = WaveIdentifierParams{};
  p.omega_max_radps = 40.0;  // above Nyquist of 10 Hz
  EXPECT_THROW(WaveFrequencyIdentifier{p}, std::invalid_argument);
}

}  // namespace
}  // namespace deckland::estimation

namespace deckland::estimation {
namespace {

struct Component {
  double amplitude_m, omega_radps, direction_rad, phase_rad;
};

// A boat sailing a square path at `speed` (legs of `leg_s` seconds, turns of 90 deg at
// 9 deg/s) through deep-water components; it reports the surface slope in W and the
// vertical acceleration of the surface at its position, at 10 Hz over [0, t_end].
void feed_moving(WaveFrequencyIdentifier& id, const std::vector<Component>& comps, double speed,
                 double heading0, double leg_s, double t_end, double noise, std::uint64_t seed,
                 bool positions = true) {
  std::mt19937_64 g(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Vector2d p(10.0, -20.0);
  double heading = heading0, t_leg = 0.0, turn_left = 0.0;
  const double dt = 0.1, turn_rate = 9.0 * std::numbers::pi / 180.0;
  for (int k = 0; k * dt <= t_end; ++k) {
    const double t = k * dt;
    double sx = 0.0, sy = 0.0, az = 0.0;
    for (const Component& c : comps) {
      const double kw = c.omega_radps * c.omega_radps / 9.81;
      const Eigen::Vector2d d(std::cos(c.direction_rad), std::sin(c.direction_rad));
      const double th = kw * d.dot(p) - c.omega_radps * t + c.phase_rad;
      sx += -c.amplitude_m * kw * d.x() * std::sin(th);
      sy += -c.amplitude_m * kw * d.y() * std::sin(th);
      // Vertical acceleration as the boat meets it: d^2/dt^2 of a cos(th(t)).
      const double we =
          c.omega_radps - kw * d.dot(Eigen::Vector2d(std::cos(heading), std::sin(heading))) * speed;
      az += -c.amplitude_m * we * we * std::cos(th);
    }
    id.add_sample(t, sx + noise * n(g), sy + noise * n(g), 9.81 + az + 10.0 * noise * n(g),
                  positions ? Eigen::Vector2d(p + Eigen::Vector2d(0.3 * n(g), 0.3 * n(g)))
                            : Eigen::Vector2d::Constant(kNaN));
    // Kinematics: straight legs, then a 90 deg turn to the left.
    if (turn_left > 0.0) {
      const double dh = std::min(turn_left, turn_rate * dt);
      heading += dh;
      turn_left -= dh;
    } else if ((t_leg += dt) >= leg_s) {
      t_leg = 0.0;
      turn_left = std::numbers::pi / 2.0;
    }
    p += speed * dt * Eigen::Vector2d(std::cos(heading), std::sin(heading));
  }
}

const std::vector<Component> kModerate{
    {0.33, 1.539, -0.4, 0.3}, {0.50, 1.257, 0.0, 2.0}, {0.75, 1.026, 0.4, 4.0}};

TEST(WaveFrequencyIdentifier, FindsIntrinsicFrequenciesAndDirectionsFromABendingTrack) {
  WaveFrequencyIdentifier id;
  feed_moving(id, kModerate, 2.0, 0.7, 30.0, 160.0, 0.002, 11);
  const WaveIdResult r = id.identify(160.0);
  ASSERT_TRUE(r.valid);
  EXPECT_TRUE(r.directional);
  ASSERT_EQ(r.peaks, 3);
  for (const Component& c : kModerate) {
    int best = 0;
    for (int k = 1; k < 3; ++k) {
      if (std::abs(r.frequencies.omega_radps[static_cast<std::size_t>(k)] - c.omega_radps) <
          std::abs(r.frequencies.omega_radps[static_cast<std::size_t>(best)] - c.omega_radps))
        best = k;
    }
    EXPECT_NEAR(r.frequencies.omega_radps[static_cast<std::size_t>(best)], c.omega_radps, 0.02);
    EXPECT_NEAR(r.direction_rad[static_cast<std::size_t>(best)], c.direction_rad, 0.1);
  }
}

TEST(WaveFrequencyIdentifier, AStraightTrackGivesTheEncounterFrequencies) {
  // One leg, no turn: only the encounter frequencies are observable, and they are what the
  // plain search returns. Heading 0.7 rad at 2 m/s against the component along -0.4 rad.
  WaveFrequencyIdentifier id;
  const std::vector<Component> one{kModerate[0]};
  feed_moving(id, one, 2.0, 0.7, 1000.0, 160.0, 0.002, 12);
  const WaveIdResult r = id.identify(160.0);
  ASSERT_TRUE(r.valid);
  EXPECT_FALSE(r.directional);
  const double we = encounter_frequency(kModerate[0].omega_radps, kModerate[0].direction_rad,
                                        2.0 * Eigen::Vector2d(std::cos(0.7), std::sin(0.7)), 9.81);
  EXPECT_GT(std::abs(we - kModerate[0].omega_radps), 0.15);  // the shift is worth finding
  EXPECT_NEAR(r.frequencies.omega_radps[0], we, 0.02);
}

TEST(WaveFrequencyIdentifier, WithoutPositionsTheSearchIsNotDirectional) {
  WaveFrequencyIdentifier id;
  feed_moving(id, kModerate, 2.0, 0.7, 30.0, 160.0, 0.002, 13, false);
  const WaveIdResult r = id.identify(160.0);
  ASSERT_TRUE(r.valid);
  EXPECT_FALSE(r.directional);
  WaveIdentifierParams p;
  p.directional = false;
  WaveFrequencyIdentifier off(p);
  feed_moving(off, kModerate, 2.0, 0.7, 30.0, 160.0, 0.002, 13);
  EXPECT_FALSE(off.identify(160.0).directional);
}

TEST(WaveFrequencyIdentifier, EncounterFrequencyIsTheDopplerShift) {
  // Head seas (boat against the waves) raise it, following seas lower it; |.| past zero.
  const double w = 1.0, k = w * w / 9.81;
  EXPECT_NEAR(encounter_frequency(w, 0.0, {-2.0, 0.0}, 9.81), w + 2.0 * k, 1e-12);
  EXPECT_NEAR(encounter_frequency(w, 0.0, {2.0, 0.0}, 9.81), w - 2.0 * k, 1e-12);
  EXPECT_NEAR(encounter_frequency(w, 0.0, {0.0, 2.0}, 9.81), w, 1e-12);
  EXPECT_NEAR(encounter_frequency(w, 0.0, {20.0, 0.0}, 9.81), 20.0 * k - w, 1e-12);
}

TEST(WaveIdentificationJob, ASnapshotIdentifiesAsTheLiveIdentifierDoes) {
  // A long history (400 s: the ring holds much more than the 120 s directional window)
  // copied into a job gives the identification of the identifier itself, bit for bit,
  // directional or not; the live identifier goes on taking samples meanwhile.
  for (const bool directional : {true, false}) {
    WaveIdentifierParams p;
    p.directional = directional;
    WaveFrequencyIdentifier live(p);
    feed_moving(live, kModerate, 2.0, 0.7, 30.0, 400.0, 0.002, 21);
    const WaveIdResult expected = live.identify(400.0);
    ASSERT_TRUE(expected.valid);
    EXPECT_EQ(expected.directional, directional);
    WaveIdentificationJob job(p);
    job.prepare(live, 400.0, 401.0);
    live.add_sample(400.1, 0.0, 0.0, 9.81);  // the estimator goes on
    job.run();
    const WaveIdResult& r = job.result();
    ASSERT_TRUE(r.valid);
    EXPECT_EQ(r.directional, expected.directional);
    EXPECT_EQ(r.peaks, expected.peaks);
    EXPECT_EQ(r.samples_used, expected.samples_used);
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_EQ(r.frequencies.omega_radps[k], expected.frequencies.omega_radps[k]);
      EXPECT_EQ(r.direction_rad[k], expected.direction_rad[k]);
      EXPECT_EQ(r.power[k], expected.power[k]);
    }
    EXPECT_EQ(job.t_due_s(), 401.0);
    EXPECT_EQ(job.t_end_s(), 400.0);
  }
}

}  // namespace
}  // namespace deckland::estimation
