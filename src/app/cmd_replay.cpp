/// `deckland replay DIR [--html FILE] [--rate HZ]`: one self-contained HTML page that
/// replays a run directory of `deckland simulate` in 3D (README "Replay"): the run's own
/// Gerstner sea (run.json waves), the boat and pad as recorded, the UAV with the MPC's
/// planned horizon ahead of it (plan.csv), the
/// state and phase, and the touchdown metrics. Debian's three.js (libjs-three) is read
/// from /usr/share/javascript/three when the page is written and inlined into it.
#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "deckland/app/commands.hpp"
#include "deckland/app/replay_page.hpp"
#include "deckland/app/tool_files.hpp"
#include "deckland/app/yaml_config.hpp"

namespace deckland::app {
namespace fs = std::filesystem;

void add_replay_command(CLI::App& app) {
  struct Options {
    std::string dir;
    std::string html;
    std::string three_dir = "/usr/share/javascript/three";
    double rate_hz = 50.0;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "replay", "Write a self-contained 3D replay page (HTML) of a run directory (simulate)");
  cmd->add_option("dir", opt->dir, "Run directory (run.json, trace.csv, plan.csv)")->required();
  cmd->add_option("--html", opt->html, "Output HTML file (default: DIR/replay.html)");
  cmd->add_option("--rate", opt->rate_hz, "Most trace rows per second kept in the page [Hz]")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--three-dir", opt->three_dir, "Debian's three.js folder (package libjs-three)");
  cmd->callback([opt] {
    const fs::path dir(opt->dir);
    const fs::path run_path = dir / "run.json";
    const fs::path trace_path = dir / "trace.csv";
    const fs::path plan_path = dir / "plan.csv";
    if (!fs::is_regular_file(run_path) || !fs::is_regular_file(trace_path)) {
      throw ConfigError(fmt::format(
          "{}: not a run directory (needs run.json and trace.csv from deckland simulate)",
          opt->dir));
    }
    if (!fs::is_regular_file(plan_path)) {
      throw ConfigError(fmt::format(
          "{}: no plan.csv (the MPC's planned horizons, written by deckland simulate since "
          "plan.csv was added): run deckland simulate again",
          opt->dir));
    }
    const fs::path three = fs::path(opt->three_dir) / fs::path(kDebianThreeJs).filename();
    const fs::path orbit = fs::path(opt->three_dir) / "examples/js/controls/OrbitControls.js";
    for (const fs::path& p : {three, orbit}) {
      if (!fs::is_regular_file(p)) {
        throw std::runtime_error(fmt::format(
            "{} is missing: deckland replay inlines Debian's three.js; install the package "
            "libjs-three (apt-get install libjs-three, or scripts/deps)",
            p.string()));
      }
    }
    nlohmann::json run;
    try {
      run = nlohmann::json::parse(read_text_file(run_path));
    } catch (const nlohmann::json::parse_error& e) {
      throw ConfigError(fmt::format("{}: invalid JSON: {}", run_path.string(), e.what()));
    }
    const nlohmann::json data =
        replay_data(run, run_path.string(), read_text_file(trace_path), trace_path.string(),
                    read_text_file(plan_path), plan_path.string(), opt->rate_hz);
    const std::string page = build_replay_html(read_text_file(find_tool_file("replay/viewer.html")),
                                               read_text_file(find_tool_file("replay/viewer.js")),
                                               read_text_file(three), read_text_file(orbit), data);
    const fs::path out = opt->html.empty() ? dir / "replay.html" : fs::path(opt->html);
    if (out.has_parent_path()) fs::create_directories(out.parent_path());
    std::ofstream f(out, std::ios::binary);
    f << page;
    f.close();
    if (!f) throw std::runtime_error(fmt::format("{}: cannot write", out.string()));
    fmt::print("{}: {} rows, {:.1f} s, {:.0f} kB (open it in a browser; it needs no network)\n",
               out.string(), data["trace"]["t"].size(),
               data["trace"]["t"].back().get<double>() - data["trace"]["t"].front().get<double>(),
               static_cast<double>(page.size()) / 1024.0);
  });
}

}  // namespace deckland::app
