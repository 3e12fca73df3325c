/// @file
/// The world's contacts (deck, water, hull), the ground-truth touchdown metrics and the
/// success criterion (DESIGN.md §10), the end of the run, and the trace rows.
#include "world_impl.hpp"

#include <algorithm>
#include <cmath>

#include "deckland/math/rotation.hpp"
#include "world_setup.hpp"

namespace deckland::sim {

using detail::kRadToDeg;

void World::Impl::check_contact() {
  bool deck_now = false, water_now = false;
  for (const FootContact& f : uav.contact().feet) {
    deck_now = deck_now || f.surface == SurfaceKind::kDeck;
    water_now = water_now || f.surface == SurfaceKind::kWater;
  }
  water_now = water_now && sc.success.forbid_water_contact;
  const bool hull_now = sc.success.forbid_hull_contact &&
                        hull_box.touched(uav.foot_positions_w(), uav.state().p_w, surfaces);
  if (deck_contact_done) {
    // Judged to the end: the run stops once the landing has settled or failed for good.
    if (post_judge.add(post_contact_sample(hull_now, water_now))) {
      result.outcome = judged_outcome();
      finish();
    }
    return;
  }
  // Before a deck contact, a forbidden water or hull contact ends the run at once.
  if (water_now) {
    end_on_contact("water", Outcome::kWaterContact);
    return;
  }
  if (hull_now) {
    end_on_contact("hull", Outcome::kHullContact);
    return;
  }
  if (!deck_now) return;
  deck_contact_done = true;
  if (std::isnan(result.first_contact_time_s)) {
    result.first_contact_time_s = t;
    result.first_contact_surface = "deck";
  }
  result.touchdown = true;
  compute_metrics(uav.state(), t);
  result.touchdown_outcome = result.outcome;
  post_judge.start(post_contact_sample(hull_now, water_now));
  t_end_limit = std::min(t_end_limit, t + sc.max_after_contact_s);
}

PostContactSample World::Impl::post_contact_sample(bool hull_now, bool water_now) const {
  return make_post_contact_sample(t, uav.state(), uav.foot_positions_w(), uav.contact(),
                                  surfaces.deck_plane(), rotor_cmd.armed, sc.uav.omega_min_radps,
                                  hull_now, water_now);
}

Outcome World::Impl::judged_outcome() const {
  if (result.touchdown_outcome != Outcome::kSuccess) return result.touchdown_outcome;
  const PostContactRecord& r = post_judge.record();
  switch (r.first_event) {
    case kPostBounced:
      return Outcome::kBounced;
    case kPostTippedOver:
      return Outcome::kTippedOver;
    case kPostSlidOff:
      return Outcome::kSlidOff;
    case kPostHullContact:
      return Outcome::kHullContact;
    case kPostWaterContact:
      return Outcome::kWaterContact;
    default:
      break;
  }
  return r.settled ? Outcome::kSuccess : Outcome::kNotSettled;
}

void World::Impl::end_on_contact(std::string_view surface, Outcome o) {
  result.first_contact_time_s = t;
  result.first_contact_surface = surface;
  result.outcome = o;
  result.metrics.total_time_s = t;
  finish();
}

void World::Impl::compute_metrics(const UavBodyState& s, double tc) {
  const PadInterpolator::Sample pad = pad_track.at(tc);
  const Eigen::Vector3d& p_pad = pad.p_w_pad;
  const Eigen::Matrix3d& R_pad = pad.R_w_pad;
  const Eigen::Vector3d& v_pad = pad.v_w_pad;
  const Eigen::Vector3d& w_pad = pad.omega_w;
  LandingMetrics& m = result.metrics;
  const Eigen::Vector3d r_p = R_pad.transpose() * (s.p_w - p_pad);
  m.position_error_m = std::hypot(r_p.x(), r_p.y());
  m.touchdown_x_pad_m = r_p.x();
  m.touchdown_y_pad_m = r_p.y();
  const Eigen::Vector3d v_deck = v_pad + w_pad.cross(s.p_w - p_pad);
  const Eigen::Vector3d v_rel_p = R_pad.transpose() * (s.v_w - v_deck);
  m.horizontal_velocity_error_mps = std::hypot(v_rel_p.x(), v_rel_p.y());
  m.vertical_impact_velocity_mps = -v_rel_p.z();
  const Eigen::Vector3d e_uav = math::euler_from_rotation(s.R_w_b());
  const Eigen::Vector3d e_pad = math::euler_from_rotation(R_pad);
  m.roll_error_deg = math::wrap_angle(e_uav.x() - e_pad.x()) * kRadToDeg;
  m.pitch_error_deg = math::wrap_angle(e_uav.y() - e_pad.y()) * kRadToDeg;
  m.yaw_error_deg = math::wrap_angle(e_uav.z() - e_pad.z()) * kRadToDeg;
  m.landing_duration_s = tc - t_last_descent;  // NaN without a Descent
  m.total_time_s = tc;
  if (const planner::DeckPrediction& deck_pred = pilot->deck_prediction(); deck_pred.valid) {
    result.pad_estimate_error_w = deck_pred.at(tc).p_w - p_pad;
  }
  const SuccessCriteria& sc_ = sc.success;
  if (!inside_pad(r_p, sc_.pad_margin_m)) {
    result.outcome = Outcome::kOutsidePad;
  } else if (!(m.vertical_impact_velocity_mps <= sc_.max_vertical_impact_mps)) {
    result.outcome = Outcome::kImpactTooFast;
  } else if (!(std::abs(m.roll_error_deg) <= sc_.max_roll_error_deg)) {
    result.outcome = Outcome::kRollError;
  } else if (!(std::abs(m.pitch_error_deg) <= sc_.max_pitch_error_deg)) {
    result.outcome = Outcome::kPitchError;
  } else {
    result.outcome = Outcome::kSuccess;
  }
}

Outcome World::Impl::outcome_without_contact() const {
  if (!aborted) return Outcome::kTimeLimit;
  // The hold is safe when nothing was touched (a contact ends the run before this) and the
  // UAV is above the minimum altitude at its end (ground truth).
  return uav.state().p_w.z() >= sc.mission.min_altitude_m ? Outcome::kSafeAbort : Outcome::kAborted;
}

void World::Impl::diverged() {
  // After a touchdown that failed its criteria the landing had already failed; otherwise the
  // landing was not judged to its end.
  if (!deck_contact_done || result.touchdown_outcome == Outcome::kSuccess) {
    result.outcome = Outcome::kDiverged;
  }
  finish();
}

void World::Impl::finish() {
  if (finished) return;
  finished = true;
  result.end_time_s = t;
  result.final_state = pilot->state();
  result.metrics.aborted_landings = pilot->aborted_landings();
  if (!result.touchdown && std::isnan(result.metrics.total_time_s)) {
    result.metrics.total_time_s = t;
  }
  result.success = result.touchdown && result.outcome == Outcome::kSuccess;
  RunCounters& c = result.counters;
  static_cast<onboard::PilotCounters&>(c) = pilot->counters();
  c.link_sent = static_cast<long>(link.sent());
  c.link_lost = static_cast<long>(link.lost());
  c.fault_dropped = fault_dropped;
  result.faults = faults.records();
  result.timings = pilot->timings();
  result.post_contact = post_judge.record();
  c.queue_overflows =
      static_cast<long>(gnss_q.overflows() + imu_q.overflows() + odom_q.overflows() +
                        tag_q.overflows() + uvdar_q.overflows());
}

void World::Impl::trace(TraceSink& sink) {
  row.t_s = t;
  row.uav = uav_truth_state();
  row.deck = pad_truth_at(t);
  const planner::DeckPrediction& deck_pred = pilot->deck_prediction();
  if (deck_pred.valid) {
    row.pad_estimate = deck_pred.pad[0];
    row.pad_cov_trace_m2 = deck_pred.position_cov_trace_m2[0];
  } else {
    row.pad_estimate = math::EulerState::from_vector(math::Vector12::Constant(kNaN));
    row.pad_cov_trace_m2 = kNaN;
  }
  const control::Reference& r = controller.reference();
  row.ref_p_w = r.p_w;
  row.ref_v_w = r.v_w;
  row.ref_a_w = r.a_w;
  row.ref_heading_rad = r.heading_rad;
  row.state = pilot->state();
  row.phase = pilot->phase();
  const onboard::PlanSummary& plan = pilot->last_plan();
  row.plan_status = plan.status;
  row.mpc_status = plan.mpc_status;
  row.mpc_iterations = plan.iterations;
  row.d_to_deck_m = plan.d_to_deck_m;
  row.thrust_cmd_n = rotor_cmd.armed ? controller.command().allocation.achieved.thrust_n : 0.0;
  row.feet_in_contact = uav.contact().feet_in_contact;
  row.t_last_visual_s = pilot->t_last_visual_s();
  row.t_last_link_s = pilot->t_last_link_s();
  row.touchdown_detected = pilot->touchdown_detected();
  row.rotor_omega_radps = uav.state().rotor_omega_radps;
  row.solve_us = solve_us_pending;
  solve_us_pending = kNaN;
  sink.row(row);
}

}  // namespace deckland::sim
