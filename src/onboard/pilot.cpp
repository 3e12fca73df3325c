/// @file
/// The shared cycle of the on-board pilots (pilot.hpp): the odometry, range and touchdown
/// inputs, the prediction schedule, the state machine's inputs, and the plan hand-over.
#include "deckland/onboard/pilot.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include "deckland/math/rotation.hpp"
#include "deckland/mpc/landing_mpc.hpp"

namespace deckland::onboard {

namespace {

void require(bool ok, const char* field, const char* expected, double got) {
  if (!ok) {
    throw std::invalid_argument(std::string("PilotParams.") + field + ": expected " + expected +
                                ", got " + std::to_string(got));
  }
}

const PilotParams& validated(const PilotParams& p) {
  p.validate();
  return p;
}

bool finite(const sensing::UavOdometry& m) {
  return std::isfinite(m.t_meas) && std::isfinite(m.t_arrival) && m.p_w_c.allFinite() &&
         m.euler_w_c.allFinite() && m.v_w_c.allFinite() && m.omega_c.allFinite() &&
         m.R_w_c.allFinite();
}

}  // namespace

std::string_view to_string(PlanInit::Mode m) {
  switch (m) {
    case PlanInit::Mode::kMeasured:
      return "measured";
    case PlanInit::Mode::kReferenceAttitude:
      return "reference_attitude";
    case PlanInit::Mode::kReference:
      return "reference";
  }
  return "unknown";
}

void PlanInit::validate() const {
  require(std::isfinite(reset_position_m) && reset_position_m >= 0.0, "plan_init.reset_position_m",
          "a distance >= 0", reset_position_m);
  require(std::isfinite(reset_velocity_mps) && reset_velocity_mps >= 0.0,
          "plan_init.reset_velocity_mps", "a speed >= 0", reset_velocity_mps);
  require(std::isfinite(reset_attitude_rad) && reset_attitude_rad >= 0.0,
          "plan_init.reset_attitude_rad", "an angle >= 0", reset_attitude_rad);
}

std::string_view to_string(AddStatus s) {
  switch (s) {
    case AddStatus::kAccepted:
      return "accepted";
    case AddStatus::kUnused:
      return "unused";
    case AddStatus::kRejected:
      return "rejected";
  }
  return "unknown";
}

std::string_view to_string(CycleStatus s) {
  switch (s) {
    case CycleStatus::kOk:
      return "ok";
    case CycleStatus::kNoOdometry:
      return "no_odometry";
    case CycleStatus::kInvalidTime:
      return "invalid_time";
    case CycleStatus::kTimeWentBackwards:
      return "time_went_backwards";
  }
  return "unknown";
}

void PilotParams::validate() const {
  mission.validate(landing);
  feasibility.validate();
  planner.validate();
  plan_init.validate();
  require(std::isfinite(cycle_rate_hz) && cycle_rate_hz > 0.0, "cycle_rate_hz", "a rate > 0",
          cycle_rate_hz);
  require(range_finder_position_c.allFinite(), "range_finder_position_c", "finite",
          range_finder_position_c.norm());
  require(std::isfinite(range_finder_noise_std_m) && range_finder_noise_std_m >= 0.0,
          "range_finder_noise_std_m", "a std >= 0", range_finder_noise_std_m);
}

Pilot::Pilot(const PilotParams& params)
    : params_(validated(params)),
      msm_(params.mission, params.landing),
      detector_(params.touchdown),
      n_slow_prediction_(std::max(
          1,
          static_cast<int>(std::lround(params.cycle_rate_hz / params.planner.navigation_rate_hz)))),
      dob_(params.disturbance, params.uav.mass_kg, params.uav.gravity_mps2) {}

AddStatus Pilot::add(const sensing::UavOdometry& m) {
  if (!m.valid || !finite(m)) {
    ++counters_.odometry_rejected;
    return AddStatus::kRejected;
  }
  odom_ = m;
  have_odom_ = true;
  // The observer needs the thrust of the same interval: a stale thrust (no sample for
  // longer than the observer's gap) restarts it instead.
  if (detector_.touchdown()) dob_.freeze();
  const bool thrust_fresh = std::abs(m.t_meas - t_thrust_) <= params_.disturbance.max_gap_s;
  dob_.update(m.t_meas, m.v_w_c, m.R_w_c, thrust_fresh ? thrust_n_ : kNaN);
  return AddStatus::kAccepted;
}

AddStatus Pilot::add(const RangeReturn& m) {
  if (!std::isfinite(m.t_s) || (m.valid && !std::isfinite(m.distance_m))) {
    return AddStatus::kRejected;
  }
  range_ = m;
  return AddStatus::kAccepted;
}

void Pilot::add(const TouchdownSample& s) {
  mission::TouchdownInput in;
  in.t_s = s.t_s;
  in.thrust_cmd_n = s.thrust_cmd_n;
  in.specific_force_z_mps2 = s.specific_force_z_mps2;
  in.range_m = range_.valid ? range_.distance_m : kNaN;
  detector_.update(in);
  if (std::isfinite(s.t_s) && std::isfinite(s.thrust_cmd_n)) {
    thrust_n_ = s.thrust_cmd_n;
    t_thrust_ = s.t_s;
  }
}

math::EulerState Pilot::uav_state() const {
  math::EulerState x;
  x.p_w = odom_.p_w_c;
  x.euler = odom_.euler_w_c;
  x.v_w = odom_.v_w_c;
  x.euler_rate = math::euler_rate_from_body_rate(odom_.euler_w_c, odom_.omega_c);
  return x;
}

double Pilot::cov_trace_at(double t_s) const {
  const double u = std::clamp((t_s - deck_pred_.t0_s) / mpc::kStepS, 0.0,
                              static_cast<double>(planner::kPredictionSamples - 1));
  const auto i = std::min(static_cast<std::size_t>(u), deck_pred_.pad.size() - 2);
  const double s = u - static_cast<double>(i);
  return (1 - s) * deck_pred_.position_cov_trace_m2[i] +
         s * deck_pred_.position_cov_trace_m2[i + 1];
}

bool Pilot::prediction_feasible() const {
  if (!deck_pred_.valid) return false;
  std::array<mission::PadPredictionSample, planner::kPredictionSamples> samples{};
  for (std::size_t i = 0; i < samples.size(); ++i) {
    samples[i].p_w_pad = deck_pred_.pad[i].p_w;
    samples[i].v_w_pad = deck_pred_.pad[i].v_w;
    samples[i].euler_pad = deck_pred_.pad[i].euler;
    samples[i].euler_rate_pad = deck_pred_.pad[i].euler_rate;
  }
  return mission::evaluate_feasibility(samples, mpc::kStepS, params_.feasibility).feasible();
}

const CycleOutput& Pilot::cycle(const CycleInput& in) {
  const auto t_start = std::chrono::steady_clock::now();
  const double cpu_start = thread_cpu_us();
  untimed_us_ = 0.0;
  run_cycle(in);
  out_.cycle_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t_start)
          .count() -
      untimed_us_;
  const double cpu_end = thread_cpu_us();
  out_.cycle_cpu_us = cpu_start >= 0.0 && cpu_end >= 0.0 ? cpu_end - cpu_start : kNaN;
  timings_.record(out_.phase, out_.solve_us, out_.cycle_us,
                  std::isfinite(out_.cycle_cpu_us) ? out_.cycle_cpu_us : -1.0);
  return out_;
}

void Pilot::run_cycle(const CycleInput& in) {
  out_.trajectory = nullptr;
  out_.solve_us = kNaN;
  out_.transitioned = false;
  const double t = in.t_s;
  if (!std::isfinite(t)) {
    out_.status = CycleStatus::kInvalidTime;
    return;
  }
  if (cycles_ > 0 && t < t_last_cycle_) {
    out_.status = CycleStatus::kTimeWentBackwards;
    return;
  }
  t_last_cycle_ = t;
  on_feed(t);
  // The prediction (20 covariance propagations of the USV filter) is refreshed every
  // cycle in FOLLOW and LANDING, at the 10 Hz planner rate otherwise; in between the state
  // machine reads the last one at the current time.
  const bool slow =
      msm_.phase() == mission::Phase::kNavigation || msm_.phase() == mission::Phase::kNone;
  if (!slow || cycles_ % n_slow_prediction_ == 0 || !deck_pred_.valid) {
    on_predict(t, deck_pred_);
  }
  ++cycles_;

  mission::MissionInput mi;
  mi.t_s = t;
  mi.landing_requested = in.landing_requested;
  mi.uav_flying = in.armed && have_odom_;
  const math::EulerState x = uav_state();
  if (have_odom_) {
    mi.p_w_uav = x.p_w;
    mi.v_w_uav = x.v_w;
  }
  mi.t_last_link_s = t_last_link_;
  mi.t_last_visual_s = t_last_visual_;
  if (deck_pred_.valid) {
    const math::EulerState pad = deck_pred_.at(t);
    mi.p_w_pad = pad.p_w;
    mi.v_w_pad = pad.v_w;
    if (have_odom_) {
      const double g = params_.planner.landing_gear_height_m;
      mi.height_above_deck_m = planner::feet_height_above_deck(x, pad, g) + g;
    }
  }
  complete_mission_input(t, mi);
  mi.touchdown_detected = detector_.touchdown();
  mi.touchdown_suspected = !detector_.touchdown() && std::isfinite(detector_.candidate_since_s());
  const mission::MissionOutput mo = msm_.update(mi);
  out_.status = CycleStatus::kOk;
  out_.state = msm_.state();
  out_.phase = msm_.phase();
  out_.transitioned = mo.transitioned;
  out_.event = mo.event;
  out_.deck_prediction_valid = deck_pred_.valid;

  if (!have_odom_) {
    out_.status = CycleStatus::kNoOdometry;
    out_.plan = plan_summary();
    return;
  }
  if (out_.state == mission::State::kAborted) {
    hold(t, x, mo.transitioned || std::isnan(hold_t0_));
    out_.plan = plan_summary();
    return;
  }
  planner::UavPlanState ps;
  ps.t_s = t;
  ps.x = x;
  const PlanStep step = on_plan(ps, out_.state);
  if (hand_over(step)) {
    out_.trajectory = step.trajectory;
    out_.solve_us = step.solve_us;
    out_.disturbance_accel_w = step.disturbance_w;
  }
  out_.plan = plan_summary();
}

bool Pilot::hand_over(const PlanStep& step) {
  PilotCounters& c = counters_;
  switch (step.status) {
    case planner::PlanStatus::kPlanned:
    case planner::PlanStatus::kFallback:
      break;
    case planner::PlanStatus::kNoPrediction:
      ++c.plan_no_prediction;
      return false;
    case planner::PlanStatus::kInvalidInput:
      ++c.plan_invalid_input;
      return false;
    case planner::PlanStatus::kNotDue:
    case planner::PlanStatus::kNotPlanning:
      return false;
  }
  ++c.plans;
  if (step.status == planner::PlanStatus::kFallback) ++c.plan_fallbacks;
  c.max_qp_iterations = std::max(c.max_qp_iterations, step.qp_iterations);
  if (step.max_slack > 1e-6) ++c.softened_plans;
  // The host's tracker gets only what the pilot's own accepted: a plan it refuses (a
  // non-finite sample from a finite but absurd state, non-increasing or stale times) is
  // counted and not handed over, and the host keeps flying the last accepted one.
  if (tracker_.set_trajectory(*step.trajectory) != control::TrajectoryAccept::kAccepted) {
    ++c.trajectories_rejected;
    return false;
  }
  last_plan_ = *step.trajectory;
  return true;
}

void Pilot::hold(double t_s, const math::EulerState& x, bool entered) {
  const mission::MissionParams& m = params_.mission;
  if (entered) {
    hold_t0_ = t_s;
    hold_start_w_ = x.p_w;
    hold_z_ = std::max(x.p_w.z(), m.min_altitude_m + m.climb_margin_m);
    hold_heading_ = x.euler.z();
  } else if ((cycles_ - 1) % n_slow_prediction_ != 0) {
    return;
  }
  const double v_climb = params_.planner.climb_speed_mps;
  hold_.size = mpc::kHorizon;
  for (int k = 0; k < mpc::kHorizon; ++k) {
    mpc::TrajectorySample& s = hold_.samples[static_cast<std::size_t>(k)];
    s = mpc::TrajectorySample{};
    s.t = t_s + k * mpc::kStepS;
    const double climbed = hold_start_w_.z() + v_climb * (s.t - hold_t0_);
    const bool climbing = climbed < hold_z_;
    s.p_w = Eigen::Vector3d(hold_start_w_.x(), hold_start_w_.y(), climbing ? climbed : hold_z_);
    s.v_w = Eigen::Vector3d(0.0, 0.0, climbing ? v_climb : 0.0);
    s.euler = Eigen::Vector3d(0.0, 0.0, hold_heading_);
    s.heading = hold_heading_;
  }
  if (tracker_.set_trajectory(hold_) != control::TrajectoryAccept::kAccepted) {
    ++counters_.trajectories_rejected;
    return;
  }
  last_plan_ = hold_;
  out_.trajectory = &hold_;
  out_.disturbance_accel_w.setZero();
}

PilotCounters Pilot::counters() const {
  PilotCounters c = counters_;
  add_estimator_counters(c);
  return c;
}

}  // namespace deckland::onboard
