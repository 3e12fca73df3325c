#include "deckland/sim/boat_run.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>

namespace deckland::sim {

void start_boat(const Scenario& sc, double t0, usv::Usv& boat, usv::Autopilot& autopilot) {
  usv::UsvState s0 = usv::Usv::rest_state(sc.usv, sc.boat.start_xy_w, sc.boat.start_heading_rad);
  const Eigen::Vector2d vc = sc.boat.current.at(t0);
  const Eigen::Vector3d v_w(vc.x(), vc.y(), 0.0);
  s0.v_b = s0.q_w_b.conjugate() * v_w + Eigen::Vector3d(sc.boat.start_speed_mps, 0.0, 0.0);
  boat.reset(s0, t0);
  const double c = std::cos(sc.boat.start_heading_rad), sn = std::sin(sc.boat.start_heading_rad);
  const Eigen::Vector2d fwd(c, sn), left(-sn, c);
  switch (sc.boat.mode) {
    case BoatMode::kDrift:
      autopilot.set_off();
      break;
    case BoatMode::kStraightLine: {
      const std::array<Eigen::Vector2d, 1> wp{sc.boat.start_xy_w + sc.boat.line_length_m * fwd};
      autopilot.follow_waypoints(wp, sc.boat.speed_mps, false);
      break;
    }
    case BoatMode::kSquarePath: {
      const double a = sc.boat.square_side_m;
      const Eigen::Vector2d p0 = sc.boat.start_xy_w;
      const std::array<Eigen::Vector2d, 4> wp{p0 + a * fwd, p0 + a * fwd + a * left, p0 + a * left,
                                              p0};
      autopilot.follow_waypoints(wp, sc.boat.speed_mps, sc.boat.square_loop);
      break;
    }
    case BoatMode::kHoldHeading:
      autopilot.hold_heading(sc.boat.hold_heading_rad, sc.boat.speed_mps);
      break;
  }
}

sensing::BodyTruth usv_body_truth(const usv::Usv& boat, double gravity_mps2) {
  const usv::UsvState& bs = boat.state();
  sensing::BodyTruth truth;
  truth.p_w = bs.p_w;
  truth.R_w_x = bs.R_w_b();
  truth.v_w = bs.v_w();
  truth.omega_x = bs.omega_b;
  truth.a_w = truth.R_w_x * boat.imu().specific_force_b - Eigen::Vector3d(0.0, 0.0, gravity_mps2);
  return truth;
}

void PadInterpolator::reset(double t, const usv::PadState& pad) {
  t_prev_ = t_next_ = t;
  prev_ = next_ = pad;
}

void PadInterpolator::advance(double t, const usv::PadState& pad) {
  t_prev_ = t_next_;
  prev_ = next_;
  t_next_ = t;
  next_ = pad;
}

PadInterpolator::Sample PadInterpolator::at(double tq) const {
  const double h = t_next_ - t_prev_;
  const double s = h > 0.0 ? std::clamp((tq - t_prev_) / h, 0.0, 1.0) : 1.0;
  const double s2 = s * s, s3 = s2 * s;
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2,
               h11 = s3 - s2;
  Sample out;
  out.p_w_pad =
      h00 * prev_.p_w_pad + h10 * h * prev_.v_w_pad + h01 * next_.p_w_pad + h11 * h * next_.v_w_pad;
  const Eigen::Quaterniond qa(prev_.R_w_pad), qb(next_.R_w_pad);
  out.R_w_pad = qa.slerp(s, qb).toRotationMatrix();
  out.v_w_pad = (1 - s) * prev_.v_w_pad + s * next_.v_w_pad;
  out.omega_w = (1 - s) * prev_.omega_w + s * next_.omega_w;
  return out;
}

}  // namespace deckland::sim
