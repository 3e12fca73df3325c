/// @file
/// The world's UAV side: its sensors and the touchdown detector, the mission cycle with
/// the planner and the plan hand-over, the MPC's initial state, and the control loops.
#include "world_impl.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "deckland/math/rotation.hpp"
#include "deckland/sim/plan_handover.hpp"
#include "world_setup.hpp"

namespace deckland::sim {

using detail::euler_state_of;

sensing::BodyTruth World::Impl::uav_truth() const {
  const UavBodyState& s = uav.state();
  sensing::BodyTruth b;
  b.p_w = s.p_w;
  b.R_w_x = s.R_w_b();
  b.v_w = s.v_w;
  b.omega_x = s.omega_b;
  return b;
}

math::EulerState World::Impl::uav_estimate() const {
  math::EulerState x;
  x.p_w = odom.p_w_c;
  x.euler = odom.euler_w_c;
  x.v_w = odom.v_w_c;
  x.euler_rate = math::euler_rate_from_body_rate(odom.euler_w_c, odom.omega_c);
  return x;
}

math::EulerState World::Impl::uav_truth_state() const {
  const UavBodyState& s = uav.state();
  return euler_state_of(s.p_w, s.R_w_b(), s.v_w, s.omega_b);
}

void World::Impl::sample_uav_sensors() {
  const sensing::BodyTruth truth = uav_truth();
  if (const auto m = odom_model.step(t, truth)) {
    if (m->valid) odom_sampled = *m;
    odom_q.push(*m);
  }
  const math::EulerState pad = pad_truth_at(t);
  sensing::PoseTruth pad_pose;
  pad_pose.p_w = pad.p_w;
  pad_pose.R_w_x = math::rotation_from_euler(pad.euler);
  if (const auto m = tag.step(t, truth, pad_pose, odom_sampled)) {
    if (m->valid) tag_q.push(*m);
  }
  if (const auto m = uvdar.step(t, truth, pad_pose, odom_sampled)) {
    if (m->valid) uvdar_q.push(*m);
  }
  while (const auto m = odom_q.pop(t)) {
    if (m->valid) {
      odom = *m;
      have_odom = true;
    }
  }
  if (k % n_rate == 0 || k % n_imu == 0) imu_sample = uav_imu.sample(uav);
  if (k % n_rf == 0) range_sample = range_finder.sample(uav, surfaces);
  if (k % n_imu == 0) {
    mission::TouchdownInput in;
    in.t_s = t;
    in.thrust_cmd_n = controller.command().allocation.achieved.thrust_n;
    if (!rotor_cmd.armed) in.thrust_cmd_n = 0.0;
    in.specific_force_z_mps2 = imu_sample.specific_force_b.z();
    in.range_m = range_sample.valid ? range_sample.distance_m : kNaN;
    detector.update(in);
    if (detector.touchdown() && std::isnan(result.touchdown_detected_time_s)) {
      result.touchdown_detected_time_s = detector.detection_time_s();
    }
  }
}

void World::Impl::mission_cycle(TraceSink* sink) {
  feed_estimator(t);
  // The prediction (20 covariance propagations of the 51-state filter) is refreshed
  // every cycle in FOLLOW and LANDING, at the 10 Hz planner rate otherwise; in between
  // the state machine reads the last one at the current time.
  const bool slow =
      msm.phase() == mission::Phase::kNavigation || msm.phase() == mission::Phase::kNone;
  if (!slow || mission_cycles % n_slow_prediction == 0 || !deck_pred.valid) {
    update_prediction(t);
  }
  ++mission_cycles;
  mission::MissionInput in;
  in.t_s = t;
  in.landing_requested = true;
  in.uav_flying = rotor_cmd.armed && have_odom;
  const math::EulerState x = uav_estimate();
  if (have_odom) {
    in.p_w_uav = x.p_w;
    in.v_w_uav = x.v_w;
  }
  in.t_last_link_s = t_last_link;
  in.t_last_visual_s = t_last_visual;
  if (deck_pred.valid) {
    const math::EulerState pad = deck_pred.at(t);
    in.p_w_pad = pad.p_w;
    in.v_w_pad = pad.v_w;
    in.pad_position_cov_trace_m2 = cov_trace_at(t);
    if (have_odom) {
      in.height_above_deck_m =
          planner.feet_height_above_deck(x, pad) + planner.params().landing_gear_height_m;
    }
    in.prediction_feasible = prediction_feasible();
  }
  in.touchdown_detected = detector.touchdown();
  if (ne) ne->adapt_mission_input(t, in);  // MPC-NE's guard inputs
  const mission::MissionOutput out = msm.update(in);
  if (out.transitioned) on_transition(out.event);
  state = msm.state();
  if (state == mission::State::kLanded) rotor_cmd.armed = false;

  if (!have_odom) return;
  planner::UavPlanState ps;
  ps.t_s = t;
  ps.x = x;
  if (ne) {  // MPC-NE plans from the odometry (its own model state)
    const bool ne_due = ne->due(t, state);
    if (ne_due && sink) sink->plan_begin(t);
    ne->plan(ps, state, deck_pred, controller, result.counters, last_plan);
    if (ne_due && sink) sink->plan_end(t, planner.last());
    return;
  }
  plan_initial_state(t, ps.x);
  const bool due = planner.due(t, state);
  if (due && sink) sink->plan_begin(t);
  const auto t_solve = std::chrono::steady_clock::now();
  const planner::PlanOutput& plan = planner.update(ps, state, deck_pred);
  const double solve_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t_solve).count();
  if (due && sink) sink->plan_end(t, plan);
  const PlanCycle cycle{plan.status, plan.mpc.iterations, plan.mpc.max_slack, &plan.mpc.trajectory};
  if (hand_over_plan(cycle, controller, result.counters, last_plan)) {
    solve_us_pending = solve_us;
    if (sink) sink->plan(t, plan.mpc.trajectory, solve_us);
  }
}

void World::Impl::plan_initial_state(double tq, math::EulerState& x) {
  if (sc.plan_init.mode == PlanInit::Mode::kMeasured || !last_plan.valid()) return;
  const auto& smp = last_plan.samples;
  const int n = last_plan.size;
  const double t0 = smp[0].t;
  if (!(tq >= t0) || tq > t0 + 2.0 * mpc::kStepS || n < 2) return;
  const int i = std::min(static_cast<int>((tq - t0) / mpc::kStepS), n - 2);
  const auto& a = smp[static_cast<std::size_t>(i)];
  const auto& b = smp[static_cast<std::size_t>(i + 1)];
  const double s = std::clamp((tq - a.t) / (b.t - a.t), 0.0, 1.0);
  math::EulerState r;
  r.euler = (1 - s) * a.euler + s * b.euler;
  r.euler_rate = (1 - s) * a.euler_rate + s * b.euler_rate;
  if (sc.plan_init.mode == PlanInit::Mode::kReferenceAttitude) {
    x.euler.x() = r.euler.x();
    x.euler.y() = r.euler.y();
    x.euler_rate = r.euler_rate;
    return;
  }
  // Position and velocity as the tracker interpolates them (quintic Hermite).
  // (Sampling the tracker at tq is what the position loop does at this tick anyway.)
  const control::Reference ref = controller.tracker().sample(tq, x.p_w, x.euler.z());
  const Eigen::AngleAxisd att_err(math::rotation_from_euler(r.euler).transpose() *
                                  math::rotation_from_euler(x.euler));
  if ((ref.p_w - x.p_w).norm() > sc.plan_init.reset_position_m ||
      (ref.v_w - x.v_w).norm() > sc.plan_init.reset_velocity_mps ||
      std::abs(att_err.angle()) > sc.plan_init.reset_attitude_rad) {
    ++result.counters.plan_resets;
    return;
  }
  x.p_w = ref.p_w;
  x.v_w = ref.v_w;
  x.euler = r.euler;
  x.euler_rate = r.euler_rate;
}

void World::Impl::on_transition(const mission::MissionEvent& e) {
  if (result.events.size() < result.events.capacity()) {
    result.events.push_back(EventRecord{e.t_s, e.from, e.to, e.reason});
  }
  if (e.to == mission::State::kDescent) t_last_descent = e.t_s;
  if (e.to == mission::State::kLanded) {
    result.landed_time_s = e.t_s;
    t_end_limit = std::min(t_end_limit, e.t_s + sc.settle_after_landed_s);
  }
  if (e.to == mission::State::kAborted) {
    if (!deck_contact_done) result.outcome = Outcome::kAborted;
    finish();
  }
}

control::UavState World::Impl::controller_state() const {
  control::UavState s;
  s.p_w = odom.p_w_c;
  s.v_w = odom.v_w_c;
  s.R_w_b = odom.R_w_c;
  s.omega_b = imu_sample.omega_b;  // the rate loop runs on the gyro
  return s;
}

void World::Impl::control_step() {
  if (!rotor_cmd.armed) return;
  if (!have_odom) {
    rotor_cmd.omega_radps.setConstant(uav.hover_omega_radps());
    return;
  }
  const control::UavState s = controller_state();
  if (k % n_pos == 0) controller.update_position(t, s, n_pos * dt);
  if (k % n_rate == 0) {
    rotor_cmd.omega_radps = controller.update_rates(s, n_rate * dt).omega_radps;
  }
}

}  // namespace deckland::sim
