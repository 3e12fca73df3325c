/// @file
/// The simulated world with its on-board stack in another process (facade.hpp SimHost):
/// a sim::PilotPort that turns the world's measurements into messages and the other
/// side's cycle results back into plans for the world's tracker.
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <utility>

#include "deckland/app/simulate.hpp"
#include "deckland/math/rotation.hpp"
#include "deckland/sim/pilot_port.hpp"
#include "deckland/sim/pilot_setup.hpp"
#include "deckland/sim/world.hpp"
#include "facade_support.hpp"

namespace deckland::ros_facade {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Eigen::Vector3d vec(const Vec3& v) {
  return {v.x, v.y, v.z};
}
Quat quat(const Eigen::Vector3d& euler) {
  return quaternion_from_euler({euler.x(), euler.y(), euler.z()});
}

template <typename M>
M shifted(M m, double offset_s) {
  m.header.stamp_s += offset_s;
  return m;
}

/// The port whose other end is the Exchange.
class RemotePort final : public sim::PilotPort {
 public:
  RemotePort(const detail::Context& c, const sim::Scenario& s, double offset_s,
             const SimHost::Exchange& exchange)
      : c_(c),
        offset_(offset_s),
        exchange_(exchange),
        range_min_m_(s.range_finder.min_range_m),
        range_max_m_(s.range_finder.max_range_m),
        profile_(sim::flown_landing_profile(s)) {}

  void add(const sensing::UavOdometry& m) override {
    if (m.valid) outbox_.uav_odometry.push_back(shifted(detail::to_message(c_, m), offset_));
  }
  void add(const sensing::UsvGnssMeasurement& m) override {
    if (!m.valid) return;
    outbox_.usv_gnss.push_back(shifted(detail::to_message(c_, m), offset_));
    if (m.has_velocity) {
      outbox_.usv_gnss_velocity.push_back(shifted(detail::velocity_message(c_, m), offset_));
    }
  }
  void add(const sensing::UsvImuMeasurement& m) override {
    if (m.valid) outbox_.usv_imu.push_back(shifted(detail::to_message(c_, m), offset_));
  }
  void add(const sensing::AprilTagMeasurement& m) override {
    if (m.valid) outbox_.apriltag.push_back(shifted(detail::to_message(c_, m), offset_));
  }
  void add(const sensing::UvdarMeasurement& m) override {
    if (m.valid) outbox_.uvdar.push_back(shifted(detail::to_message(c_, m), offset_));
  }
  void add(const onboard::RangeReturn& m) override {
    outbox_.range.push_back(
        shifted(detail::to_message(c_, m, range_min_m_, range_max_m_), offset_));
  }
  void add(const onboard::TouchdownSample& s) override {
    outbox_.uav_imu.push_back(
        shifted(detail::uav_imu_message(c_, s.t_s, s.specific_force_z_mps2), offset_));
    outbox_.thrust.emplace_back(s.t_s + offset_, s.thrust_cmd_n);
  }
  void advance_estimation(double t_s) override {
    // The history's last step reaches t = 0, where the first mission cycle follows at once:
    // its measurements go with that cycle (a ROS clock cannot tick twice at one time).
    if (t_s >= -1e-9) return;
    exchange({t_s + offset_, false, false});
  }
  const onboard::CycleOutput& cycle(const onboard::CycleInput& in) override {
    const CycleResult r = exchange({in.t_s + offset_, in.landing_requested, in.armed});
    take(r);
    return out_;
  }

  const mission::LandingProfile& landing_profile() const override { return profile_; }
  mission::State state() const override { return out_.state; }
  mission::Phase phase() const override { return out_.phase; }
  int aborted_landings() const override { return aborted_; }
  bool touchdown_detected() const override { return touchdown_; }
  double touchdown_time_s() const override { return touchdown_time_; }
  double t_last_visual_s() const override { return t_visual_; }
  double t_last_link_s() const override { return t_link_; }
  const onboard::PlanSummary& last_plan() const override { return out_.plan; }
  const planner::DeckPrediction& deck_prediction() const override { return deck_; }
  onboard::PilotCounters counters() const override { return counters_; }
  // The stack at the other end times its own cycles (CycleResult::solve_us, the node's log).
  onboard::CycleTimings timings() const override { return {}; }

 private:
  CycleResult exchange(const CycleRequest& request) {
    CycleResult r = exchange_(request, outbox_);
    outbox_.clear();
    return r;
  }

  /// The other side's result in the world's time.
  void take(const CycleResult& r) {
    out_.status = r.status == "ok" ? onboard::CycleStatus::kOk : onboard::CycleStatus::kNoOdometry;
    out_.state = static_cast<mission::State>(r.state_id);
    out_.phase = mission::phase_of(out_.state);
    out_.transitioned = r.transitioned;
    if (r.transitioned) {
      out_.event.t_s = r.transition.t_s - offset_;
      out_.event.from = static_cast<mission::State>(r.transition.from_id);
      out_.event.to = static_cast<mission::State>(r.transition.to_id);
      out_.event.reason = static_cast<mission::Reason>(r.transition.reason_id);
      out_.event.aborted_landings = r.aborted_landings;
    }
    out_.trajectory = nullptr;
    out_.solve_us = r.solve_us;
    out_.disturbance_accel_w = vec(r.disturbance_accel);
    if (r.new_plan && !r.plan.empty()) {
      plan_.size = 0;
      for (const PlanPoint& p : r.plan) {
        if (plan_.size >= mpc::kHorizon) break;
        mpc::TrajectorySample& s = plan_.samples[static_cast<std::size_t>(plan_.size++)];
        s.t = p.t_s - offset_;
        s.p_w = vec(p.position);
        s.v_w = vec(p.velocity);
        s.a_w = vec(p.acceleration);
        s.euler = vec(p.euler);
        s.euler_rate = vec(p.euler_rate);
        s.heading = p.heading;
      }
      out_.trajectory = &plan_;
    }
    out_.plan.status = static_cast<planner::PlanStatus>(r.plan_status_id);
    out_.plan.mpc_status = static_cast<mpc::MpcStatus>(r.mpc_status_id);
    out_.plan.iterations = r.qp_iterations;
    out_.plan.d_to_deck_m = r.d_to_deck_m;
    out_.deck_prediction_valid = r.deck_prediction_valid;
    deck_.valid = r.deck_prediction_valid &&
                  r.deck_prediction.size() == static_cast<std::size_t>(planner::kPredictionSamples);
    if (deck_.valid) {
      deck_.t0_s = r.deck_prediction.front().t_s - offset_;
      for (std::size_t k = 0; k < deck_.pad.size(); ++k) {
        const PadPoint& p = r.deck_prediction[k];
        deck_.pad[k].p_w = vec(p.position);
        deck_.pad[k].euler = vec(p.euler);
        deck_.pad[k].v_w = vec(p.velocity);
        deck_.pad[k].euler_rate = vec(p.euler_rate);
        deck_.position_cov_trace_m2[k] = p.position_cov_trace_m2;
      }
    }
    touchdown_ = r.touchdown;
    touchdown_time_ = r.touchdown_time_s - offset_;
    aborted_ = r.aborted_landings;
    t_visual_ = r.t_last_visual_s - offset_;
    t_link_ = r.t_last_link_s - offset_;
    counters_.plans = r.plans;
    counters_.plan_fallbacks = r.plan_fallbacks;
  }

  const detail::Context& c_;
  double offset_;
  const SimHost::Exchange& exchange_;
  double range_min_m_, range_max_m_;
  mission::LandingProfile profile_;
  Outbox outbox_;
  onboard::CycleOutput out_{};
  mpc::Trajectory plan_{};
  planner::DeckPrediction deck_{};
  bool touchdown_ = false;
  double touchdown_time_ = kNaN;
  int aborted_ = 0;
  double t_visual_ = kNaN, t_link_ = kNaN;
  onboard::PilotCounters counters_{};
};

/// Solve times and the truth at the trace rate.
class HostSink final : public sim::TraceSink {
 public:
  HostSink(const SimHost::Observer& observe, double offset_s)
      : observe_(observe), offset_(offset_s) {}
  void row(const sim::TraceRow& r) override {
    if (!observe_) return;
    Truth t;
    t.t_s = r.t_s + offset_;
    t.uav_position = {r.uav.p_w.x(), r.uav.p_w.y(), r.uav.p_w.z()};
    t.uav_orientation = quat(r.uav.euler);
    t.pad_position = {r.deck.p_w.x(), r.deck.p_w.y(), r.deck.p_w.z()};
    t.pad_orientation = quat(r.deck.euler);
    observe_(t);
  }
  void plan(double /*t_s*/, const mpc::Trajectory& /*horizon*/, double solve_us) override {
    if (std::isfinite(solve_us)) times.seconds.push_back(solve_us * 1e-6);
  }
  app::SolveTimes times;

 private:
  const SimHost::Observer& observe_;
  double offset_;
};

RunSummary summary_of(const app::LoadedScenario& loaded, const app::SimulationResult& run) {
  const sim::RunResult& r = run.result;
  RunSummary s;
  s.success = r.success;
  s.outcome = std::string(sim::to_string(r.outcome));
  s.touchdown = r.touchdown;
  s.position_error_m = r.metrics.position_error_m;
  s.roll_error_deg = r.metrics.roll_error_deg;
  s.pitch_error_deg = r.metrics.pitch_error_deg;
  s.vertical_impact_mps = r.metrics.vertical_impact_velocity_mps;
  s.landing_duration_s = r.metrics.landing_duration_s;
  s.end_time_s = r.end_time_s;
  s.run_json = app::run_json(loaded, run).dump(2);
  return s;
}

}  // namespace

RunSummary simulate_in_process(const Config& config, std::uint64_t seed) {
  const app::LoadedScenario loaded = detail::load(config, seed);
  return summary_of(loaded, app::simulate(loaded, {}, {}));
}

struct SimHost::Impl {
  Impl(const Config& c, std::uint64_t seed, double offset)
      : loaded(detail::load(c, seed)),
        context(detail::context(c, loaded.scenario)),
        offset_s(offset) {}
  app::LoadedScenario loaded;
  detail::Context context;
  double offset_s;
};

SimHost::SimHost(const Config& config, std::uint64_t seed, double time_offset_s)
    : impl_(std::make_unique<Impl>(config, seed, time_offset_s)) {}
SimHost::~SimHost() = default;

double SimHost::start_time_s() const {
  return -impl_->loaded.scenario.usv_history_s + impl_->offset_s;
}
double SimHost::time_offset_s() const {
  return impl_->offset_s;
}
double SimHost::cycle_rate_hz() const {
  return impl_->loaded.scenario.rates.mission_hz;
}

RunSummary SimHost::run(const Exchange& exchange, const Observer& observe) {
  const Impl& s = *impl_;
  HostSink sink(observe, s.offset_s);
  const auto t0 = std::chrono::steady_clock::now();
  sim::World world(
      s.loaded.scenario, s.loaded.seed,
      std::make_unique<RemotePort>(s.context, s.loaded.scenario, s.offset_s, exchange));
  app::SimulationResult run;
  run.result = world.run(&sink);
  run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  run.waves = world.waves();
  run.solve_times = std::move(sink.times);
  return summary_of(s.loaded, run);
}

}  // namespace deckland::ros_facade
