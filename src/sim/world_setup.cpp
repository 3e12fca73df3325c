#include "world_setup.hpp"

#include <algorithm>
#include <cmath>

#include "deckland/math/rotation.hpp"
#include "deckland/usv/usv.hpp"

namespace deckland::sim::detail {

int steps_per(double rate_hz, double dt_s) {
  return std::max(1, static_cast<int>(std::lround(1.0 / (rate_hz * dt_s))));
}

FlightSimParams flight_params(const Scenario& s) {
  FlightSimParams f = s.flight;
  f.uav = s.uav;
  return f;
}

control::FlightControllerParams controller_params(const Scenario& s) {
  control::FlightControllerParams c = s.controller;
  if (s.controller_from_uav) {
    const control::FlightControllerParams d = control::FlightControllerParams::from_uav(s.uav);
    c.se3.mass_kg = d.se3.mass_kg;
    c.se3.gravity_mps2 = d.se3.gravity_mps2;
    c.se3.thrust_min_n = d.se3.thrust_min_n;
    c.se3.thrust_max_n = d.se3.thrust_max_n;
    c.rate.inertia_kgm2 = d.rate.inertia_kgm2;
    c.allocation = d.allocation;
  }
  return c;
}

double start_follow_altitude(const Scenario& s) {
  const usv::UsvState rest = usv::Usv::rest_state(s.usv, Eigen::Vector2d::Zero(), 0.0);
  return rest.p_w.z() + s.usv.pad.position_b.z() + s.landing.tracking_altitude_m;
}

math::EulerState euler_state_of(const Eigen::Vector3d& p, const Eigen::Matrix3d& R,
                                const Eigen::Vector3d& v, const Eigen::Vector3d& omega_b) {
  math::EulerState s;
  s.p_w = p;
  s.euler = math::euler_from_rotation(R);
  s.v_w = v;
  s.euler_rate = math::euler_rate_from_body_rate(s.euler, omega_b);
  return s;
}

}  // namespace deckland::sim::detail
