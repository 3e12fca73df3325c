/// @file
/// The MPC-NE baseline on board (ne_pilot.hpp).
#include "deckland/onboard/ne_pilot.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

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

void NeIntegrationParams::validate() const {
  if (!(min_observation_s >= 0.0) || !std::isfinite(min_observation_s)) {
    throw std::invalid_argument(
        "NeIntegrationParams.min_observation_s: expected a time >= 0, got " +
        std::to_string(min_observation_s));
  }
  if (!(tag_loss_bridge_s >= 0.0) || !std::isfinite(tag_loss_bridge_s)) {
    throw std::invalid_argument(
        "NeIntegrationParams.tag_loss_bridge_s: expected a time >= 0, got " +
        std::to_string(tag_loss_bridge_s));
  }
}

NePilot::NePilot(const NePilotParams& params)
    : Pilot(adapted(params.pilot)),
      integration_((params.integration.validate(), params.integration)),
      est_(params.deck),
      planner_(planner_params(params)) {}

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
  const double t_tag = est_.last_measurement_time();  // NaN before the first detection
  in.t_last_visual_s =
      std::isnan(t_tag) ? t_tag : std::min(t_s, t_tag + integration_.tag_loss_bridge_s);
  const double span_s =
      est_.buffer_size() / est_.params().spectrum.sample_rate_hz;  // tag data in the buffer
  in.prediction_feasible = est_.identified() && span_s >= integration_.min_observation_s - 1e-9;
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
