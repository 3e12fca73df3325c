// The UAV's external-acceleration observer (control/disturbance_observer.hpp): it converges
// to a constant disturbance at its designed rate, follows a slow one, ignores a thrust it is
// told about, averages the odometry's noise, holds when frozen, and rejects bad input.
#include "deckland/control/disturbance_observer.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <random>
#include <stdexcept>

namespace deckland::control {
namespace {

constexpr double kMass = 3.5, kG = 9.81, kDt = 0.01;  // the T650, 100 Hz odometry

/// A point mass under thrust T along R e3, gravity and the disturbance d(t), Euler steps.
struct PointMass {
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  void step(const Eigen::Matrix3d& R, double thrust, const Eigen::Vector3d& d) {
    v += kDt * (R.col(2) * thrust / kMass - Eigen::Vector3d(0, 0, kG) + d);
  }
};

TEST(DisturbanceObserver, ConvergesToAConstantWindAtItsBandwidth) {
  DisturbanceObserverParams p;  // 1 rad/s
  DisturbanceObserver dob(p, kMass, kG);
  PointMass uav;
  const Eigen::Vector3d d(1.8, -0.9, 0.3);  // an 8 m/s wind's drag on the T650, roughly
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const double thrust = kMass * kG / std::cos(0.2);
  double err_at_3s = 0.0;
  for (int k = 0; k <= 1000; ++k) {
    dob.update(k * kDt, uav.v, R, thrust);
    if (k == 300) err_at_3s = (dob.accel_w() - d).norm();
    uav.step(R, thrust, d);
  }
  // Double pole at -1 rad/s: the error after 3 s is (1 + 3) e^-3 = 20 % of the step, after
  // 10 s well below 1 %.
  EXPECT_NEAR(err_at_3s / d.norm(), 4.0 * std::exp(-3.0), 0.05);
  EXPECT_LT((dob.accel_w() - d).norm(), 0.01 * d.norm());
}

TEST(DisturbanceObserver, TheCommandedThrustIsNotADisturbance) {
  DisturbanceObserver dob({}, kMass, kG);
  PointMass uav;
  for (int k = 0; k <= 1000; ++k) {
    const double thrust = kMass * kG * (1.0 + 0.3 * std::sin(0.02 * k));  // climbing, sinking
    dob.update(k * kDt, uav.v, Eigen::Matrix3d::Identity(), thrust);
    uav.step(Eigen::Matrix3d::Identity(), thrust, Eigen::Vector3d::Zero());
  }
  EXPECT_LT(dob.accel_w().norm(), 0.05);
}

TEST(DisturbanceObserver, AveragesTheOdometryNoise) {
  DisturbanceObserver dob({}, kMass, kG);
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 0.05);  // 5 cm/s white velocity noise
  double sq = 0.0;
  int count = 0;
  for (int k = 0; k <= 6000; ++k) {
    const Eigen::Vector3d v_meas(n(rng), n(rng), n(rng));
    dob.update(k * kDt, v_meas, Eigen::Matrix3d::Identity(), kMass * kG);
    if (k > 1000) {
      sq += dob.accel_w().squaredNorm() / 3.0;
      ++count;
    }
  }
  // Per axis the estimate wanders by about a tenth of a m/s^2 (sigma), not by the 5 m/s^2
  // of a finite difference of this noise.
  EXPECT_LT(std::sqrt(sq / count), 0.15);
}

TEST(DisturbanceObserver, FreezeHoldsAndBadInputIsIgnored) {
  DisturbanceObserver dob({}, kMass, kG);
  PointMass uav;
  const Eigen::Vector3d d(1.0, 0.0, 0.0);
  int k = 0;
  for (; k <= 800; ++k) {
    dob.update(k * kDt, uav.v, Eigen::Matrix3d::Identity(), kMass * kG);
    uav.step(Eigen::Matrix3d::Identity(), kMass * kG, d);
  }
  const Eigen::Vector3d held = dob.accel_w();
  dob.freeze();
  for (; k <= 900; ++k) {
    dob.update(k * kDt, uav.v, Eigen::Matrix3d::Identity(), 0.0);  // touchdown: motors off
    uav.step(Eigen::Matrix3d::Identity(), kMass * kG, d);
  }
  EXPECT_EQ(dob.accel_w(), held);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(dob.update(10.0, Eigen::Vector3d(nan, 0, 0), Eigen::Matrix3d::Identity(), 1.0));
  EXPECT_FALSE(dob.update(10.0, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity(), nan));
  EXPECT_EQ(dob.accel_w(), held);
  DisturbanceObserverParams bad;
  bad.bandwidth_radps = -1.0;
  EXPECT_THROW(DisturbanceObserver(bad, kMass, kG), std::invalid_argument);
  EXPECT_THROW(DisturbanceObserver({}, 0.0, kG), std::invalid_argument);
}

}  // namespace
}  // namespace deckland::control
