#include "deckland/sim/boat_run.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>

namespace deckland::sim {
namespace {

usv::PadState pad_at(const Eigen::Vector3d& p, const Eigen::Vector3d& v, double yaw,
                     const Eigen::Vector3d& omega_w) {
  usv::PadState s;
  s.p_w_pad = p;
  s.v_w_pad = v;
  s.R_w_pad = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  s.omega_w = omega_w;
  return s;
}

TEST(PadInterpolator, EndsAreTheBoatStatesAndQueriesOutsideClamp) {
  PadInterpolator track;
  const usv::PadState a = pad_at({1, 2, 3}, {0.5, 0, 0}, 0.1, {0, 0, 0.2});
  const usv::PadState b = pad_at({1.2, 2.1, 2.9}, {0.4, 0.1, -0.2}, 0.3, {0, 0, 0.4});
  track.reset(10.0, a);
  track.advance(10.01, b);
  const PadInterpolator::Sample s0 = track.at(10.0), s1 = track.at(10.01);
  EXPECT_LT((s0.p_w_pad - a.p_w_pad).norm(), 1e-12);
  EXPECT_LT((s1.p_w_pad - b.p_w_pad).norm(), 1e-12);
  EXPECT_LT((s0.R_w_pad - a.R_w_pad).norm(), 1e-12);
  EXPECT_LT((s1.R_w_pad - b.R_w_pad).norm(), 1e-12);
  EXPECT_LT((track.at(9.0).p_w_pad - a.p_w_pad).norm(), 1e-12);
  EXPECT_LT((track.at(11.0).v_w_pad - b.v_w_pad).norm(), 1e-12);
}

TEST(PadInterpolator, HermiteIsExactOnACubicPathAndSlerpHalvesTheRotation) {
  // p(t) = c3 t^3 + c1 t: a cubic that the Hermite basis reproduces from the ends'
  // positions and velocities.
  const Eigen::Vector3d c3(0.3, -0.2, 0.1), c1(1.0, 0.5, -0.4);
  auto p = [&](double t) { return Eigen::Vector3d(c3 * t * t * t + c1 * t); };
  auto v = [&](double t) { return Eigen::Vector3d(3.0 * c3 * t * t + c1); };
  PadInterpolator track;
  track.reset(0.0, pad_at(p(0.0), v(0.0), 0.0, Eigen::Vector3d::Zero()));
  track.advance(0.5, pad_at(p(0.5), v(0.5), 0.4, Eigen::Vector3d(0, 0, 1.0)));
  for (double t : {0.1, 0.25, 0.4}) {
    EXPECT_LT((track.at(t).p_w_pad - p(t)).norm(), 1e-12) << t;
  }
  const PadInterpolator::Sample mid = track.at(0.25);
  const Eigen::AngleAxisd aa(mid.R_w_pad);
  EXPECT_NEAR(aa.angle(), 0.2, 1e-12);
  EXPECT_NEAR(mid.omega_w.z(), 0.5, 1e-12);
  // A second advance drops the oldest state.
  track.advance(1.0, pad_at(p(1.0), v(1.0), 0.8, Eigen::Vector3d::Zero()));
  EXPECT_LT((track.at(0.0).p_w_pad - p(0.5)).norm(), 1e-12);
}

TEST(StartBoat, DriftingBoatStartsWithTheCurrentAtRestHeight) {
  Scenario sc;
  sc.boat.mode = BoatMode::kDrift;
  sc.boat.start_xy_w = Eigen::Vector2d(5.0, -3.0);
  sc.boat.start_heading_rad = 0.7;
  sc.boat.start_speed_mps = 0.0;
  sc.boat.current.velocity_w = Eigen::Vector2d(0.3, 0.1);
  sea::WaveParams still = sc.waves;
  still.amplitude_m = 0.0;
  const sea::WaveField waves(still);
  usv::Usv boat(sc.usv, waves, sc.boat.current);
  usv::Autopilot autopilot(sc.boat.autopilot, sc.usv);
  start_boat(sc, -2.0, boat, autopilot);
  EXPECT_DOUBLE_EQ(boat.time(), -2.0);
  EXPECT_NEAR(boat.state().p_w.x(), 5.0, 1e-12);
  EXPECT_NEAR(boat.state().p_w.y(), -3.0, 1e-12);
  const Eigen::Vector2d vc = sc.boat.current.at(-2.0);
  ASSERT_GT(vc.norm(), 0.2);
  EXPECT_LT((boat.state().v_w().head<2>() - vc).norm(), 1e-9);
  const sensing::BodyTruth truth = usv_body_truth(boat, sc.usv.gravity_mps2);
  EXPECT_LT((truth.p_w - boat.state().p_w).norm(), 1e-12);
  EXPECT_LT((truth.R_w_x - boat.state().R_w_b()).norm(), 1e-12);
}

}  // namespace
}  // namespace deckland::sim
