#include "deckland/sim/mpc_ne_pilot.hpp"

#include "deckland/sim/plan_handover.hpp"

#include <algorithm>
#include <stdexcept>

#include "deckland/sim/world.hpp"

namespace deckland::sim {
namespace {

using mission::State;

const Scenario& checked(const Scenario& s) {
  if (s.start_phase != StartPhase::kFollow) {
    throw std::invalid_argument(
        "Scenario.start_phase: method mpc-ne needs start_phase follow (MPC-NE sees the boat "
        "only through the AprilTag and cannot approach it, paper 5.6)");
  }
  return s;
}

}  // namespace

baseline::MpcNePlannerParams MpcNePilot::planner_params(const Scenario& s) {
  baseline::MpcNePlannerParams p = s.mpc_ne.planner;
  p.tracking_altitude_m = s.mission.tracking_altitude_m;
  p.follow_rate_hz = s.planner.follow_rate_hz;
  p.landing_gear_height_m = s.uav.landing_gear_height_m;
  p.touchdown_press_m = s.planner.flare_floor_m;
  return p;
}

MpcNePilot::MpcNePilot(const Scenario& s)
    : est_(checked(s).mpc_ne.deck), planner_(planner_params(s)) {}

bool MpcNePilot::add(const sensing::AprilTagMeasurement& tag) {
  const baseline::TagUse use = est_.add(tag);
  const bool ok = use == baseline::TagUse::kUsed || use == baseline::TagUse::kStarted;
  if (ok) {
    ++tags_used_;
  } else {
    ++tags_rejected_;
  }
  return ok;
}

void MpcNePilot::predict(double t0_s, planner::DeckPrediction& out) const {
  est_.predict(t0_s, out);
}

void MpcNePilot::adapt_mission_input(double t_s, mission::MissionInput& in) const {
  in.t_last_link_s = t_s;
  in.t_last_visual_s = est_.last_measurement_time();
  in.prediction_feasible = est_.identified();
  in.pad_position_cov_trace_m2 = 0.0;
}

State MpcNePilot::planner_state(State s) {
  return mission::phase_of(s) == mission::Phase::kNavigation ? State::kTracking : s;
}

bool MpcNePilot::due(double t_s, State state) const {
  const State ps = planner_state(state);
  return baseline::MpcNePlanner::plans_in(ps) && planner_.due(t_s, ps);
}

const baseline::MpcNePlanOutput& MpcNePilot::plan(const planner::UavPlanState& uav, State state,
                                                  const planner::DeckPrediction& deck,
                                                  control::FlightController& controller,
                                                  RunCounters& c, mpc::Trajectory& last_plan) {
  const baseline::MpcNePlanOutput& out = planner_.update(uav, planner_state(state), deck);
  hand_over_plan({out.status, out.qp_iterations, planner_.mpc().last().max_slack, &out.trajectory},
                 controller, c, last_plan);
  return out;
}

}  // namespace deckland::sim
