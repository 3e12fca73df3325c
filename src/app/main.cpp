/// The `deckland` command line. See README.md for the commands and formats.
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "deckland/app/commands.hpp"
#include "deckland/app/yaml_config.hpp"

int main(int argc, char** argv) {
  CLI::App app{"deckland: MPC-FAA landing of a multirotor on a rocking boat deck"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "deckland 0.1.0");
  // Subcommands (keep in the order of commands.hpp):
  deckland::app::add_merge_command(app);
  deckland::app::add_waves_command(app);
  deckland::app::add_mpc_replay_command(app);
  deckland::app::add_bench_command(app);
  deckland::app::add_simulate_command(app);
  deckland::app::add_campaign_command(app);
  deckland::app::add_estimate_command(app);
  deckland::app::add_plot_command(app);
  deckland::app::add_replay_command(app);
  deckland::app::add_report_command(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::RuntimeError& e) {
    return e.get_exit_code();  // a command's own failure, already reported
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    // Every command-line error exits 2, as bad files do.
    std::fprintf(stderr, "error: %s\nRun with --help for the usage.\n", e.what());
    return 2;
  } catch (const deckland::app::ConfigError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
