/// @file
/// The MPC-NE baseline on board (ne_pilot.hpp).
#include "deckland/onboard/ne_pilot.hpp"

#include <chrono>

namespace deckland::onboard {

using mission::State;

baseline::MpcNePlannerParams NePilot::planner_params(const NePilotParams& p) {
  baseline::MpcNePlannerParams n = p.planner;
  n.tracking_altitude_m = p.pilot.landing.tracking_altitude_m;
  n.follow_rate_hz = p.pilot.planner.follow_rate_hz;
  n.landing_gear_height_m = p.pilot.planner.landing_gear_height_m;
  n.touchdown_press_m = p.pilot.planner.flare_floor_m;
  return n;
}

PilotParams NePilot::adapted(const PilotParams& p) {
  PilotParams a = p;
  a.landing.flare_height_m = kFlareHeight_m;
  return a;
}

NePilot::NePilot(const NePilotParams& params)
    : Pilot(adapted(params.pilot)), est_(params.deck), planner_(planner_params(params)) {}

AddStatus NePilot::on_add(const sensing::UsvGnssMeasurement& /*m*/) {
  return AddStatus::kUnused;
}

AddStatus NePilot::on_add(const sensing::UsvImuMeasurement& /*m*/) {
  return AddStatus::kUnused;
}

AddStatus NePilot::on_add(const sensing::UvdarMeasurement& /*m*/) {
  return AddStatus::kUnused;
}

AddStatus NePilot::on_add(const sensing::AprilTagMeasurement& m) {
  const baseline::TagUse use = est_.add(m);
  if (use == baseline::TagUse::kUsed || use == baseline::TagUse::kStarted) {
    ++tags_used_;
    note_visual(m.t_arrival);
    ++own_counters().apriltag_valid;
    return AddStatus::kAccepted;
  }
  ++tags_rejected_;
  return AddStatus::kRejected;
}

void NePilot::on_feed(double /*t_s*/) {}  // the tag filter updates at add()

void NePilot::on_predict(double t_s, planner::DeckPrediction& out) {
  est_.predict(t_s, out);
}

void NePilot::complete_mission_input(double t_s, mission::MissionInput& in) const {
  in.t_last_link_s = t_s;
  in.t_last_visual_s = est_.last_measurement_time();
  in.prediction_feasible = est_.identified();
  in.pad_position_cov_trace_m2 = 0.0;
}

State NePilot::planner_state(State s) {
  return mission::phase_of(s) == mission::Phase::kNavigation ? State::kTracking : s;
}

Pilot::PlanStep NePilot::on_plan(const planner::UavPlanState& x, State state) {
  const auto t_solve = std::chrono::steady_clock::now();
  const baseline::MpcNePlanOutput& out =
      planner_.update(x, planner_state(state), deck_prediction());
  const double solve_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t_solve).count();
  return PlanStep{out.status, out.qp_iterations, planner_.mpc().last().max_slack, &out.trajectory,
                  solve_us};
}

PlanSummary NePilot::plan_summary() const {
  PlanSummary s;
  s.status = planner_.last().status;
  s.d_to_deck_m = planner_.last().feet_height_above_deck_m;
  return s;
}

void NePilot::add_estimator_counters(PilotCounters& c) const {
  c.wave_identifications = est_.fft_count();
  c.estimator_accepted = tags_used_;
  c.estimator_add_rejected = tags_rejected_;
}

}  // namespace deckland::onboard
