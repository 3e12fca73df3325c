#pragma once
/// @file
/// The on-board timing (onboard::CycleTimings) in run.json and summary.json: statistics
/// per planner phase and of the whole on-board cycle, and the histograms themselves so that
/// `deckland merge` combines shards exactly.

#include <array>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "deckland/onboard/cycle_timing.hpp"

namespace deckland::app {

/// The JSON keys of onboard::kTimedPhases, in that order.
inline constexpr std::array<std::string_view, onboard::kTimedPhases.size()> kTimedPhaseKeys{
    "navigation", "follow", "landing"};

/// {"planner_solve_us": {"navigation": S, "follow": S, "landing": S}, "onboard_cycle_us": S}
/// with S = {"count", "mean", "median", "p99", "max"} [us] (null statistics when empty).
nlohmann::json timing_stats_json(const onboard::CycleTimings& t);

/// The histograms: the same keys, each {"sum_us", "max_us", "bins": [[bin, count], ...]}
/// with the non-empty bins of onboard::DurationHistogram.
nlohmann::json timing_histograms_json(const onboard::CycleTimings& t);

/// Reads timing_histograms_json's output back.
/// @throws ConfigError naming `where` and the key for anything else.
onboard::CycleTimings timing_from_histograms_json(const nlohmann::json& j,
                                                  const std::string& where);

/// summary.json's "timing": per group the statistics and the histograms, and the statistics
/// over all groups; `jobs` is how many landings ran at once (they share the cores), and
/// `repeats` how many times each run was flown (the timings of its flight with the lowest
/// cycle maximum are kept: CampaignOptions::timing_repeats).
nlohmann::json campaign_timing_json(const std::map<std::string, onboard::CycleTimings>& groups,
                                    int jobs, int repeats = 1);

/// The per-group timings of a summary.json "timing" (campaign_timing_json's output).
/// @throws ConfigError naming `where` and the key.
std::map<std::string, onboard::CycleTimings> campaign_timing_from_json(const nlohmann::json& j,
                                                                       const std::string& where);

}  // namespace deckland::app
