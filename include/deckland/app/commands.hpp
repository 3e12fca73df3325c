#pragma once
/// @file
/// The `deckland` subcommands. Each lives in src/app/cmd_<name>.cpp and adds itself
/// to the CLI11 application; main.cpp calls every add_*_command.

#include <CLI/CLI.hpp>

namespace deckland::app {

// (one declaration per command; keep in the order of main.cpp)
void add_merge_command(CLI::App& app);
void add_waves_command(CLI::App& app);
void add_mpc_replay_command(CLI::App& app);
void add_bench_command(CLI::App& app);
void add_simulate_command(CLI::App& app);
void add_campaign_command(CLI::App& app);
void add_estimate_command(CLI::App& app);
void add_plot_command(CLI::App& app);
void add_replay_command(CLI::App& app);
void add_report_command(CLI::App& app);

}  // namespace deckland::app
