// The MPC-NE pad pose filter (pose_cv_kf.hpp), fed by the simulator's AprilTag model: a pad
// drifting at 0.3 m/s under a UAV that follows it 5 m up.
#include "deckland/baseline/pose_cv_kf.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "deckland/baseline/mpc_ne_deck_estimator.hpp"
#include "deckland/sensing/apriltag.hpp"

namespace deckland::baseline {
namespace {

constexpr double kDriftMps = 0.3;
constexpr double kHeading = 0.9;  // the pad's heading; the drift is not along it [rad]

/// The drift direction differs from the heading, so the drag on the body-lateral velocity
/// is exercised.
Eigen::Vector3d drift_velocity() {
  return kDriftMps * Eigen::Vector3d(std::cos(0.3), std::sin(0.3), 0);
}

Eigen::Vector3d pad_position(double t) {
  return Eigen::Vector3d(2.0, -1.0, 0.75) + drift_velocity() * t;
}

/// Detections of the pad by the default tag model, from a UAV 5 m above it (perfect odometry).
class DriftingPadTags {
 public:
  explicit DriftingPadTags(std::uint64_t seed) : det_(sensing::AprilTagParams{}, seed, 0.0) {}

  std::optional<sensing::AprilTagMeasurement> at(double t) {
    sensing::BodyTruth uav;
    uav.p_w = pad_position(t) + Eigen::Vector3d(0.0, 0.0, 5.0);
    uav.R_w_x = Eigen::AngleAxisd(kHeading, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    uav.v_w = drift_velocity();
    uav.omega_x.setZero();
    sensing::PoseTruth pad;
    pad.p_w = pad_position(t);
    pad.R_w_x = uav.R_w_x;
    sensing::UavOdometry odom;
    odom.t_meas = t;
    odom.t_arrival = t;
    odom.valid = true;
    odom.status = sensing::MeasurementStatus::kOk;
    odom.p_w_c = uav.p_w;
    odom.R_w_c = uav.R_w_x;
    odom.euler_w_c = Eigen::Vector3d(0.0, 0.0, kHeading);
    odom.v_w_c = uav.v_w;
    odom.omega_c.setZero();
    odom.cov_pose_w = sensing::Matrix6d::Identity() * 1e-6;
    odom.cov_v_w = Eigen::Matrix3d::Identity() * 1e-6;
    auto m = det_.step(t, uav, pad, odom);
    if (!m || !m->valid) return std::nullopt;
    return m;
  }

 private:
  sensing::AprilTagDetector det_;
};

struct VelocityError {
  double rms = 0.0, worst = 0.0;
  int used = 0;
};

/// The filter's velocity error over 20-40 s (converged) on the tags of one seed.
VelocityError velocity_error(const PoseCvKfParams& params, std::uint64_t seed) {
  PoseCvKf kf(params);
  DriftingPadTags tags(seed);
  VelocityError r;
  double sum_sq = 0.0;
  int n = 0;
  for (double t = 0.0; t < 40.0; t += 0.001) {
    const auto m = tags.at(t);
    if (!m) continue;
    ++r.used;
    if (!kf.started()) {
      kf.start(m->t_meas, m->p_w_pad, m->euler_w_pad.z());
      continue;
    }
    EXPECT_TRUE(kf.update(m->t_meas, m->p_w_pad, m->euler_w_pad.z()));
    if (m->t_meas < 20.0) continue;
    const Eigen::Vector2d v(kf.state()(PoseCvKf::kVx), kf.state()(PoseCvKf::kVy));
    const double e = (v - drift_velocity().head<2>()).norm();
    sum_sq += e * e;
    r.worst = std::max(r.worst, e);
    ++n;
  }
  r.rms = n > 0 ? std::sqrt(sum_sq / n) : std::numeric_limits<double>::quiet_NaN();
  return r;
}

TEST(PoseCvKf, RecoversADriftingPadsVelocityFromTags) {
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    const VelocityError e = velocity_error(PoseCvKfParams{}, seed);
    ASSERT_GT(e.used, 400) << seed;  // the 15 Hz detector saw the tag
    EXPECT_LT(e.rms, 0.05) << "seed " << seed << " worst " << e.worst;
    // The original's sway drag (water_drag 1.0) pulls the velocity of a pad that drifts off
    // its heading toward zero: why the default is 0 for a boat drifting with the current.
    PoseCvKfParams original;
    original.water_drag = 1.0;
    EXPECT_GT(velocity_error(original, seed).rms, 1.2 * e.rms) << seed;
  }
}

// Through a 2 s loss of the tag the filter extrapolates its velocity (the original's behaviour):
// x and y stay within 0.2 m of the drifting pad. The deck estimator's prediction does the same.
TEST(PoseCvKf, PredictsThroughATwoSecondTagGap) {
  for (const std::uint64_t seed : {4u, 5u, 6u}) {
    PoseCvKf kf;
    MpcNeDeckEstimator est;
    DriftingPadTags tags(seed);
    double t = 0.0;
    for (; t < 25.0; t += 0.001) {
      const auto m = tags.at(t);
      if (!m) continue;
      if (!kf.started()) {
        kf.start(m->t_meas, m->p_w_pad, m->euler_w_pad.z());
      } else {
        kf.update(m->t_meas, m->p_w_pad, m->euler_w_pad.z());
      }
      est.add(*m);
    }
    double worst = 0.0, worst_est = 0.0;
    for (double tq = kf.time(); tq <= kf.time() + 2.0; tq += 0.05) {
      PoseCvKf::State x;
      ASSERT_TRUE(kf.predict(tq, x));
      worst = std::max(worst, (x.head<2>() - pad_position(tq).head<2>()).norm());
      planner::DeckPrediction pred;
      ASSERT_TRUE(est.predict(tq, pred));
      worst_est =
          std::max(worst_est, (pred.pad[0].p_w.head<2>() - pad_position(tq).head<2>()).norm());
    }
    // A filter that froze the pad (zero velocity, our earlier MPC-NE) ends the gap 0.6 m off.
    EXPECT_LT(worst, 0.2) << seed;
    EXPECT_LT(worst_est, 0.2) << seed;
  }
}

TEST(PoseCvKf, RejectsInvalidInputAndParams) {
  PoseCvKf kf;
  EXPECT_FALSE(kf.update(0.0, Eigen::Vector3d::Zero(), 0.0));  // not started
  kf.start(1.0, Eigen::Vector3d(1, 2, 3), 0.5);
  EXPECT_FALSE(kf.update(0.5, Eigen::Vector3d(1, 2, 3), 0.5));  // out of order
  EXPECT_FALSE(
      kf.update(2.0, Eigen::Vector3d(std::numeric_limits<double>::quiet_NaN(), 2, 3), 0.5));
  EXPECT_FALSE(kf.update(2.0, Eigen::Vector3d(1, 2, 3), std::numeric_limits<double>::quiet_NaN()));
  EXPECT_TRUE(kf.update(2.0, Eigen::Vector3d(1, 2, 3), 0.5 + 2.0 * std::numbers::pi));
  EXPECT_NEAR(kf.state()(PoseCvKf::kPsi), 0.5, 1e-9);  // unwrapped to the state's branch
  PoseCvKfParams bad;
  bad.q_v_xy = -1.0;
  EXPECT_THROW(PoseCvKf{bad}, std::invalid_argument);
  bad = PoseCvKfParams{};
  bad.step_s = 0.0;
  EXPECT_THROW(PoseCvKf{bad}, std::invalid_argument);
}

}  // namespace
}  // namespace deckland::baseline
