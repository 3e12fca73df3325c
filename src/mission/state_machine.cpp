#include "deckland/mission/state_machine.hpp"

#include <cmath>

namespace deckland::mission {

namespace {

/// A timestamp stamped slightly after the update time still counts as fresh (clock
/// rounding between the caller's sensors and its loop) [s].
constexpr double kClockSlackS = 1e-6;

/// Hold times compare differences of sampled times (k * dt); allow for their rounding [s].
constexpr double kHoldEpsS = 1e-9;

/// True if a message stamped t_last is at most timeout_s old at time t. NaN t_last
/// means "never received"; a stamp from the future (beyond the slack) is not trusted.
bool fresh(double t, double t_last, double timeout_s) {
  if (!std::isfinite(t_last)) return false;
  const double age = t - t_last;
  return age >= -kClockSlackS && age <= timeout_s;
}

bool is_landing(State s) {
  return phase_of(s) == Phase::kLanding;
}

}  // namespace

// ---------------------------------------------------------------------------------------
void EventLog::push(const MissionEvent& e) {
  buf_[total_ % kCapacity] = e;
  ++total_;
}

const MissionEvent& EventLog::operator[](std::size_t i) const {
  const std::size_t oldest = total_ <= kCapacity ? 0 : total_ % kCapacity;
  return buf_[(oldest + i) % kCapacity];
}

// ---------------------------------------------------------------------------------------
MissionStateMachine::MissionStateMachine(const MissionParams& params, const LandingProfile& profile)
    : params_(params), profile_(profile) {
  params_.validate(profile_);
}

void MissionStateMachine::reset() {
  state_ = State::kIdle;
  t_last_ = detail::kNaN;
  t_state_entry_ = detail::kNaN;
  t_mission_start_ = detail::kNaN;
  aborted_landings_ = 0;
  stable_since_ = not_stable_since_ = landing_ok_since_ = landing_fail_since_ = pad_miss_since_ =
      search_since_ = detail::kNaN;
  guards_ = GuardStatus{};
  log_.clear();
}

bool MissionStateMachine::held(bool cond, double t, double hold_s, double& since) {
  if (!cond) {
    since = detail::kNaN;
    return false;
  }
  if (std::isnan(since)) since = t;
  return t - since >= hold_s - kHoldEpsS;
}

void MissionStateMachine::evaluate_guards(const MissionInput& in) {
  const MissionParams& p = params_;
  GuardStatus& g = guards_;
  const double t = in.t_s;
  const double z = in.p_w_uav.z();
  // NaN propagates through every expression below, and every comparison with NaN is
  // false: a guard built from "<" on a NaN input is never met.
  g.horizontal_distance_m = (in.p_w_uav - in.p_w_pad).head<2>().norm();
  g.height_above_deck_m = std::isfinite(in.height_above_deck_m) ? in.height_above_deck_m
                                                                : in.p_w_uav.z() - in.p_w_pad.z();
  const double v_rel_xy = (in.v_w_uav - in.v_w_pad).head<2>().norm();
  const double d = g.horizontal_distance_m;
  const double h = g.height_above_deck_m;

  g.link_fresh = fresh(t, in.t_last_link_s, p.link_timeout_s);
  g.uav_ready = in.landing_requested && in.uav_flying && g.link_fresh;
  g.altitude_reached = std::abs(z - profile_.approach_altitude_m) < p.altitude_tolerance_m;
  g.usv_visible = fresh(t, in.t_last_visual_s, p.visual_acquire_timeout_s);
  g.usv_followable = fresh(t, in.t_last_visual_s, p.follow_visual_timeout_s);
  g.stable_above = d < p.stable_radius_m &&
                   std::abs(h - profile_.tracking_altitude_m) < p.stable_height_tolerance_m &&
                   v_rel_xy < p.stable_speed_mps;
  g.pad_close = d < p.landing_radius_m;
  g.prediction_feasible = in.prediction_feasible;
  g.covariance_ok = in.pad_position_cov_trace_m2 < p.covariance_trace_max_m2;
  g.landing_conditions = g.pad_close && g.prediction_feasible && g.covariance_ok;
  g.flare_height_reached = h < profile_.flare_height_m;
  g.touchdown = in.touchdown_detected;
  g.touchdown_suspected = in.touchdown_suspected && !in.touchdown_detected;
  g.over_pad = d < p.over_pad_radius_m;
  g.below_min_altitude = z < p.min_altitude_m;
  g.stable_above_held = false;
  g.landing_conditions_held = false;
}

MissionStateMachine::Target MissionStateMachine::follow_lost_target(double z) const {
  // Fig. 3 cascade: "USV visible" NO -> "altitude reached"? YES -> Approach, NO -> "UAV
  // ready"? YES -> Get altitude, NO -> Idle. "Reached" here uses the exit tolerance.
  if (std::abs(z - profile_.approach_altitude_m) <= params_.altitude_exit_tolerance_m) {
    return {State::kApproach, Reason::kUsvLost};
  }
  if (guards_.uav_ready) return {State::kGetAltitude, Reason::kUsvLost};
  return {State::kIdle, Reason::kUavNotReady};
}

bool MissionStateMachine::evaluate_transition(const MissionInput& in, Target& target) {
  const MissionParams& p = params_;
  GuardStatus& g = guards_;
  const double t = in.t_s;
  const double z = in.p_w_uav.z();
  const double d = g.horizontal_distance_m;
  const double h = g.height_above_deck_m;
  auto go = [&target](State to, Reason why) {
    target = {to, why};
    return true;
  };

  if (is_terminal(state_)) return false;
  if (state_ != State::kIdle && !in.landing_requested) {
    return go(State::kIdle, Reason::kLandingCancelled);
  }
  if (state_ != State::kIdle && t - t_mission_start_ > p.mission_timeout_s) {
    return go(State::kAborted, Reason::kMissionTimeout);
  }
  if (state_ == State::kFlare && g.touchdown) return go(State::kLanded, Reason::kTouchdown);

  // Minimum-altitude guard. Get altitude already climbs to h_a > min_altitude_m; Climb is
  // the guard's own state; over the pad, Descent and Flare are meant to go low.
  const bool guarded = state_ == State::kApproach || state_ == State::kTracking ||
                       state_ == State::kTrackingStable ||
                       ((state_ == State::kDescent || state_ == State::kFlare) && !g.over_pad);
  if (guarded && g.below_min_altitude) return go(State::kClimb, Reason::kBelowMinAltitude);

  switch (state_) {
    case State::kIdle:
      if (g.uav_ready) return go(State::kGetAltitude, Reason::kUavReady);
      return false;

    case State::kGetAltitude:
      if (!g.uav_ready) return go(State::kIdle, Reason::kUavNotReady);
      if (g.altitude_reached) return go(State::kApproach, Reason::kAltitudeReached);
      return false;

    case State::kApproach:
      if (g.usv_visible) return go(State::kTracking, Reason::kUsvVisible);
      if (held(d < p.usv_search_radius_m, t, p.usv_search_timeout_s, search_since_) &&
          !fresh(t, in.t_last_visual_s, p.usv_search_timeout_s)) {
        return go(State::kAborted, Reason::kUsvNotFound);
      }
      if (!(std::abs(z - profile_.approach_altitude_m) <= p.altitude_exit_tolerance_m)) {
        return g.uav_ready ? go(State::kGetAltitude, Reason::kAltitudeLost)
                           : go(State::kIdle, Reason::kUavNotReady);
      }
      // The approach target comes over the link: without it, hand back (Idle).
      if (!g.uav_ready) return go(State::kIdle, Reason::kUavNotReady);
      return false;

    case State::kTracking:
      if (!g.usv_followable) {
        target = follow_lost_target(z);
        return true;
      }
      g.stable_above_held = held(g.stable_above, t, p.stable_hold_s, stable_since_);
      if (g.stable_above_held) return go(State::kTrackingStable, Reason::kStableAbove);
      return false;

    case State::kTrackingStable: {
      if (!g.usv_followable) {
        target = follow_lost_target(z);
        return true;
      }
      const double v_rel_xy = (in.v_w_uav - in.v_w_pad).head<2>().norm();
      const bool still_stable =
          d <= p.stable_exit_radius_m &&
          std::abs(h - profile_.tracking_altitude_m) <= p.stable_height_exit_tolerance_m &&
          v_rel_xy <= p.stable_exit_speed_mps;
      if (held(!still_stable, t, p.stable_exit_debounce_s, not_stable_since_)) {
        return go(State::kTracking, Reason::kNotStableAbove);
      }
      g.landing_conditions_held =
          held(g.landing_conditions, t, p.landing_hold_s, landing_ok_since_);
      if (g.landing_conditions_held) return go(State::kDescent, Reason::kLandingConditions);
      return false;
    }

    case State::kDescent: {
      if (!fresh(t, in.t_last_visual_s, p.descent_measurement_timeout_s)) {
        return go(State::kTracking, Reason::kMeasurementTimeout);
      }
      // Exit thresholds (hysteresis); NaN counts as failing.
      const bool pad_far = !(d <= p.landing_exit_radius_m);
      const bool infeasible = !in.prediction_feasible;
      const bool cov_bad = !(in.pad_position_cov_trace_m2 <= p.covariance_trace_exit_m2);
      const bool any_fail = pad_far || infeasible || cov_bad;
      if (held(any_fail, t, p.landing_fail_debounce_s, landing_fail_since_)) {
        const Reason why = pad_far      ? Reason::kPadTooFar
                           : infeasible ? Reason::kPredictionInfeasible
                                        : Reason::kCovarianceTooLarge;
        return go(State::kTracking, why);
      }
      if (!any_fail && g.flare_height_reached) {
        return go(State::kFlare, Reason::kFlareHeightReached);
      }
      return false;
    }

    case State::kFlare: {
      // Feet probably on the deck: no fallback until the detector decides (at most its
      // persistence time).
      if (g.touchdown_suspected) return false;
      if (!fresh(t, in.t_last_visual_s, p.flare_measurement_timeout_s)) {
        return go(State::kTracking, Reason::kPadLost);
      }
      const bool missed = !(d <= p.flare_miss_radius_m) && !(h > p.flare_miss_height_m);
      if (held(missed, t, p.landing_fail_debounce_s, pad_miss_since_)) {
        return go(State::kTracking, Reason::kPadMissed);
      }
      // Below the cameras' view the pad is predicted: when that prediction grows uncertain
      // (the boat's GNSS and IMU lost or too late), "pad missed" measures against an estimate
      // that is itself wrong, so the covariance bound of the descent holds here too.
      if (held(!(in.pad_position_cov_trace_m2 <= p.covariance_trace_exit_m2), t,
               p.landing_fail_debounce_s, landing_fail_since_)) {
        return go(State::kTracking, Reason::kCovarianceTooLarge);
      }
      if (h > p.flare_exit_height_m) return go(State::kDescent, Reason::kAboveFlareHeight);
      return false;
    }

    case State::kClimb:
      if (!(z >= p.min_altitude_m + p.climb_margin_m)) return false;
      if (g.usv_followable) return go(State::kTracking, Reason::kSafeAltitudeRegained);
      if (g.uav_ready) return go(State::kGetAltitude, Reason::kSafeAltitudeRegained);
      return go(State::kIdle, Reason::kUavNotReady);

    case State::kLanded:
    case State::kAborted:
      break;
  }
  return false;
}

MissionOutput MissionStateMachine::update(const MissionInput& in) {
  MissionOutput out;
  out.state = state_;
  out.phase = phase_of(state_);
  if (!std::isfinite(in.t_s)) {
    out.status = UpdateStatus::kInvalidTime;
    return out;
  }
  if (std::isfinite(t_last_) && in.t_s < t_last_) {
    out.status = UpdateStatus::kTimeWentBackwards;
    return out;
  }
  t_last_ = in.t_s;
  if (std::isnan(t_state_entry_)) t_state_entry_ = in.t_s;

  evaluate_guards(in);
  Target target{state_, Reason::kUavReady};
  if (!evaluate_transition(in, target)) return out;

  // A LANDING -> FOLLOW (or -> Climb) fallback is an aborted landing (DESIGN.md §10).
  if (is_landing(state_) && (target.to == State::kTracking || target.to == State::kClimb)) {
    ++aborted_landings_;
    if (aborted_landings_ > params_.max_aborted_landings) {
      target = {State::kAborted, Reason::kTooManyAbortedLandings};
    }
  }
  if (state_ == State::kIdle && std::isnan(t_mission_start_)) t_mission_start_ = in.t_s;

  MissionEvent e;
  e.t_s = in.t_s;
  e.from = state_;
  e.to = target.to;
  e.reason = target.reason;
  e.aborted_landings = aborted_landings_;
  log_.push(e);

  state_ = target.to;
  t_state_entry_ = in.t_s;
  stable_since_ = not_stable_since_ = landing_ok_since_ = landing_fail_since_ = pad_miss_since_ =
      search_since_ = detail::kNaN;

  out.state = state_;
  out.phase = phase_of(state_);
  out.transitioned = true;
  out.event = e;
  return out;
}

}  // namespace deckland::mission
