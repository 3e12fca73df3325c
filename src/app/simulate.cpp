#include "deckland/app/simulate.hpp"

#include "deckland/app/landing_profile_keys.hpp"
#include "deckland/app/timing_json.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <utility>

namespace deckland::app {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

/// JSON number or null for NaN/inf.
nlohmann::json num(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}

std::string csv_num(double v) {
  return std::isfinite(v) ? fmt::format("{:.6g}", v) : "nan";
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  // Nearest rank.
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
  return v[std::min(v.size() - 1, rank == 0 ? 0 : rank - 1)];
}

void open_csv(std::ofstream& out, const std::string& path, const std::vector<std::string>& cols) {
  out.open(path);
  if (!out) throw std::runtime_error(fmt::format("{}: cannot write", path));
  for (std::size_t i = 0; i < cols.size(); ++i) out << (i ? "," : "") << cols[i];
  out << '\n';
}

/// Writes TraceRow lines (trace.csv) and the planned horizons (plan.csv), and keeps the
/// world's solve times.
class CsvTrace : public sim::TraceSink {
 public:
  CsvTrace(const std::string& path, const std::string& plan_path) {
    if (!path.empty()) open_csv(out_, path, trace_csv_columns());
    if (!plan_path.empty()) open_csv(plan_out_, plan_path, plan_csv_columns());
  }
  void row(const sim::TraceRow& r) override {
    ++rows_;
    if (!out_.is_open()) return;
    std::string line = csv_num(r.t_s);
    auto add = [&line](double v) {
      line += ',';
      line += csv_num(v);
    };
    auto add_state = [&](const math::EulerState& s) {
      for (int i = 0; i < 3; ++i) add(s.p_w[i]);
      for (int i = 0; i < 3; ++i) add(s.euler[i] * kRadToDeg);
      for (int i = 0; i < 3; ++i) add(s.v_w[i]);
    };
    add_state(r.uav);
    add_state(r.deck);
    add_state(r.pad_estimate);
    add(r.pad_cov_trace_m2);
    for (int i = 0; i < 3; ++i) add(r.ref_p_w[i]);
    for (int i = 0; i < 3; ++i) add(r.ref_v_w[i]);
    for (int i = 0; i < 3; ++i) add(r.ref_a_w[i]);
    add(r.ref_heading_rad * kRadToDeg);
    line += fmt::format(",{},{},{},{},{}", mission::to_string(r.state), mission::to_string(r.phase),
                        planner::to_string(r.plan_status), mpc::to_string(r.mpc_status),
                        r.mpc_iterations);
    add(r.d_to_deck_m);
    add(r.thrust_cmd_n);
    line += fmt::format(",{},{}", r.feet_in_contact, r.touchdown_detected ? 1 : 0);
    for (int i = 0; i < 4; ++i) add(r.rotor_omega_radps[i]);
    add(r.solve_us);
    out_ << line << '\n';
  }
  void plan(double t_s, const mpc::Trajectory& horizon, double solve_us) override {
    times_.seconds.push_back(1e-6 * solve_us);
    ++plans_;
    if (!plan_out_.is_open()) return;
    // mpc::kHorizon rows per plan; samples beyond the trajectory's size are NaN.
    const std::string t = fmt::format("{:.3f}", t_s);
    for (int k = 0; k < mpc::kHorizon; ++k) {
      const bool ok = k < horizon.size;
      const mpc::TrajectorySample& smp = horizon.samples[static_cast<std::size_t>(k)];
      const double nan = std::numeric_limits<double>::quiet_NaN();
      plan_out_ << t << ',' << k << ',' << csv_num(ok ? smp.p_w.x() : nan) << ','
                << csv_num(ok ? smp.p_w.y() : nan) << ',' << csv_num(ok ? smp.p_w.z() : nan) << ','
                << csv_num(ok ? smp.euler.z() * kRadToDeg : nan) << '\n';
    }
  }
  SolveTimes times_;
  long rows_ = 0;
  long plans_ = 0;

 private:
  std::ofstream out_;
  std::ofstream plan_out_;
};

/// The metrics of runs.csv (run_record), by their kMetricNames: one definition for both files.
nlohmann::json metrics_json(const sim::RunResult& r) {
  const RunRecord rec = run_record(r, "", "", 0, 0);
  nlohmann::json j = nlohmann::json::object();
  for (std::size_t i = 0; i < kMetricNames.size(); ++i) {
    j[std::string(kMetricNames[i])] = num(rec.metrics[i]);
  }
  j["aborted_landings"] = r.metrics.aborted_landings;
  return j;
}

nlohmann::json counters_json(const sim::RunCounters& c) {
  return {{"plans", c.plans},
          {"plan_fallbacks", c.plan_fallbacks},
          {"plan_no_prediction", c.plan_no_prediction},
          {"plan_invalid_input", c.plan_invalid_input},
          {"max_qp_iterations", c.max_qp_iterations},
          {"softened_plans", c.softened_plans},
          {"trajectories_rejected", c.trajectories_rejected},
          {"estimator_add_rejected", c.estimator_add_rejected},
          {"estimator_gated", c.estimator_gated},
          {"estimator_forced", c.estimator_forced},
          {"estimator_accepted", c.estimator_accepted},
          {"wave_identifications", c.wave_identifications},
          {"timing_hold_cycles", c.timing_hold_cycles},
          {"link_sent", c.link_sent},
          {"link_lost", c.link_lost},
          {"apriltag_valid", c.apriltag_valid},
          {"uvdar_valid", c.uvdar_valid},
          {"queue_overflows", c.queue_overflows},
          {"fault_dropped", c.fault_dropped}};
}

nlohmann::json event_json(const sim::EventRecord& e) {
  return {{"t_s", e.t_s},
          {"from", mission::to_string(e.from)},
          {"to", mission::to_string(e.to)},
          {"reason", mission::to_string(e.reason)}};
}

/// The scenario's faults as they ran (when each started and ends) and every abort with the
/// faults active at it.
void put_faults(nlohmann::json& j, const sim::RunResult& r) {
  nlohmann::json faults = nlohmann::json::array();
  for (std::size_t i = 0; i < r.faults.size(); ++i) {
    const sim::FaultRecord& f = r.faults[i];
    faults.push_back({{"index", i},
                      {"type", sim::to_string(f.type)},
                      {"started", f.started},
                      {"t_start_s", num(f.t_start_s)},
                      {"t_end_s", num(f.t_end_s)}});
  }
  nlohmann::json aborts = nlohmann::json::array();
  for (const sim::AbortRecord& a : r.aborts) {
    nlohmann::json active = nlohmann::json::array();
    for (std::size_t i = 0; i < r.faults.size(); ++i) {
      if ((a.active_faults >> i) & 1U) active.push_back(sim::to_string(r.faults[i].type));
    }
    nlohmann::json e = event_json(a.event);
    e["active_faults"] = active;
    aborts.push_back(std::move(e));
  }
  j["faults"] = faults;
  j["aborts"] = aborts;
  j["aborted_time_s"] = num(r.aborted_time_s);
}

}  // namespace

const std::vector<std::string>& trace_csv_columns() {
  static const std::vector<std::string> cols = [] {
    std::vector<std::string> c{"t_s"};
    for (const char* who : {"uav", "deck", "est"}) {
      for (const char* f : {"x_m", "y_m", "z_m", "roll_deg", "pitch_deg", "yaw_deg", "vx_mps",
                            "vy_mps", "vz_mps"}) {
        c.push_back(fmt::format("{}_{}", who, f));
      }
    }
    c.push_back("est_cov_trace_m2");
    for (const char* f : {"ref_x_m",
                          "ref_y_m",
                          "ref_z_m",
                          "ref_vx_mps",
                          "ref_vy_mps",
                          "ref_vz_mps",
                          "ref_ax_mps2",
                          "ref_ay_mps2",
                          "ref_az_mps2",
                          "ref_heading_deg",
                          "state",
                          "phase",
                          "plan_status",
                          "mpc_status",
                          "mpc_iterations",
                          "d_to_deck_m",
                          "thrust_cmd_n",
                          "feet_in_contact",
                          "touchdown_detected",
                          "rotor1_radps",
                          "rotor2_radps",
                          "rotor3_radps",
                          "rotor4_radps",
                          "solve_us"}) {
      c.emplace_back(f);
    }
    return c;
  }();
  return cols;
}

const std::vector<std::string>& plan_csv_columns() {
  static const std::vector<std::string> cols = {"t_plan_s", "k", "x_m", "y_m", "z_m", "yaw_deg"};
  return cols;
}

nlohmann::json waves_json(const sea::WaveField& field) {
  nlohmann::json comps = nlohmann::json::array();
  for (int i = 0; i < field.num_components(); ++i) {
    const sea::WaveComponent& c = field.component(i);
    comps.push_back(
        {{"amplitude_m", c.amplitude_m},
         {"wavelength_m", c.wavenumber_radpm > 0.0
                              ? nlohmann::json(2.0 * std::numbers::pi / c.wavenumber_radpm)
                              : nlohmann::json()},
         {"wavenumber_radpm", c.wavenumber_radpm},
         {"omega_radps", c.omega_radps},
         {"direction", {c.direction.x(), c.direction.y()}},
         {"direction_deg", std::atan2(c.direction.y(), c.direction.x()) * kRadToDeg},
         {"steepness", c.steepness},
         {"phase_rad", c.phase_rad}});
  }
  const sea::WaveParams& p = field.params();
  return {{"model", p.model == sea::SpectrumModel::kCwr ? "cwr" : "pms"},
          {"ramp_s", p.ramp_s},
          {"ramp_start_s", p.ramp_start_s},
          {"gravity_mps2", p.gravity_mps2},
          {"equations",
           "eq. 27-28: x = x0 - r(t) sum q_i d_i A_i sin(theta_i), zeta = r(t) sum A_i "
           "cos(theta_i), theta_i = k_i d_i . x0 - omega_i t + phase_i, r(t) = "
           "smootherstep((t - ramp_start_s) / ramp_s) (1 if ramp_s = 0)"},
          {"components", comps}};
}

double SolveTimes::median_s() const {
  return quantile(seconds, 0.5);
}
double SolveTimes::p99_s() const {
  return quantile(seconds, 0.99);
}
double SolveTimes::max_s() const {
  return quantile(seconds, 1.0);
}

SimulationResult simulate(const LoadedScenario& loaded, const std::string& trace_path,
                          const std::string& plan_path) {
  CsvTrace trace(trace_path, plan_path);
  SimulationResult out;
  const auto t0 = std::chrono::steady_clock::now();
  sim::World world(loaded.scenario, loaded.seed);
  out.result = world.run(&trace);
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.waves = world.waves();
  out.solve_times = std::move(trace.times_);
  out.trace_rows = trace.rows_;
  out.plan_rows = trace.plans_;
  return out;
}

namespace {

nlohmann::json post_contact_json(const sim::RunResult& r) {
  const sim::PostContactRecord& pc = r.post_contact;
  if (!pc.judged) return nullptr;
  nlohmann::json events = nlohmann::json::array();
  const std::pair<std::uint8_t, const char*> kEvents[] = {
      {sim::kPostBounced, "bounced"},
      {sim::kPostTippedOver, "tipped_over"},
      {sim::kPostSlidOff, "slid_off"},
      {sim::kPostHullContact, "hull_contact"},
      {sim::kPostWaterContact, "water_contact"}};
  const char* first = "none";
  for (const auto& [bit, name] : kEvents) {
    if ((pc.events & bit) != 0) events.push_back(name);
    if (pc.first_event == bit) first = name;
  }
  return {{"max_bounce_m", pc.max_bounce_m},
          {"max_tilt_deg", pc.max_tilt_deg},
          {"slide_m", pc.slide_m},
          {"settled", pc.settled},
          {"settle_time_s", num(pc.settle_time_s)},
          {"events", events},
          {"first_event", first},
          {"first_event_time_s", num(pc.first_event_time_s)}};
}

}  // namespace

nlohmann::json run_json(const LoadedScenario& loaded, const SimulationResult& run) {
  const sim::RunResult& r = run.result;
  nlohmann::json events = nlohmann::json::array();
  for (const sim::EventRecord& e : r.events) events.push_back(event_json(e));
  nlohmann::json randomized = nlohmann::json::object();
  for (const auto& [key, value] : loaded.randomized) randomized[key] = value;
  nlohmann::json j = {{"schema", "deckland.run.v1"},
                      {"scenario_name", loaded.scenario.name},
                      {"description", loaded.description},
                      {"seed", loaded.seed},
                      {"randomized", randomized},
                      {"scenario", scenario_to_json(loaded.scenario)},
                      {"success_criteria", success_criteria_json(loaded.scenario)},
                      {"landing_profile", landing_profile_json(r.landing_profile)},
                      {"touchdown", r.touchdown},
                      {"success", r.success},
                      {"outcome", sim::to_string(r.outcome)},
                      {"metrics", metrics_json(r)},
                      {"final_state", mission::to_string(r.final_state)},
                      {"end_time_s", r.end_time_s},
                      {"first_contact_time_s", num(r.first_contact_time_s)},
                      {"first_contact_surface", r.first_contact_surface},
                      {"touchdown_detected_time_s", num(r.touchdown_detected_time_s)},
                      {"landed_time_s", num(r.landed_time_s)},
                      {"touchdown_outcome", sim::to_string(r.touchdown_outcome)},
                      {"post_contact", post_contact_json(r)},
                      {"pad_estimate_error_m",
                       {num(r.pad_estimate_error_w.x()), num(r.pad_estimate_error_w.y()),
                        num(r.pad_estimate_error_w.z())}},
                      {"events", events},
                      {"counters", counters_json(r.counters)},
                      {"waves", waves_json(run.waves)},
                      {"wall_s", run.wall_s},
                      {"trace_rows", run.trace_rows},
                      {"plans", run.plan_rows}};
  put_faults(j, r);
  j["onboard_timing_us"] = timing_stats_json(r.timings);
  j["onboard_timing_us"]["measured"] =
      "steady_clock around every planner solve (by the phase its cycle ended in) and every "
      "whole on-board cycle (onboard::Pilot::cycle), and the cycle's thread CPU time "
      "(CLOCK_THREAD_CPUTIME_ID); quantiles are histogram bin edges";
  if (!run.solve_times.seconds.empty()) {
    j["planner_solve_time_s"] = {{"count", run.solve_times.seconds.size()},
                                 {"median", run.solve_times.median_s()},
                                 {"p99", run.solve_times.p99_s()},
                                 {"max", run.solve_times.max_s()},
                                 {"measured",
                                  "steady_clock around each planner update that gave a plan "
                                  "(sim::World; per plan in trace.csv solve_us)"}};
  }
  return j;
}

RunRecord run_record(const sim::RunResult& result, const std::string& group,
                     const std::string& method, int group_index, int run_index) {
  RunRecord rec;
  rec.group = group;
  rec.method = method;
  rec.group_index = group_index;
  rec.run_index = run_index;
  rec.seed = result.seed;
  rec.touchdown = result.touchdown;
  rec.success = result.success;
  rec.outcome = std::string(sim::to_string(result.outcome));
  const sim::LandingMetrics& m = result.metrics;
  rec.metrics = {m.position_error_m,
                 m.horizontal_velocity_error_mps,
                 m.vertical_impact_velocity_mps,
                 m.roll_error_deg,
                 m.pitch_error_deg,
                 m.yaw_error_deg,
                 m.landing_duration_s,
                 m.total_time_s,
                 static_cast<double>(m.aborted_landings),
                 m.touchdown_x_pad_m,
                 m.touchdown_y_pad_m};
  const sim::PostContactRecord& pc = result.post_contact;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto flag = [&](std::uint8_t e) { return pc.judged ? ((pc.events & e) != 0 ? 1.0 : 0.0) : nan; };
  const std::array<double, 10> extra = {
      pc.judged ? pc.max_bounce_m : nan, pc.judged ? pc.max_tilt_deg : nan,
      pc.judged ? pc.slide_m : nan,      pc.settle_time_s,
      flag(sim::kPostBounced),           flag(sim::kPostTippedOver),
      flag(sim::kPostSlidOff),           flag(sim::kPostHullContact),
      flag(sim::kPostWaterContact),      result.pad_estimate_error_w.norm()};
  std::copy(extra.begin(), extra.end(), rec.metrics.begin() + 11);
  return rec;
}

std::string format_run_summary(const nlohmann::json& run) {
  auto val = [](const nlohmann::json& v, const char* fmt_spec) -> std::string {
    if (!v.is_number()) return "-";
    return fmt::format(fmt::runtime(fmt_spec), v.get<double>());
  };
  const nlohmann::json& m = run["metrics"];
  std::string s = fmt::format("{} (seed {}): {}{}\n", run["scenario_name"].get<std::string>(),
                              run["seed"].get<std::uint64_t>(), run["outcome"].get<std::string>(),
                              run["success"].get<bool>() ? "" : "  [not a success]");
  s += fmt::format(
      "  position error {} m, horizontal velocity error {} m/s, vertical impact {} m/s\n",
      val(m["position_error_m"], "{:.3f}"), val(m["horizontal_velocity_error_mps"], "{:.3f}"),
      val(m["vertical_impact_velocity_mps"], "{:.3f}"));
  s += fmt::format(
      "  roll/pitch/yaw error {} / {} / {} deg, landing {} s, total {} s, aborted "
      "landings {}\n",
      val(m["roll_error_deg"], "{:.2f}"), val(m["pitch_error_deg"], "{:.2f}"),
      val(m["yaw_error_deg"], "{:.2f}"), val(m["landing_duration_s"], "{:.2f}"),
      val(m["total_time_s"], "{:.2f}"), m["aborted_landings"].get<int>());
  if (const nlohmann::json& pc = run["post_contact"]; pc.is_object()) {
    std::string events;
    for (const auto& e : pc["events"])
      events += (events.empty() ? "" : ", ") + e.get<std::string>();
    s += fmt::format(
        "  after the first contact ({}): bounce {} m, tilt {} deg, slide {} m, settled {} ({} "
        "s){}\n",
        run["touchdown_outcome"].get<std::string>(), val(pc["max_bounce_m"], "{:.3f}"),
        val(pc["max_tilt_deg"], "{:.1f}"), val(pc["slide_m"], "{:.3f}"),
        pc["settled"].get<bool>() ? "yes" : "no", val(pc["settle_time_s"], "{:.2f}"),
        events.empty() ? "" : ", events: " + events);
  }
  s += "  timeline:\n";
  for (const auto& e : run["events"]) {
    s += fmt::format("    {:7.2f} s  {} -> {}  ({})\n", e["t_s"].get<double>(),
                     e["from"].get<std::string>(), e["to"].get<std::string>(),
                     e["reason"].get<std::string>());
  }
  if (run.contains("planner_solve_time_s")) {
    const auto& t = run["planner_solve_time_s"];
    s += fmt::format(
        "  planner solves {}: median {:.3f} ms, p99 {:.3f} ms; run wall time {:.3f} s\n",
        t["count"].get<std::size_t>(), 1e3 * t["median"].get<double>(),
        1e3 * t["p99"].get<double>(), run["wall_s"].get<double>());
  }
  return s;
}

}  // namespace deckland::app
