/// @file
/// MPC-FAA on board (faa_pilot.hpp).
#include "deckland/onboard/faa_pilot.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <span>

#include "deckland/math/rotation.hpp"
#include "deckland/mpc/landing_mpc.hpp"

namespace deckland::onboard {

namespace {

estimation::UsvEstimatorParams estimator_params(const FaaPilotParams& p) {
  estimation::UsvEstimatorParams e = p.estimator;
  e.identify_inline = !p.identification_on_worker;
  return e;
}

}  // namespace

FaaPilot::FaaPilot(const FaaPilotParams& params)
    : Pilot(params.pilot),
      est_(estimator_params(params)),
      planner_(params.pilot.planner, params.pilot.landing, params.pilot.mpc, params.pilot.uav),
      worker_(params.identification_on_worker && params.estimator.identify_frequencies
                  ? std::make_unique<IdentificationWorker>(params.identification,
                                                           params.estimator.identifier)
                  : nullptr),
      timer_(params.touchdown_timing),
      use_range_finder_(params.use_range_finder) {}

AddStatus FaaPilot::counted(estimation::AddResult r) {
  if (r == estimation::AddResult::kQueued) return AddStatus::kAccepted;
  ++own_counters().estimator_add_rejected;
  return AddStatus::kRejected;
}

AddStatus FaaPilot::on_add(const sensing::UsvGnssMeasurement& m) {
  note_link(m.t_arrival);
  return counted(est_.add(m));
}

AddStatus FaaPilot::on_add(const sensing::UsvImuMeasurement& m) {
  note_link(m.t_arrival);
  return counted(est_.add(m));
}

// A visual measurement the estimator queued is the newest visual contact.
template <class M>
AddStatus FaaPilot::add_visual(const M& m, long& valid_count) {
  const AddStatus s = counted(est_.add(m));
  if (s == AddStatus::kAccepted) {
    note_visual(m.t_arrival);
    ++valid_count;
  }
  return s;
}

AddStatus FaaPilot::on_add(const sensing::AprilTagMeasurement& m) {
  return add_visual(m, own_counters().apriltag_valid);
}

AddStatus FaaPilot::on_add(const sensing::UvdarMeasurement& m) {
  return add_visual(m, own_counters().uvdar_valid);
}

void FaaPilot::on_feed(double t_s) {
  if (use_range_finder_ && range().valid && range().t_s > t_last_range_fed_) {
    t_last_range_fed_ = range().t_s;
    feed_deck_range();
  }
  est_.advance_to(t_s);
  // Between two cycles: a due result is adopted, a due identification starts (the wait of a
  // deterministic host is not on-board time: identification_worker.hpp).
  if (worker_) note_untimed_us(worker_->service(est_, t_s));
}

void FaaPilot::feed_deck_range() {
  const planner::DeckPrediction& deck = deck_prediction();
  if (!have_odometry() || !deck.valid) return;
  const sensing::UavOdometry& odom = odometry();
  const PilotParams& p = params();
  const Eigen::Vector3d p_c = odom.p_w_c + odom.R_w_c * p.range_finder_position_c;
  const Eigen::Vector3d hit = p_c + odom.R_w_c * Eigen::Vector3d(0.0, 0.0, -range().distance_m);
  const math::EulerState pad = deck.at(range().t_s);
  const Eigen::Vector3d r_p = math::rotation_from_euler(pad.euler).transpose() * (hit - pad.p_w);
  constexpr double kMargin = 0.2;
  if (!(std::abs(r_p.x()) <= p.planner.pad_half_length_m - kMargin &&
        std::abs(r_p.y()) <= p.planner.pad_half_width_m - kMargin)) {
    return;
  }
  sensing::DeckRangeMeasurement m;
  m.t_meas = range().t_s;
  m.t_arrival = range().t_s;
  m.valid = true;
  m.p_w_hit = hit;
  // Range noise plus 2 cm for the beam's footprint on a deck that is not a perfect plane.
  m.var_z_m2 = p.range_finder_noise_std_m * p.range_finder_noise_std_m + 0.02 * 0.02;
  counted(est_.add(m));
}

void FaaPilot::on_predict(double t_s, planner::DeckPrediction& out) {
  out.valid = false;
  if (!predictor_.predict(est_, t_s, pad_pred_) || !pad_pred_.valid) return;
  out.t0_s = pad_pred_.t0;
  out.pad[0] = pad_pred_.now;
  out.position_cov_trace_m2[0] = pad_pred_.now_cov.topLeftCorner<3, 3>().trace();
  for (int i = 0; i < estimation::kPredictionSteps; ++i) {
    const auto u = static_cast<std::size_t>(i);
    out.pad[u + 1] = pad_pred_.samples[u];
    out.position_cov_trace_m2[u + 1] = pad_pred_.cov[u].topLeftCorner<3, 3>().trace();
  }
  out.valid = true;
}

void FaaPilot::complete_mission_input(double t_s, mission::MissionInput& in) const {
  if (!deck_prediction().valid) return;
  in.pad_position_cov_trace_m2 = cov_trace_at(t_s);
  in.prediction_feasible = prediction_feasible();
}

Pilot::PlanStep FaaPilot::on_plan(const planner::UavPlanState& x, mission::State state) {
  planner::UavPlanState ps = x;
  plan_initial_state(ps.t_s, ps.x);
  // Offset-free MPC when the UAV moves with the boat (disturbance_observer.hpp says why
  // not in NAVIGATION).
  const mission::Phase phase = mission::phase_of(state);
  const bool with_boat = phase == mission::Phase::kFollow || phase == mission::Phase::kLanding;
  const Eigen::Vector3d d =
      params().disturbance.enabled && with_boat ? disturbance_accel_w() : Eigen::Vector3d::Zero();
  planner_.set_disturbance(d);
  time_touchdown(x.t_s, x.x, state);
  const auto t_solve = std::chrono::steady_clock::now();
  const planner::PlanOutput& plan = planner_.update(ps, state, deck_prediction());
  const double solve_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t_solve).count();
  return PlanStep{
      plan.status, plan.mpc.iterations, plan.mpc.max_slack, &plan.mpc.trajectory, solve_us, d};
}

void FaaPilot::plan_initial_state(double tq, math::EulerState& x) {
  const PlanInit& init = params().plan_init;
  const mpc::Trajectory& last_plan = accepted_plan();
  if (init.mode == PlanInit::Mode::kMeasured || !last_plan.valid()) return;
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
  if (init.mode == PlanInit::Mode::kReferenceAttitude) {
    x.euler.x() = r.euler.x();
    x.euler.y() = r.euler.y();
    x.euler_rate = r.euler_rate;
    return;
  }
  // Position and velocity as the tracker interpolates them (quintic Hermite): the host's
  // tracker holds the same plans, and its position loop samples it at this time too.
  const control::Reference ref = tracker().sample(tq, x.p_w, x.euler.z());
  const Eigen::AngleAxisd att_err(math::rotation_from_euler(r.euler).transpose() *
                                  math::rotation_from_euler(x.euler));
  if ((ref.p_w - x.p_w).norm() > init.reset_position_m ||
      (ref.v_w - x.v_w).norm() > init.reset_velocity_mps ||
      std::abs(att_err.angle()) > init.reset_attitude_rad) {
    ++own_counters().plan_resets;
    return;
  }
  x.p_w = ref.p_w;
  x.v_w = ref.v_w;
  x.euler = r.euler;
  x.euler_rate = r.euler_rate;
}

void FaaPilot::time_touchdown(double t_s, const math::EulerState& x, mission::State state) {
  constexpr double kNone = -std::numeric_limits<double>::infinity();
  if (state != mission::State::kDescent) {
    timer_.reset();
    planner_.set_descent_hold(kNone);
    return;
  }
  // Off, or already released: no hold, and no prediction to make for it.
  if (!timer_.params().enabled || timer_.released()) {
    planner_.set_descent_hold(kNone);
    return;
  }
  const planner::DeckPrediction& deck = deck_prediction();
  const planner::TouchdownTimingParams& tp = timer_.params();
  double t_go = std::numeric_limits<double>::infinity();  // released without a prediction
  std::size_t n = 0;
  bool at_hold = true;
  if (deck.valid) {
    const math::EulerState pad = deck.at(t_s);
    const double h = planner_.feet_height_above_deck(x, pad);
    // Where a hold acts: within the guide's braking distance of it (plus 0.1 m).
    const double v_down = std::max(0.0, pad.v_w.z() - x.v_w.z());
    at_hold = h <= tp.hold_feet_height_m +
                       v_down * v_down / (2.0 * landing_profile().guide_accel_mps2) + 0.1;
    // Below the hold already (a Descent that began low): the timing has nothing to hold.
    if (h >= tp.hold_feet_height_m - 0.1) {
      t_go = planner::approach_guide_time_to_touchdown(h, x.v_w.z() - pad.v_w.z(), false,
                                                       landing_profile());
    }
    if (std::isfinite(t_go)) {
      const double ahead = t_go + timer_.wait_left_s() + 0.2;
      n = std::min(timing_motion_.size(), static_cast<std::size_t>(std::ceil(ahead / 0.1)));
      if (!predictor_.predict_motion(est_, t_s, std::span(timing_motion_.data(), n))) n = 0;
    }
  }
  const planner::TimingDecision d =
      timer_.update(t_s, t_go,
                    planner::DeckMotionWindow{
                        t_s, 0.1, std::span<const math::EulerState>(timing_motion_.data(), n)},
                    at_hold);
  if (d.hold) ++timing_hold_cycles_;
  planner_.set_descent_hold(d.hold ? tp.hold_feet_height_m : kNone);
}

PlanSummary FaaPilot::plan_summary() const {
  const planner::PlanOutput& plan = planner_.last();
  return PlanSummary{plan.status, plan.mpc.status, plan.mpc.iterations, plan.d_to_deck_m};
}

void FaaPilot::add_estimator_counters(PilotCounters& c) const {
  for (int i = 0; i < estimation::kNumChannels; ++i) {
    const estimation::ChannelCounters& cc = est_.counters(static_cast<estimation::Channel>(i));
    c.estimator_gated += static_cast<long>(cc.gated);
    c.estimator_forced += static_cast<long>(cc.forced);
    c.estimator_accepted += static_cast<long>(cc.accepted);
  }
  c.wave_identifications = est_.identifications();
  c.timing_hold_cycles = timing_hold_cycles_;
}

}  // namespace deckland::onboard
