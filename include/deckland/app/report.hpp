#pragma once
/// @file
/// `deckland report DIR`: the per-setup, per-method comparison table of a campaign output
/// directory (DIR/runs.csv and DIR/summary.json, written by `deckland campaign` or `merge`),
/// as in the paper's §5.6 (Fig. 13-14).
///
/// Setup and method of a group: a group named "<setup>/<method>" (split at the last '/',
/// e.g. "a0.5-T5/mpc-faa", scenarios/paper/comparison.yaml) belongs to setup "<setup>"; a
/// group without '/' is its own setup. The method is the group's resolved scenario method
/// from summary.json. Setups are listed in the order of their first group in the campaign
/// file, and the groups of a setup in file order.
///
/// Statistics of a group: success rate and failures (runs - successes) over all its runs;
/// aborted landings summed over all its runs; every touchdown metric (mean, sample std, max)
/// over the runs that touched down, as summary.json does (NaN / null when none did).

#include <nlohmann/json.hpp>

#include <array>
#include <string>
#include <utility>
#include <vector>

#include "deckland/app/campaign_io.hpp"

namespace deckland::app {

struct ReportGroup {
  std::string group;   ///< the campaign group name
  std::string setup;   ///< before the last '/', or the whole name
  std::string method;  ///< from summary.json
  int runs = 0;
  int successes = 0;
  int touchdowns = 0;
  long aborted_landings = 0;  ///< summed over the runs
  SummaryStats position_error_m{};
  SummaryStats landing_duration_s{};
  SummaryStats vertical_impact_velocity_mps{};
  SummaryStats roll_error_deg{};
  SummaryStats pitch_error_deg{};
  /// Runs per outcome (runs.csv "outcome"), in kOutcomeOrder; outcomes no run had are left
  /// out. A name outside kOutcomeOrder is a malformed runs.csv (build_report throws).
  std::vector<std::pair<std::string, int>> outcomes;
  /// After the first deck contact (runs.csv post_*; runs without a judged contact left out):
  /// the contacts judged, how many had each event, how many settled, and the largest bounce.
  struct PostContact {
    int judged = 0, bounced = 0, tipped_over = 0, slid_off = 0, hull_contact = 0, water_contact = 0,
        settled = 0;
    double max_bounce_m = 0.0;
    SummaryStats settle_time_s{};
  } post{};
  /// |estimated - true pad position| at the first contact [m].
  SummaryStats pad_estimate_error_m{};
  int failures() const { return runs - successes; }
  double success_rate() const;  ///< NaN without runs
};

struct Report {
  std::string campaign;
  std::string dir;
  nlohmann::json success_criteria = nlohmann::json::object();
  std::vector<std::string> setups;  ///< in campaign-file order
  std::vector<ReportGroup> groups;  ///< grouped by setup (setups order), file order within
};

/// The order of the outcome columns: success, then the safe ends, then the failures
/// (sim::Outcome's names).
inline constexpr std::array<const char*, 15> kOutcomeOrder{
    "success",      "safe_abort",  "time_limit",      "aborted",     "water_contact",
    "hull_contact", "outside_pad", "impact_too_fast", "roll_error",  "pitch_error",
    "bounced",      "tipped_over", "slid_off",        "not_settled", "diverged"};

/// The setup part of a group name (before the last '/'; the whole name without one).
std::string setup_of_group(const std::string& group_name);

/// Reads DIR/runs.csv and DIR/summary.json.
/// @throws ConfigError naming the file for a missing directory or file, malformed CSV or
/// JSON, or runs that do not belong to the groups of summary.json.
Report build_report(const std::string& dir);

/// Two Markdown tables: a row per group, rows grouped by setup, a column per statistic; then
/// the runs per outcome, a column per outcome any run had.
std::string format_report_markdown(const Report& report);

/// Schema "deckland.report.v1": {schema, campaign, dir, success_criteria, setups: [{setup,
/// methods: [{group, method, runs, successes, failures, success_rate, touchdowns,
/// aborted_landings, position_error_m: {mean, std, count}, landing_duration_s: {mean, std,
/// count}, vertical_impact_velocity_mps: {mean, max, count}, roll_error_deg: {std, mean,
/// count}, pitch_error_deg: {std, mean, count}, outcomes: {name: runs}}]}]}; NaN is null.
nlohmann::json report_json(const Report& report);

}  // namespace deckland::app
