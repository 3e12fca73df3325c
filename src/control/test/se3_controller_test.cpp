#include "deckland/control/se3_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "deckland/math/rotation.hpp"

namespace deckland::control {
namespace {

Se3ControllerParams no_integral() {
  Se3ControllerParams p;
  p.ki.setZero();
  return p;
}

TEST(Se3Controller, HoverAtReferenceNeedsWeightAndNoRate) {
  Se3Controller c(no_integral());
  UavState x;
  x.R_w_b = math::rot_z(0.7);
  Reference ref;
  ref.heading_rad = 0.7;
  const Se3Output out = c.update(x, ref, 0.01);
  EXPECT_NEAR(out.thrust_n, 3.5 * 9.81, 1e-12);
  EXPECT_LT(out.omega_cmd_b.norm(), 1e-12);
  EXPECT_LT((out.R_w_d - x.R_w_b).norm(), 1e-12);
  EXPECT_FALSE(out.status.tilt_limited || out.status.thrust_saturated || out.status.invalid_input);
}

TEST(Se3Controller, DesiredForceIsPdPlusFeedforward) {
  const Se3ControllerParams p = no_integral();
  Se3Controller c(p);
  UavState x;
  x.p_w = Eigen::Vector3d(0.1, -0.2, 0.05);
  x.v_w = Eigen::Vector3d(0.3, 0.1, -0.2);
  Reference ref;
  ref.a_w = Eigen::Vector3d(0.5, -0.4, 0.3);
  const Se3Output out = c.update(x, ref, 0.01);
  const Eigen::Vector3d expected =
      p.mass_kg * (-p.kp.cwiseProduct(x.p_w) - p.kv.cwiseProduct(x.v_w) + ref.a_w +
                   Eigen::Vector3d(0, 0, p.gravity_mps2));
  EXPECT_LT((out.f_d_w - expected).norm(), 1e-12);
  EXPECT_NEAR(out.thrust_n, expected.z(), 1e-12);  // level body: T = f_d . e3
  EXPECT_LT((out.R_w_d.col(2) - expected.normalized()).norm(), 1e-12);
}

TEST(Se3Controller, AnExpectedDisturbanceLeavesTheFeedforward) {
  // The planner expects a wind pushing +x at 1.5 m/s^2 and plans the kinematic motion
  // (here: hover). The thrust makes a_ref - d: it leans into the wind by atan(1.5 / g).
  Se3Controller c(no_integral());
  c.set_disturbance(Eigen::Vector3d(1.5, 0.0, 0.0));
  const Se3Output out = c.update(UavState{}, Reference{}, 0.01);
  EXPECT_NEAR(out.f_d_w.x(), -3.5 * 1.5, 1e-9);
  EXPECT_NEAR(out.f_d_w.z(), 3.5 * 9.81, 1e-9);
  c.set_disturbance(Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_NEAR(c.update(UavState{}, Reference{}, 0.01).f_d_w.x(), 0.0, 1e-12);  // NaN: none
}

TEST(Se3Controller, AttitudeFromThrustKeepsHeadingAsZyxYaw) {
  std::mt19937 gen(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 500; ++k) {
    const Eigen::Vector3d b3 = Eigen::Vector3d(u(gen), u(gen), 1.2 + u(gen)).normalized();
    const double heading = 3.0 * u(gen);
    const Eigen::Matrix3d R = attitude_from_thrust_and_heading(b3, heading);
    EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
    EXPECT_LT((R.col(2) - b3).norm(), 1e-12);
    EXPECT_NEAR(math::wrap_angle(math::euler_from_rotation(R).z() - heading), 0.0, 1e-12);
  }
}

TEST(Se3Controller, TiltLimitKeepsVerticalComponent) {
  Se3ControllerParams p = no_integral();
  p.max_tilt_rad = 0.5;
  Se3Controller c(p);
  UavState x;
  x.p_w = Eigen::Vector3d(-20.0, 10.0, 0.0);  // far from the reference
  const Se3Output out = c.update(x, Reference{}, 0.01);
  EXPECT_TRUE(out.status.tilt_limited);
  const double tilt = std::atan2(out.f_d_w.head<2>().norm(), out.f_d_w.z());
  EXPECT_NEAR(tilt, 0.5, 1e-12);
  EXPECT_NEAR(out.f_d_w.z(), p.mass_kg * p.gravity_mps2, 1e-9);
  // The horizontal direction is kept: towards the reference.
  EXPECT_NEAR(out.f_d_w.head<2>().normalized().dot(Eigen::Vector2d(2, -1).normalized()), 1.0,
              1e-12);
}

TEST(Se3Controller, ThrustSaturatesExplicitly) {
  Se3Controller c(no_integral());
  UavState x;
  Reference up;
  up.a_w = Eigen::Vector3d(0, 0, 30.0);
  Se3Output out = c.update(x, up, 0.01);
  EXPECT_TRUE(out.status.thrust_saturated);
  EXPECT_DOUBLE_EQ(out.thrust_n, c.params().thrust_max_n);
  Reference down;
  down.a_w = Eigen::Vector3d(0, 0, -30.0);
  out = c.update(x, down, 0.01);
  // A 3 g dive is not asked for: the vertical force stays at min_vertical_thrust_ratio m g.
  const Se3ControllerParams& p = c.params();
  EXPECT_TRUE(out.status.tilt_limited);
  EXPECT_NEAR(out.thrust_n, p.min_vertical_thrust_ratio * p.mass_kg * p.gravity_mps2, 1e-9);
  EXPECT_GT(out.R_w_d(2, 2), 0.0);  // never asks to flip over
  // A dive with a sideways request keeps that floor and stays within the tilt limit.
  down.a_w = Eigen::Vector3d(20.0, 0, -30.0);
  out = c.update(x, down, 0.01);
  EXPECT_NEAR(out.f_d_w.z(), p.min_vertical_thrust_ratio * p.mass_kg * p.gravity_mps2, 1e-9);
  EXPECT_GE(out.R_w_d(2, 2), std::cos(p.max_tilt_rad) - 1e-12);
  // Without the floor, the clamp to thrust_min_n is explicit.
  Se3ControllerParams no_floor = no_integral();
  no_floor.min_vertical_thrust_ratio = 0.0;
  Se3Controller c2(no_floor);
  down.a_w = Eigen::Vector3d(0, 0, -30.0);
  out = c2.update(x, down, 0.01);
  EXPECT_TRUE(out.status.thrust_saturated);
  EXPECT_DOUBLE_EQ(out.thrust_n, no_floor.thrust_min_n);
}

TEST(Se3Controller, RateFeedforwardMatchesNumericalDerivativeOfDesiredAttitude) {
  // Flat reference with jerk: a(t) = a0 + j t. With the body on R_d and zero
  // tracking error, omega_cmd must be the body rate of R_d(t).
  Se3ControllerParams p = no_integral();
  p.max_body_rate_radps = 100.0;
  Se3Controller c(p);
  const Eigen::Vector3d a0(1.0, -0.5, 0.2), j(0.8, 1.1, -0.4);
  auto ref_at = [&](double t) {
    Reference r;
    r.a_w = a0 + j * t;
    r.j_w = j;
    r.heading_rad = 0.3;
    return r;
  };
  auto Rd_at = [&](double t) {
    const Eigen::Vector3d f = p.mass_kg * (ref_at(t).a_w + Eigen::Vector3d(0, 0, p.gravity_mps2));
    return attitude_from_thrust_and_heading(f.normalized(), 0.3);
  };
  UavState x;
  x.R_w_b = Rd_at(0.0);
  const Se3Output out = c.update(x, ref_at(0.0), 0.0);
  const double h = 1e-6;
  const Eigen::Matrix3d dR = (Rd_at(h) - Rd_at(-h)) / (2 * h);
  const Eigen::Vector3d w_num = math::vee(x.R_w_b.transpose() * dR);
  EXPECT_LT(out.e_R.norm(), 1e-12);
  // Roll and pitch rates are exact (the tilt direction); yaw follows the heading rate.
  EXPECT_NEAR(out.omega_cmd_b.x(), w_num.x(), 1e-6);
  EXPECT_NEAR(out.omega_cmd_b.y(), w_num.y(), 1e-6);
  // Pure heading rate at zero tilt.
  Reference yaw;
  yaw.heading_rate_radps = 0.4;
  const Se3Output out_yaw = c.update(UavState{}, yaw, 0.0);
  EXPECT_NEAR(out_yaw.omega_cmd_b.z(), 0.4, 1e-12);
}

TEST(Se3Controller, IntegralActsAndIsBounded) {
  Se3Controller c;
  UavState x;
  x.p_w = Eigen::Vector3d(0, 0, -1.0);  // 1 m low
  for (int i = 0; i < 100; ++i) c.update(x, Reference{}, 0.01);
  EXPECT_NEAR(c.integral_accel_w().z(), -1.5 * 1.0 * 1.0, 1e-9);
  for (int i = 0; i < 100000; ++i) c.update(x, Reference{}, 0.01);
  EXPECT_NEAR(c.integral_accel_w().z(), -3.0, 1e-12);
  c.reset_integral();
  EXPECT_EQ(c.integral_accel_w(), Eigen::Vector3d::Zero());
}

TEST(Se3Controller, NanInputIsFlaggedAndOutputIsFinite) {
  Se3Controller c;
  UavState x;
  x.v_w.x() = std::numeric_limits<double>::quiet_NaN();
  const Se3Output out = c.update(x, Reference{}, 0.01);
  EXPECT_TRUE(out.status.invalid_input);
  EXPECT_TRUE(std::isfinite(out.thrust_n));
  EXPECT_TRUE(out.omega_cmd_b.allFinite());
  Reference r;
  r.heading_rad = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(c.update(UavState{}, r, 0.01).status.invalid_input);
  EXPECT_EQ(c.integral_accel_w(), Eigen::Vector3d::Zero());
}

TEST(Se3Controller, RejectsBadParams) {
  Se3ControllerParams p;
  p.mass_kg = 0.0;
  EXPECT_THROW(Se3Controller{p}, std::invalid_argument);
  p = Se3ControllerParams{};
  p.max_tilt_rad = 2.0;
  EXPECT_THROW(Se3Controller{p}, std::invalid_argument);
  p = Se3ControllerParams{};
  p.thrust_max_n = 30.0;  // below the weight
  EXPECT_THROW(Se3Controller{p}, std::invalid_argument);
  p = Se3ControllerParams{};
  p.kv.y() = -1.0;
  EXPECT_THROW(Se3Controller{p}, std::invalid_argument);
}

}  // namespace
}  // namespace deckland::control
