/// `deckland mpc-replay`: closed-loop MPC landing on a recorded deck (README "mpc-replay").
#include <fmt/format.h>

#include <cstdio>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "deckland/app/commands.hpp"
#include "deckland/app/landing_profile_keys.hpp"
#include "deckland/app/yaml_config.hpp"
#include "replay_landing.hpp"

namespace deckland::app {

namespace {
void write_trace(const std::string& path, const ReplayResult& r) {
  std::ofstream out(path);
  if (!out) throw ConfigError(fmt::format("{}: cannot write the trace", path));
  static constexpr const char* kStates[12] = {"x",     "y",         "z",          "roll",
                                              "pitch", "yaw",       "vx",         "vy",
                                              "vz",    "roll_rate", "pitch_rate", "yaw_rate"};
  out << "t";
  for (const char* s : kStates) out << ',' << s;
  for (const char* s : kStates) out << ",deck_" << s;
  out << ",u1,u2,u3,u4,du1,du2,du3,du4,solve_us,status\n";
  for (const TraceRow& row : r.trace) {
    out << fmt::format("{:.3f}", row.t);
    for (int i = 0; i < 12; ++i) out << fmt::format(",{:.6f}", row.uav(i));
    for (int i = 0; i < 12; ++i) out << fmt::format(",{:.6f}", row.deck(i));
    for (int i = 0; i < 4; ++i) out << fmt::format(",{:.6f}", row.u(i));
    for (int i = 0; i < 4; ++i) out << fmt::format(",{:.6f}", row.du(i));
    out << fmt::format(",{:.2f},{}\n", row.solve_us, mpc::to_string(row.status));
  }
}
}  // namespace

void add_mpc_replay_command(CLI::App& app) {
  struct Options {
    std::string reference = "data/vrx_wamv_deck_states.csv";
    int start_row = 183;
    double start_height = 5.0;
    std::string plant = "linear";
    bool no_faa = false;
    std::string config;
    std::string out;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "mpc-replay", "Closed-loop MPC landing on a recorded deck trajectory (perfect predictor)");
  cmd->add_option("--reference", opt->reference, "Deck CSV (t,x,y,z,roll,...,yaw_rate)")
      ->capture_default_str();
  cmd->add_option("--start-row", opt->start_row, "Row of the deck CSV where the landing starts")
      ->capture_default_str();
  cmd->add_option("--start-height", opt->start_height,
                  "Initial height of the feet above the deck [m]")
      ->capture_default_str()
      ->check(CLI::Range(0.2, 50.0));
  cmd->add_option("--plant", opt->plant, "linear (the MPC's model) or nonlinear (eq. 6-10, RK4)")
      ->capture_default_str()
      ->check(CLI::IsMember({"linear", "nonlinear"}));
  cmd->add_flag("--no-faa", opt->no_faa, "Ablation: flare weights without the FAA terms");
  cmd->add_option("--config", opt->config, "YAML overrides (mpc, limits, weights, landing)");
  cmd->add_option("--out", opt->out, "Per-cycle trace CSV");
  cmd->callback([opt] {
    ReplayConfig cfg;
    if (!opt->config.empty()) load_replay_config(opt->config, cfg);
    cfg.start_row = opt->start_row;
    cfg.start_height_m = opt->start_height;
    cfg.plant = opt->plant == "nonlinear" ? PlantKind::kNonlinear : PlantKind::kLinear;
    cfg.planner.faa = !opt->no_faa;
    const DeckRecording deck = load_deck_csv(opt->reference);
    if (cfg.start_row < 0 || cfg.start_row + mpc::kHorizon >= deck.rows()) {
      throw ConfigError(fmt::format("--start-row: expected a row in [0, {}], got {}",
                                    deck.rows() - 1 - mpc::kHorizon, cfg.start_row));
    }
    const ReplayResult r = run_replay(deck, cfg);
    if (!opt->out.empty()) write_trace(opt->out, r);

    const double med = percentile(r.solve_us, 50.0), p99 = percentile(r.solve_us, 99.0);
    nlohmann::json j;
    if (r.touched_down) {
      fmt::print(
          "touchdown after {:.2f} s: position error {:.3f} m, roll {:+.2f} deg, pitch {:+.2f} "
          "deg, yaw {:+.2f} deg, impact {:.3f} m/s; {} cycles ({} fallbacks), solve median "
          "{:.1f} us, p99 {:.1f} us\n",
          r.touchdown_time_s, r.position_error_m, r.roll_error_deg, r.pitch_error_deg,
          r.yaw_error_deg, r.vertical_impact_velocity_mps, r.cycles, r.fallbacks, med, p99);
      j["touchdown_time_s"] = r.touchdown_time_s;
      j["position_error_m"] = r.position_error_m;
      j["roll_error_deg"] = r.roll_error_deg;
      j["pitch_error_deg"] = r.pitch_error_deg;
      j["yaw_error_deg"] = r.yaw_error_deg;
      j["vertical_impact_velocity_mps"] = r.vertical_impact_velocity_mps;
    } else {
      fmt::print("no touchdown before the end of the recording ({} cycles)\n", r.cycles);
      for (const char* k : {"touchdown_time_s", "position_error_m", "roll_error_deg",
                            "pitch_error_deg", "yaw_error_deg", "vertical_impact_velocity_mps"}) {
        j[k] = nullptr;
      }
    }
    j["cycles"] = r.cycles;
    j["solve_us_median"] = med;
    j["solve_us_p99"] = p99;
    j["touched_down"] = r.touched_down;
    j["fallbacks"] = r.fallbacks;
    j["horizontal_velocity_error_mps"] =
        r.touched_down ? nlohmann::json(r.horizontal_velocity_error_mps) : nlohmann::json(nullptr);
    j["start_row"] = cfg.start_row;
    j["plant"] = opt->plant;
    j["faa"] = cfg.planner.faa;
    j["tilt_consistent_reference"] = cfg.planner.faa && cfg.planner.tilt_consistent_reference;
    j["landing_profile"] = landing_profile_json(cfg.landing);
    std::fflush(stdout);
    fmt::print("{}\n", j.dump());
    if (!r.touched_down) throw CLI::RuntimeError(1);
  });
}

}  // namespace deckland::app
