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

mission::TouchdownParams touchdown_params(const Scenario& s) {
  mission::TouchdownParams t = s.touchdown;
  t.mass_kg = s.uav.mass_kg;
  t.gravity_mps2 = s.uav.gravity_mps2;
  t.motor_time_constant_s = s.uav.motor_time_constant_s;
  // The range finder standing on the deck reads the gear height minus its own offset
  // below the CoG (RangeFinderParams::position_c, along body z).
  t.range_on_deck_m = std::max(s.uav.landing_gear_height_m + s.range_finder.position_c.z(),
                               s.range_finder.min_range_m);
  return t;
}

double start_follow_altitude(const Scenario& s) {
  const usv::UsvState rest = usv::Usv::rest_state(s.usv, Eigen::Vector2d::Zero(), 0.0);
  return rest.p_w.z() + s.usv.pad.position_b.z() + s.mission.tracking_altitude_m;
}

planner::PlannerParams planner_params(const Scenario& s) {
  planner::PlannerParams p = s.planner;
  if (s.start_phase == StartPhase::kFollow) p.approach_altitude_m = start_follow_altitude(s);
  p.landing_gear_height_m = s.uav.landing_gear_height_m;
  p.flare_height_m = s.mission.flare_height_m;  // the guide slows where the mission flares
  p.pad_half_length_m = 0.5 * s.usv.pad.length_m;
  p.pad_half_width_m = 0.5 * s.usv.pad.width_m;
  switch (s.method) {
    case Method::kMpcFaa:
      p.faa = true;
      break;
    case Method::kMpcNoFaa:
      p.faa = false;
      break;
    case Method::kMpcNe:  // our planner idles; MpcNePilot plans (mpc_ne_pilot.hpp)
      p.faa = true;
      break;
  }
  return p;
}

mission::MissionParams mission_params(const Scenario& s) {
  mission::MissionParams m = s.mission;
  // The MPC-NE baseline sees only the tag (lost below ~1.3 m): it keeps MissionParams'
  // 1 m flare, or Descent's measurement timeout ends its landing before a lower flare.
  if (s.method == Method::kMpcNe) m.flare_height_m = mission::MissionParams{}.flare_height_m;
  if (s.start_phase == StartPhase::kFollow) {
    // No "start in Tracking" entry in the state machine: an approach altitude equal to
    // the start altitude lets it pass Get altitude and Approach in the first cycles.
    // The start altitude is h_t above the pad; the pad's still-water height is the
    // boat design's (usv::PadParams on the hydrostatic rest state).
    m.approach_altitude_m = start_follow_altitude(s);
  }
  return m;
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
