/// `deckland report DIR [--format markdown|json]`: the per-setup, per-method table of a
/// campaign output directory (app/report.hpp, README "Comparison with MPC-NE").
#include <fmt/format.h>

#include <memory>
#include <string>

#include "deckland/app/commands.hpp"
#include "deckland/app/report.hpp"
#include "deckland/app/yaml_config.hpp"

namespace deckland::app {

void add_report_command(CLI::App& app) {
  struct Options {
    std::string dir;
    std::string format = "markdown";
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "report", "Table per setup and method of a campaign directory (runs.csv, summary.json)");
  cmd->add_option("dir", opt->dir, "Campaign output directory")->required();
  cmd->add_option("--format", opt->format, "markdown (default) or json");
  cmd->callback([opt] {
    if (opt->format != "markdown" && opt->format != "json") {
      throw ConfigError(
          fmt::format("--format: expected one of markdown|json, got '{}'", opt->format));
    }
    const Report rep = build_report(opt->dir);
    if (opt->format == "json") {
      fmt::print("{}\n", report_json(rep).dump(2));
    } else {
      fmt::print("{}", format_report_markdown(rep));
    }
  });
}

}  // namespace deckland::app
