/// `deckland simulate SCENARIO.yaml [--seed N] [--out DIR] [--set key=value]...`: one
/// landing; writes DIR/run.json and DIR/trace.csv and prints a summary (README "CLI").
#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "deckland/app/commands.hpp"
#include "deckland/app/scenario_loader.hpp"
#include "deckland/app/simulate.hpp"

namespace deckland::app {

void add_simulate_command(CLI::App& app) {
  struct Options {
    std::string scenario;
    std::optional<std::uint64_t> seed;
    std::string out = "out/simulate";
    std::vector<std::string> set;
    bool no_trace = false;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("simulate", "Run one closed-loop landing of a scenario");
  cmd->add_option("scenario", opt->scenario, "Scenario YAML file")->required();
  cmd->add_option("--seed", opt->seed,
                  "Run seed: randomisation, wave phases, sensor noise (default: the file's seed)");
  cmd->add_option("--out", opt->out, "Output directory for run.json, trace.csv and plan.csv");
  cmd->add_option("--set", opt->set, "Override a scenario key before loading: key.path=value")
      ->allow_extra_args(false);
  cmd->add_flag("--no-trace", opt->no_trace, "Do not write trace.csv and plan.csv");
  cmd->add_flag("--json", opt->json, "Print run.json instead of the summary");
  cmd->callback([opt] {
    const LoadedScenario loaded = load_scenario_file(opt->scenario, opt->set, opt->seed);
    std::filesystem::create_directories(opt->out);
    const std::string trace =
        opt->no_trace ? std::string() : (std::filesystem::path(opt->out) / "trace.csv").string();
    const std::string plan =
        opt->no_trace ? std::string() : (std::filesystem::path(opt->out) / "plan.csv").string();
    const SimulationResult run = simulate(loaded, trace, plan);
    const nlohmann::json j = run_json(loaded, run);
    const std::string run_path = (std::filesystem::path(opt->out) / "run.json").string();
    std::ofstream out(run_path);
    if (!out) throw std::runtime_error(fmt::format("{}: cannot write", run_path));
    out << j.dump(2) << '\n';
    if (opt->json) {
      fmt::print("{}\n", j.dump(2));
    } else {
      fmt::print("{}", format_run_summary(j));
      fmt::print("  -> {}{}\n", run_path, trace.empty() ? "" : ", " + trace + ", " + plan);
    }
  });
}

}  // namespace deckland::app
