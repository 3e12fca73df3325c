#include "deckland/sim/pilot_setup.hpp"

#include <algorithm>
#include <memory>
#include <utility>

#include "deckland/sim/pilot_port.hpp"

#include "world_setup.hpp"

namespace deckland::sim {

namespace {

/// The touchdown detector with the UAV's mass and motor lag, and the range finder's
/// reading when standing on the deck.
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

}  // namespace

onboard::PilotParams pilot_params(const Scenario& s) {
  onboard::PilotParams p;
  p.landing = s.landing;
  p.mission = s.mission;
  p.touchdown = touchdown_params(s);
  p.feasibility = s.feasibility;
  p.planner = s.planner;
  p.mpc = s.mpc;
  p.uav = s.uav;
  p.plan_init = s.plan_init;
  p.cycle_rate_hz = s.rates.mission_hz;
  p.range_finder_position_c = s.range_finder.position_c;
  p.range_finder_noise_std_m = s.range_finder.noise_std_m;
  p.disturbance = s.disturbance_observer;

  planner::PlannerParams& pl = p.planner;
  pl.landing_gear_height_m = s.uav.landing_gear_height_m;
  pl.pad_half_length_m = 0.5 * s.usv.pad.length_m;
  pl.pad_half_width_m = 0.5 * s.usv.pad.width_m;
  pl.faa = s.method != Method::kMpcNoFaa;
  if (s.start_phase == StartPhase::kFollow) {
    // No "start in Tracking" entry in the state machine: an approach altitude equal to
    // the start altitude lets it pass Get altitude and Approach in the first cycles.
    // The start altitude is h_t above the pad; the pad's still-water height is the
    // boat design's (usv::PadParams on the hydrostatic rest state).
    p.landing.approach_altitude_m = detail::start_follow_altitude(s);
  }
  return p;
}

onboard::FaaPilotParams faa_pilot_params(const Scenario& s) {
  onboard::FaaPilotParams f;
  f.pilot = pilot_params(s);
  f.estimator = s.run_estimator_params();
  f.use_range_finder = s.estimator_uses_range_finder;
  f.identification_on_worker = s.identification_on_worker;
  f.identification = s.identification;
  f.touchdown_timing = s.touchdown_timing;
  return f;
}

onboard::NePilotParams ne_pilot_params(const Scenario& s) {
  onboard::NePilotParams n;
  n.pilot = pilot_params(s);
  n.deck = s.mpc_ne.deck;
  n.planner = s.mpc_ne.planner;
  n.integration = s.mpc_ne.integration;
  return n;
}

mission::LandingProfile flown_landing_profile(const Scenario& s) {
  const onboard::PilotParams p = pilot_params(s);
  return s.method == Method::kMpcNe ? onboard::NePilot::adapted(p).landing : p.landing;
}

std::unique_ptr<onboard::Pilot> make_pilot(const Scenario& s) {
  switch (s.method) {
    case Method::kMpcFaa:
    case Method::kMpcNoFaa:
      return std::make_unique<onboard::FaaPilot>(faa_pilot_params(s));
    case Method::kMpcNe:
      return std::make_unique<onboard::NePilot>(ne_pilot_params(s));
  }
  return nullptr;
}

LocalPilotPort::LocalPilotPort(std::unique_ptr<onboard::Pilot> pilot) : pilot_(std::move(pilot)) {}

std::unique_ptr<PilotPort> make_pilot_port(const Scenario& s) {
  return std::make_unique<LocalPilotPort>(make_pilot(s));
}

}  // namespace deckland::sim
