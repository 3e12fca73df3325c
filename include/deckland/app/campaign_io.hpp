#pragma once
/// @file
/// Monte Carlo campaign plumbing that does not depend on the physics: seeds,
/// sharding, the parallel runner, runs.csv, summary.json statistics, and merge.
///
/// Determinism (DESIGN.md §11): run i of group g uses derive_seed(campaign_seed, g, i),
/// so a run's result does not depend on --jobs or --shard. Shard k/N takes the runs
/// whose global index (over all groups, in file order) is congruent to k-1 mod N.

#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace deckland::app {

/// The touchdown metrics of DESIGN.md §10, in the column order of runs.csv, then the
/// touchdown point in the pad frame (sim::LandingMetrics::touchdown_{x,y}_pad_m).
inline constexpr std::array<std::string_view, 21> kMetricNames = {
    "position_error_m", "horizontal_velocity_error_mps", "vertical_impact_velocity_mps",
    "roll_error_deg", "pitch_error_deg", "yaw_error_deg", "landing_duration_s", "total_time_s",
    "aborted_landings", "touchdown_x_pad_m", "touchdown_y_pad_m",
    // After the first deck contact (sim::PostContactRecord; NaN without one): the largest
    // bounce, tilt against the deck and slide, the settle time, and 0/1 per event (a group's
    // mean is the fraction of its deck contacts that had it).
    "post_bounce_m", "post_tilt_deg", "post_slide_m", "post_settle_time_s", "post_bounced",
    "post_tipped_over", "post_slid_off", "post_hull_contact", "post_water_contact",
    // |estimated - true pad position| at the first contact (the estimator's share) [m].
    "pad_estimate_error_m"};
/// Metrics a runs.csv of an older deckland may lack (read as NaN).
inline constexpr std::size_t kFirstOptionalMetric = 9;

/// One landing of a campaign.
struct RunRecord {
  std::string group;
  std::string method;
  int group_index = 0;  ///< position of the group in the campaign file
  int run_index = 0;    ///< run number within the group
  std::uint64_t seed = 0;
  bool touchdown = false;
  bool success = false;
  std::string outcome;                                ///< "success" or the first failed criterion
  std::array<double, kMetricNames.size()> metrics{};  ///< NaN where not defined
};

/// {mean, std (sample), median, max} of the finite values.
struct SummaryStats {
  double mean = 0.0, std = 0.0, median = 0.0, max = 0.0;
  int count = 0;
};
SummaryStats summarize_values(std::vector<double> values);

/// SplitMix64-based derivation of a run's seed from the campaign seed.
std::uint64_t derive_seed(std::uint64_t campaign_seed, int group_index, int run_index);

/// A --shard K/N selection (1 <= K <= N).
struct Shard {
  int k = 1;
  int n = 1;
  bool contains(long global_index) const { return global_index % n == k - 1; }
};
/// Parses "K/N". @throws ConfigError with a clear message.
Shard parse_shard(const std::string& text);

/// Calls work(i) for i in [0, count) on `jobs` threads; results must be written by
/// index so that the output order does not depend on scheduling. `progress(done)`
/// is called from the worker threads under a lock after each item (may be empty).
void run_parallel(int jobs, int count, const std::function<void(int)>& work,
                  const std::function<void(int)>& progress);

/// A progress bar line on stderr: "[#####.....] 42/100  3.1 s".
std::string progress_line(int done, int total, double elapsed_s);

/// runs.csv: one header line, one row per run, sorted by (group_index, run_index).
void write_runs_csv(const std::string& path, const std::vector<RunRecord>& runs);
/// Columns are found by name; the touchdown_{x,y}_pad_m columns may be absent (an older
/// runs.csv), and are then NaN.
/// @throws ConfigError naming the file and line of a malformed row.
std::vector<RunRecord> read_runs_csv(const std::string& path);

/// The campaign-level description that summary.json echoes.
struct CampaignMeta {
  std::string campaign;
  std::uint64_t seed = 0;
  double wall_s = 0.0;
  nlohmann::json success_criteria = nlohmann::json::object();
  /// Groups in file order: {name, method}.
  std::vector<std::pair<std::string, std::string>> groups;
  nlohmann::json extra = nlohmann::json::object();  ///< merged into the top level
};

/// summary.json of schema deckland.campaign.v1: per group, runs, touchdowns,
/// successes, success_rate, and {mean, std, median, max} of every metric over the
/// runs that touched down.
nlohmann::json summarize_campaign(const CampaignMeta& meta, const std::vector<RunRecord>& runs);

/// Reads the CampaignMeta back from a summary.json (for merge).
CampaignMeta read_campaign_meta(const std::string& summary_path);

/// Merges shard directories (each with runs.csv and summary.json) into out_dir.
/// @throws ConfigError if the shards belong to different campaigns or overlap.
nlohmann::json merge_campaign_dirs(const std::vector<std::string>& dirs,
                                   const std::string& out_dir);

}  // namespace deckland::app
