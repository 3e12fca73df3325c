#pragma once
/// @file
/// Monte Carlo campaigns (`deckland campaign`, README "Campaigns"): the campaign file,
/// the runs, and the output directory. The seeds, shards, parallel runner and output
/// formats are campaign_io.hpp's.
///
/// Campaign file:
///   name: campaign-drift-moderate
///   seed: 1            # campaign seed (--seed overrides)
///   runs: 100          # runs per group (a group's own `runs`, then --runs, override)
///   groups:
///     - name: drift-moderate
///       scenario: drift-moderate.yaml     # relative to the campaign file
///       set: {method: mpc-faa}            # overrides, dotted keys, before the ranges
///       randomize: {uav.start.distance_m: [40, 60]}  # added to the scenario's ranges
///       seed_group: 0                     # optional: take group 0's seeds (paired runs)
///
/// Run i of group g: seed derive_seed(campaign seed, s, i), s = g unless the group's
/// seed_group names another (an ablation then flies the same landings); its randomisation is drawn
/// from that seed only (scenario_loader.hpp), and the world derives every random stream
/// from it, so a run's result does not depend on --jobs or --shard.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "deckland/app/campaign_io.hpp"
#include "deckland/app/scenario_loader.hpp"
#include "deckland/onboard/cycle_timing.hpp"

namespace deckland::app {

struct CampaignGroup {
  std::string name;
  ScenarioSource source;  ///< the scenario file with the group's overrides and ranges
  int runs = 0;
  /// The group whose seeds this group's runs take (its own index unless the file's
  /// `seed_group` pairs it with another: the same landings, e.g. for an ablation).
  int seed_group = 0;
  std::string method;               ///< from the resolved scenario
  nlohmann::json success_criteria;  ///< from the resolved scenario
};

struct CampaignSpec {
  std::string path;
  std::string name;
  std::string description;
  std::uint64_t seed = 1;
  std::vector<CampaignGroup> groups;
  long total_runs() const;
};

/// Loads a campaign file and checks every group's scenario with its overrides and every
/// range at both ends, so that a bad key or range fails before any run starts. `runs` and
/// `seed` override the file's.
/// @throws ConfigError naming the file and line.
CampaignSpec load_campaign(const std::string& path, const std::optional<int>& runs = std::nullopt,
                           const std::optional<std::uint64_t>& seed = std::nullopt);

/// One run of a campaign (pure function of the spec, g and i). The on-board stack's
/// timings (wall clock, not a function of anything) are merged into `timings` if given.
RunRecord run_campaign_run(const CampaignSpec& spec, int group_index, int run_index,
                           onboard::CycleTimings* timings = nullptr);

struct CampaignOptions {
  int jobs = 1;
  Shard shard{};
  bool sharded = false;   ///< --shard was given (adds "shard": "K/N" to summary.json)
  std::string out_dir;    ///< runs.csv and summary.json go here
  bool progress = false;  ///< progress bar on stderr
  /// Each run is flown this many times (1-10). A landing is a pure function of its seed, so
  /// every flight must come out the same (else the campaign fails); the timings kept are
  /// those of the flight with the lowest on-board cycle maximum. A wall-clock maximum on a
  /// shared machine can be another process's time slice; a cost of the computation itself
  /// recurs in every flight (README "Real-time").
  int timing_repeats = 1;
};

/// Runs the campaign's runs of this shard on `jobs` threads, writes out_dir/runs.csv and
/// out_dir/summary.json, and returns the summary.
nlohmann::json run_campaign(const CampaignSpec& spec, const CampaignOptions& options);

/// The per-group table printed by `deckland campaign`.
std::string format_campaign_table(const nlohmann::json& summary);

}  // namespace deckland::app
