// The MPC-NE deck estimator: AprilTag stream -> resampled buffer -> FFT every 5 s ->
// oscillator KFs -> DeckPrediction.
#include "deckland/baseline/mpc_ne_deck_estimator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

namespace deckland::baseline {
namespace {

constexpr double kPi = std::numbers::pi;

struct DeckTruth {
  double heave(double t) const {
    return 0.2 + 0.4 * std::sin(2.0 * kPi * 0.18 * t) + 0.15 * std::sin(2.0 * kPi * 0.35 * t + 1.0);
  }
  double roll(double t) const { return 0.08 * std::sin(2.0 * kPi * 0.18 * t + 0.5); }
  double pitch(double t) const { return 0.05 * std::sin(2.0 * kPi * 0.18 * t + 2.0); }
};

/// A 15 Hz tag stream with 5 % dropouts and noise (heave 3 cm, angles 0.01 rad).
class TagStream {
 public:
  explicit TagStream(unsigned seed) : rng_(seed) {}
  sensing::AprilTagMeasurement next() {
    const double t = (k_++) / 15.0;
    sensing::AprilTagMeasurement m;
    m.t_meas = t;
    m.t_arrival = t + 0.06;
    m.valid = k_ == 1 || u01_(rng_) > 0.05;  // the first detection is always there
    m.status = m.valid ? sensing::MeasurementStatus::kOk : sensing::MeasurementStatus::kDropout;
    if (m.valid) {
      m.p_w_pad = Eigen::Vector3d(3.0 + 0.01 * n01_(rng_), -2.0 + 0.01 * n01_(rng_),
                                  deck_.heave(t) + 0.03 * n01_(rng_));
      m.euler_w_pad = Eigen::Vector3d(deck_.roll(t) + 0.01 * n01_(rng_),
                                      deck_.pitch(t) + 0.01 * n01_(rng_), 0.7);
      m.cov_w = sensing::Matrix6d::Identity() * 1e-4;
    }
    return m;
  }
  double time() const { return k_ / 15.0; }
  DeckTruth deck_;

 private:
  std::mt19937 rng_;
  std::normal_distribution<double> n01_{0.0, 1.0};
  std::uniform_real_distribution<double> u01_{0.0, 1.0};
  int k_ = 0;
};

TEST(MpcNeDeckParams, Validation) {
  EXPECT_NO_THROW(MpcNeDeckParams{}.validate());
  MpcNeDeckParams p;
  p.kf.step_s = 0.05;  // not the 10 Hz grid period
  EXPECT_THROW(MpcNeDeckEstimator{p}, std::invalid_argument);
  p = MpcNeDeckParams{};
  p.min_fill_s = 200.0;  // beyond the 100 s buffer
  EXPECT_THROW(MpcNeDeckEstimator{p}, std::invalid_argument);
  p = MpcNeDeckParams{};
  p.fft_period_s = 0.0;
  EXPECT_THROW(MpcNeDeckEstimator{p}, std::invalid_argument);
}

// The first FFT runs one 5 s period after the first tag (the original's schedule), then every
// 5 s; the waves are identified and the forecast over the MPC horizon tracks the truth.
TEST(MpcNeDeckEstimator, IdentifiesAndForecastsTheDeck) {
  MpcNeDeckEstimator est;
  TagStream tags(5);
  planner::DeckPrediction pred;
  EXPECT_FALSE(est.predict(0.0, pred));
  EXPECT_FALSE(pred.valid);
  EXPECT_EQ(est.add(tags.next()), TagUse::kStarted);
  while (tags.time() < 4.9) est.add(tags.next());
  EXPECT_FALSE(est.identified());
  EXPECT_EQ(est.fft_count(), 0);
  while (tags.time() < 5.2) est.add(tags.next());
  EXPECT_TRUE(est.identified());
  EXPECT_EQ(est.fft_count(), 1);
  while (tags.time() < 60.2) est.add(tags.next());
  EXPECT_EQ(est.fft_count(), 12);          // 5, 10, ..., 60 s
  EXPECT_NEAR(est.buffer_size(), 602, 1);  // 60.1 s at 10 Hz, tick 0 included
  // Heave components: 0.18 and 0.35 Hz are the two strongest.
  const ComponentSet& heave = est.components(DeckDof::kHeave);
  ASSERT_GE(heave.size, 2);
  EXPECT_NEAR(heave.components[0].frequency_hz, 0.18, 0.006);
  EXPECT_NEAR(heave.components[1].frequency_hz, 0.35, 0.006);
  EXPECT_NEAR(est.components(DeckDof::kRoll).components[0].frequency_hz, 0.18, 0.006);

  // Forecast errors over the next 2 s, at many times between 60 and 90 s (the buffer still
  // filling, where every landing of the paper's MPC-NE happened).
  double e_heave = 0.0, e_roll = 0.0, e_pitch = 0.0, e_heave_1s = 0.0;
  int n = 0, n1 = 0;
  const DeckTruth truth;
  while (tags.time() < 90.0) {
    est.add(tags.next());
    if (static_cast<int>(std::lround(tags.time() * 15.0)) % 7 != 0) continue;
    const double t0 = tags.time() + 0.06;  // "now" = arrival time of the last tag
    ASSERT_TRUE(est.predict(t0, pred));
    ASSERT_TRUE(pred.valid);
    for (int k = 0; k < planner::kPredictionSamples; ++k) {
      const double t = t0 + k * mpc::kStepS;
      const math::EulerState& pad = pred.pad[static_cast<std::size_t>(k)];
      e_heave += std::pow(pad.p_w.z() - truth.heave(t), 2);
      e_roll += std::pow(pad.euler.x() - truth.roll(t), 2);
      e_pitch += std::pow(pad.euler.y() - truth.pitch(t), 2);
      ++n;
      if (k == 10) {
        e_heave_1s += std::pow(pad.p_w.z() - truth.heave(t), 2);
        ++n1;
      }
      EXPECT_NEAR(pad.p_w.x(), 3.0, 0.08);  // the pose filter on a pad at rest
      EXPECT_NEAR(pad.p_w.y(), -2.0, 0.08);
      EXPECT_NEAR(pad.euler.z(), 0.7, 1e-3);
      EXPECT_NEAR(pad.v_w.x(), 0.0, 0.05);
      EXPECT_GT(pred.position_cov_trace_m2[static_cast<std::size_t>(k)], 0.0);
    }
  }
  // RMS errors against the signal RMS (heave 0.30 m, roll 0.057 rad, pitch 0.035 rad).
  EXPECT_LT(std::sqrt(e_heave / n), 0.15 * 0.30);
  EXPECT_LT(std::sqrt(e_heave_1s / n1), 0.15 * 0.30);
  EXPECT_LT(std::sqrt(e_roll / n), 0.15 * 0.057);
  // Pitch: the original's q = 0.01 rad^2/s lets the filter follow the 0.01 rad tag noise of a
  // 0.05 rad pitch.
  EXPECT_LT(std::sqrt(e_pitch / n), 0.45 * 0.035);
  // The heave rate is the derivative of the heave forecast.
  ASSERT_TRUE(est.predict(tags.time(), pred));
  for (int k = 1; k + 1 < planner::kPredictionSamples; ++k) {
    const double fd = (pred.pad[static_cast<std::size_t>(k + 1)].p_w.z() -
                       pred.pad[static_cast<std::size_t>(k - 1)].p_w.z()) /
                      (2.0 * mpc::kStepS);
    EXPECT_NEAR(pred.pad[static_cast<std::size_t>(k)].v_w.z(), fd, 0.05);
  }
}

/// The heave forecast RMS over the 2 s horizon between t0 and t1 of the TagStream deck.
double heave_forecast_rms(const MpcNeDeckParams& p, double t0, double t1) {
  MpcNeDeckEstimator est(p);
  TagStream tags(5);
  while (tags.time() < t0) est.add(tags.next());
  planner::DeckPrediction pred;
  double e = 0.0;
  int n = 0;
  while (tags.time() < t1) {
    est.add(tags.next());
    if (static_cast<int>(std::lround(tags.time() * 15.0)) % 7 != 0) continue;
    const double tq = tags.time() + 0.06;
    est.predict(tq, pred);
    for (int k = 0; k < planner::kPredictionSamples; ++k) {
      e += std::pow(pred.pad[static_cast<std::size_t>(k)].p_w.z() - tags.deck_.heave(tq + k * 0.1),
                    2);
      ++n;
    }
  }
  return std::sqrt(e / n);
}

// Why the default spectrum is windowed: the original's rectangular window over the growing
// buffer with raw bins restarts its oscillators at every FFT while the buffer fills, and its
// forecast is then worse than the signal itself (RMS 0.30 m); once the 100 s buffer is full
// the bins stop moving and it forecasts well.
TEST(MpcNeDeckEstimator, OriginalSpectrumForecastsPoorlyWhileTheBufferFills) {
  MpcNeDeckParams original;
  original.spectrum = SpectrumParams{};
  const double filling = heave_forecast_rms(original, 60.0, 90.0);
  const double full = heave_forecast_rms(original, 110.0, 140.0);
  const double windowed = heave_forecast_rms(MpcNeDeckParams{}, 60.0, 90.0);
  EXPECT_GT(filling, 0.2);  // measured 0.34 m
  EXPECT_LT(full, 0.05);    // measured 0.02 m
  EXPECT_LT(windowed, 0.05);
  EXPECT_GT(filling, 5.0 * windowed);
}

TEST(MpcNeDeckEstimator, RejectsInvalidAndOutOfOrderTags) {
  MpcNeDeckEstimator est;
  sensing::AprilTagMeasurement m;  // valid = false by default
  EXPECT_EQ(est.add(m), TagUse::kInvalid);
  m.valid = true;
  m.t_meas = 1.0;
  EXPECT_EQ(est.add(m), TagUse::kInvalid);  // NaN pose
  m.p_w_pad = Eigen::Vector3d(0, 0, 0.5);
  m.euler_w_pad = Eigen::Vector3d(0.01, 0.02, 0.3);
  EXPECT_EQ(est.add(m), TagUse::kStarted);
  EXPECT_EQ(est.add(m), TagUse::kOutOfOrder);  // same time
  m.t_meas = 0.5;
  EXPECT_EQ(est.add(m), TagUse::kOutOfOrder);
  m.t_meas = std::nan("");
  EXPECT_EQ(est.add(m), TagUse::kInvalid);
  m.t_meas = 1.2;
  m.p_w_pad.z() = std::nan("");
  EXPECT_EQ(est.add(m), TagUse::kInvalid);
  // Offset-only prediction (not identified yet): the last heave, roll and pitch.
  planner::DeckPrediction pred;
  ASSERT_TRUE(est.predict(1.5, pred));
  EXPECT_FALSE(est.identified());
  EXPECT_NEAR(pred.pad[5].p_w.z(), 0.5, 1e-12);
  EXPECT_NEAR(pred.pad[5].euler.x(), 0.01, 1e-12);
  EXPECT_FALSE(est.predict(std::nan(""), pred));
  EXPECT_FALSE(pred.valid);
}

// A tag gap keeps the grid (the filters predict through it, as the original's, which never
// restarts); with reset_after_s set, a longer gap restarts the estimator.
TEST(MpcNeDeckEstimator, GapsArePredictedThroughAndARestartIsOptional) {
  for (const bool with_reset : {false, true}) {
    MpcNeDeckParams p;
    if (with_reset) p.reset_after_s = 10.0;
    MpcNeDeckEstimator est(p);
    TagStream tags(9);
    while (tags.time() < 110.0) est.add(tags.next());  // the buffer full (see above)
    ASSERT_TRUE(est.identified());
    const int before = est.buffer_size();
    // 3 s without detections.
    while (tags.time() < 113.0) tags.next();
    sensing::AprilTagMeasurement m;
    do {
      m = tags.next();
    } while (!m.valid);
    EXPECT_EQ(est.add(m), TagUse::kUsed);
    EXPECT_EQ(est.buffer_size(), before);  // full: the ring turns
    EXPECT_TRUE(est.identified());
    // The filters predicted through the gap: the heave forecast is still close to the truth.
    planner::DeckPrediction pred;
    ASSERT_TRUE(est.predict(m.t_meas, pred));
    EXPECT_NEAR(pred.pad[0].p_w.z(), tags.deck_.heave(m.t_meas), 0.15);
    // 12 s without detections.
    while (tags.time() < m.t_meas + 12.0) tags.next();
    do {
      m = tags.next();
    } while (!m.valid);
    if (with_reset) {
      EXPECT_EQ(est.add(m), TagUse::kStarted);
      EXPECT_FALSE(est.identified());
      EXPECT_EQ(est.buffer_size(), 1);
    } else {
      ASSERT_TRUE(est.predict(m.t_meas, pred));  // the extrapolation before the tag
      EXPECT_TRUE(pred.valid);
      EXPECT_EQ(est.add(m), TagUse::kUsed);
      EXPECT_TRUE(est.identified());
    }
  }
}

}  // namespace
}  // namespace deckland::baseline
