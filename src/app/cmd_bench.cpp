/// `deckland bench mpc [--json]`: times full MPC cycles (H rebuild with the current Q,
/// factorisation, solve, roll-out) over the closed-loop sequence of an mpc-replay landing
/// on the recorded deck with FAA on, then the same QPs with the ALGLIB baseline.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/StdVector>
#include "deckland/app/commands.hpp"
#include "deckland/app/yaml_config.hpp"

#include "deckland/mpc/alglib_qp.hpp"
#include "deckland/onboard/cycle_timing.hpp"
#include "replay_landing.hpp"

namespace deckland::app {

namespace {
struct Timing {
  double median = 0.0, p99 = 0.0, max = 0.0;
};
Timing summarise(const std::vector<double>& v) {
  return {percentile(v, 50.0), percentile(v, 99.0),
          v.empty() ? 0.0 : *std::max_element(v.begin(), v.end())};
}

using onboard::thread_cpu_us;  // excludes the time the thread was preempted

/// Runs the recorded cycles in order `passes` times (the warm start follows the landing as
/// it did in the replay; each pass starts cold). Returns per-cycle times of all passes and
/// the objectives of the last pass.
std::vector<double> time_cycles(mpc::LandingMpc& mpc, const std::vector<CycleInput>& inputs,
                                int passes, std::vector<double>& objectives, int& failures,
                                std::vector<double>& cpu_us) {
  std::vector<double> us;
  us.reserve(inputs.size() * static_cast<std::size_t>(passes));
  cpu_us.clear();
  cpu_us.reserve(us.capacity());
  objectives.assign(inputs.size(), 0.0);
  failures = 0;
  for (int p = 0; p < passes; ++p) {
    mpc.reset();
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      const CycleInput& in = inputs[i];
      const double c0 = thread_cpu_us();
      const auto t0 = std::chrono::steady_clock::now();
      const mpc::MpcResult r =
          mpc.solve(in.t, in.x0, in.u_prev, in.reference, in.weights, in.d, in.over_pad);
      const auto t1 = std::chrono::steady_clock::now();
      cpu_us.push_back(thread_cpu_us() - c0);
      us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
      objectives[i] = r.objective;
      if (p == 0 && r.status != mpc::MpcStatus::kSolved) ++failures;
    }
  }
  return us;
}

/// The floor of a cycle, measured on the same QPs: one Eigen LLT of the condensed Hessian
/// (kNv x kNv, the H of each recorded cycle) and one solve with its gradient, the least an
/// unconstrained solve of the same problem must do. Returns per-cycle times of `passes`
/// passes [us].
std::vector<double> time_floor(mpc::LandingMpc& mpc, const std::vector<CycleInput>& inputs,
                               int passes) {
  using MatrixH = Eigen::Matrix<double, mpc::kNv, mpc::kNv>;
  using VectorH = Eigen::Matrix<double, mpc::kNv, 1>;
  std::vector<MatrixH, Eigen::aligned_allocator<MatrixH>> hs;
  std::vector<VectorH, Eigen::aligned_allocator<VectorH>> gs;
  mpc.reset();
  for (const CycleInput& in : inputs) {
    mpc.solve(in.t, in.x0, in.u_prev, in.reference, in.weights, in.d, in.over_pad);
    hs.push_back(mpc.last_qp().H);
    gs.push_back(mpc.last_qp().g);
  }
  std::vector<double> us;
  us.reserve(inputs.size() * static_cast<std::size_t>(passes));
  Eigen::LLT<MatrixH> llt(mpc::kNv);
  VectorH x;
  double sink = 0.0;
  for (int p = 0; p < passes; ++p) {
    for (std::size_t i = 0; i < hs.size(); ++i) {
      const auto t0 = std::chrono::steady_clock::now();
      llt.compute(hs[i]);
      x.noalias() = llt.solve(gs[i]);
      const auto t1 = std::chrono::steady_clock::now();
      sink += x(0);
      us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    }
  }
  if (!std::isfinite(sink)) us.clear();  // keeps the solves from being optimised away
  return us;
}

nlohmann::json timing_json(const Timing& t) {
  return {{"median", t.median}, {"p99", t.p99}, {"max", t.max}};
}
}  // namespace

void add_bench_command(CLI::App& app) {
  struct Options {
    bool json = false;
    std::string reference = "data/vrx_wamv_deck_states.csv";
    int start_row = 183;
    int passes = 200;
    int baseline_passes = 3;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* bench = app.add_subcommand("bench", "Benchmarks");
  bench->require_subcommand(1);
  CLI::App* cmd = bench->add_subcommand(
      "mpc", "Full MPC cycles over a recorded landing (FAA on), against the ALGLIB baseline");
  cmd->add_flag("--json", opt->json, "Print one JSON object");
  cmd->add_option("--reference", opt->reference, "Deck CSV")->capture_default_str();
  cmd->add_option("--start-row", opt->start_row, "Start row of the landing")->capture_default_str();
  cmd->add_option("--passes", opt->passes, "Passes over the cycles with our solver")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--baseline-passes", opt->baseline_passes, "Passes with ALGLIB")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  cmd->callback([opt] {
    ReplayConfig cfg;
    cfg.start_row = opt->start_row;
    cfg.planner.faa = true;
    cfg.plant = PlantKind::kLinear;
    const DeckRecording deck = load_deck_csv(opt->reference);
    if (cfg.start_row < 0 || cfg.start_row + mpc::kHorizon >= deck.rows()) {
      throw ConfigError(fmt::format("--start-row: expected a row in [0, {}], got {}",
                                    deck.rows() - 1 - mpc::kHorizon, cfg.start_row));
    }
    const ReplayResult replay = run_replay(deck, cfg);
    const std::vector<CycleInput>& inputs = replay.inputs;

    mpc::LandingMpc ours(cfg.mpc, cfg.uav);
    std::vector<double> obj_ours, obj_base, cpu_ours, cpu_base;
    int fail_ours = 0, fail_base = 0;
    const Timing t_ours =
        summarise(time_cycles(ours, inputs, opt->passes, obj_ours, fail_ours, cpu_ours));

    mpc::LandingMpc base(cfg.mpc, cfg.uav);
    mpc::AlglibQpSolver<mpc::kNv, mpc::kNc> alglib;
    base.set_solver(&alglib);
    const Timing t_base =
        summarise(time_cycles(base, inputs, opt->baseline_passes, obj_base, fail_base, cpu_base));

    double max_rel = 0.0;
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      const double rel = std::abs(obj_ours[i] - obj_base[i]) /
                         std::max({1.0, std::abs(obj_ours[i]), std::abs(obj_base[i])});
      max_rel = std::max(max_rel, rel);
    }
    const double speedup = t_ours.median > 0.0 ? t_base.median / t_ours.median : 0.0;
    mpc::LandingMpc for_floor(cfg.mpc, cfg.uav);
    const Timing t_floor = summarise(time_floor(for_floor, inputs, opt->passes));
    const double over_floor = t_floor.median > 0.0 ? t_ours.median / t_floor.median : 0.0;
    nlohmann::json j;
    j["horizon"] = mpc::kHorizon;
    j["cycles"] = inputs.size();
    j["cycle_us"] = timing_json(t_ours);
    j["baseline"] = {{"name", std::string(alglib.name())}, {"cycle_us", timing_json(t_base)}};
    j["speedup_median"] = speedup;
    j["floor"] = {{"what", "one Eigen LLT of the condensed Hessian plus one solve"},
                  {"us", timing_json(t_floor)}};
    j["cycle_over_floor"] = over_floor;
    j["max_objective_rel_diff"] = max_rel;
    // Wall-clock (steady_clock) above; the thread's CPU time here, which leaves out the
    // time the process was preempted on a loaded machine.
    j["cycle_cpu_us"] = timing_json(summarise(cpu_ours));
    j["baseline"]["cycle_cpu_us"] = timing_json(summarise(cpu_base));
    j["passes"] = opt->passes;
    j["baseline_passes"] = opt->baseline_passes;
    j["failures"] = fail_ours;
    j["baseline_failures"] = fail_base;
    j["qp_size"] = {{"variables", mpc::kNv}, {"rows", mpc::kNc}};
    if (opt->json) {
      fmt::print("{}\n", j.dump());
      return;
    }
    fmt::print("MPC cycle (N = {}, {} variables, {} rows), {} cycles of a landing at row {}:\n",
               mpc::kHorizon, mpc::kNv, mpc::kNc, inputs.size(), cfg.start_row);
    fmt::print("  {:<16} median {:8.1f} us  p99 {:8.1f} us  max {:8.1f} us  ({} passes)\n",
               "dual_active_set", t_ours.median, t_ours.p99, t_ours.max, opt->passes);
    fmt::print("  {:<16} median {:8.1f} us  p99 {:8.1f} us  max {:8.1f} us  ({} passes)\n",
               alglib.name(), t_base.median, t_base.p99, t_base.max, opt->baseline_passes);
    const Timing c_ours = summarise(cpu_ours);
    fmt::print("  {:<16} median {:8.1f} us  p99 {:8.1f} us  max {:8.1f} us  (thread CPU time)\n",
               "dual_active_set", c_ours.median, c_ours.p99, c_ours.max);
    fmt::print(
        "  {:<16} median {:8.1f} us  p99 {:8.1f} us  max {:8.1f} us  (one LLT of H + solve)\n",
        "floor", t_floor.median, t_floor.p99, t_floor.max);
    fmt::print(
        "  speedup (median) {:.1f}x, cycle / floor {:.2f}, max objective relative difference "
        "{:.2e}\n",
        speedup, over_floor, max_rel);
  });
}

}  // namespace deckland::app
