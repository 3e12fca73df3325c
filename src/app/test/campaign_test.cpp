// Campaign determinism (--jobs, --shard + merge) and the simulate outputs, on a tiny
// campaign of short landings: the UAV starts in FOLLOW above the pad (start_phase follow)
// on a Calm sea, so each run is a descent of a few metres.
#include "deckland/app/campaign.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "deckland/app/simulate.hpp"

namespace deckland::app {
namespace {

namespace fs = std::filesystem;

fs::path test_dir(const std::string& name) {
  const fs::path d = fs::path(testing::TempDir()) / "deckland_campaign_test" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

constexpr const char* kShortScenario =
    "name: short\n"
    "start_phase: follow\n"
    "time_limit_s: 40\n"
    "usv_history_s: 10\n"
    "sea: {preset: calm}\n"
    "usv: {mode: drift, current_mps: [0.2, 0.0]}\n"
    "randomize:\n"
    "  usv.start.heading_deg: [-180, 180]\n";

/// Writes the tiny campaign (2 groups x 2 runs) and returns its path.
std::string write_campaign(const fs::path& dir) {
  std::ofstream(dir / "short.yaml") << kShortScenario;
  std::ofstream(dir / "campaign.yaml") << "name: tiny\n"
                                          "seed: 5\n"
                                          "runs: 2\n"
                                          "groups:\n"
                                          "  - name: calm\n"
                                          "    scenario: short.yaml\n"
                                          "  - name: slight\n"
                                          "    scenario: short.yaml\n"
                                          "    set: {sea: {preset: slight}}\n"
                                          "    randomize: {usv.start.x_m: [-20, 20]}\n";
  return (dir / "campaign.yaml").string();
}

// --timing-repeats flies each run again: the same landing every time, and the timings of
// one flight (the one with the lowest cycle maximum), not of all of them merged.
TEST(Campaign, TimingRepeatsFlyTheSameLandingAndKeepOneFlightsTimings) {
  const fs::path dir = test_dir("repeats");
  const CampaignSpec spec = load_campaign(write_campaign(dir));
  CampaignOptions o;
  o.jobs = 1;
  o.shard = Shard{1, 4};  // one run
  o.sharded = true;
  o.out_dir = (dir / "once").string();
  const nlohmann::json once = run_campaign(spec, o);
  o.timing_repeats = 3;
  o.out_dir = (dir / "thrice").string();
  const nlohmann::json thrice = run_campaign(spec, o);
  EXPECT_EQ(read_text(dir / "once" / "runs.csv"), read_text(dir / "thrice" / "runs.csv"));
  EXPECT_EQ(once["timing"]["repeats"], 1);
  EXPECT_EQ(thrice["timing"]["repeats"], 3);
  const long cycles = once["timing"]["onboard_cycle_us"]["count"].get<long>();
  EXPECT_GT(cycles, 100);
  EXPECT_EQ(thrice["timing"]["onboard_cycle_us"]["count"].get<long>(), cycles);
}

TEST(Campaign, RunsCsvIsIdenticalForAnyJobsAndShards) {
  const fs::path dir = test_dir("determinism");
  const std::string path = write_campaign(dir);
  const CampaignSpec spec = load_campaign(path);
  ASSERT_EQ(spec.groups.size(), 2u);
  EXPECT_EQ(spec.total_runs(), 4);

  CampaignOptions o;
  o.jobs = 1;
  o.out_dir = (dir / "jobs1").string();
  const nlohmann::json s1 = run_campaign(spec, o);
  o.jobs = 2;
  o.out_dir = (dir / "jobs2").string();
  run_campaign(spec, o);
  const std::string csv1 = read_text(dir / "jobs1" / "runs.csv");
  EXPECT_EQ(csv1, read_text(dir / "jobs2" / "runs.csv"));

  for (int k = 1; k <= 2; ++k) {
    o.jobs = 1;
    o.shard = Shard{k, 2};
    o.sharded = true;
    o.out_dir = (dir / ("shard" + std::to_string(k))).string();
    const nlohmann::json sk = run_campaign(spec, o);
    EXPECT_EQ(sk["runs"], 2);
    EXPECT_EQ(sk["shard"], std::to_string(k) + "/2");
  }
  const nlohmann::json merged = merge_campaign_dirs(
      {(dir / "shard1").string(), (dir / "shard2").string()}, (dir / "merged").string());
  EXPECT_EQ(csv1, read_text(dir / "merged" / "runs.csv"));
  EXPECT_FALSE(merged.contains("shard"));
  // The process's memory: sampled after the first min(100, runs) landings and at the end
  // (bench/soak checks their ratio); a merge keeps each shard's.
  const nlohmann::json& res = s1["resources"];
  EXPECT_EQ(res["first_landings"], 4);
  EXPECT_GT(res["rss_kib_after_first"].get<long>(), 1000);
  // The peak comes from getrusage, whose high-water mark the kernel updates lazily: it can
  // lag VmRSS by a few pages (measured under ASan), so only its presence is checked.
  EXPECT_GT(res["rss_kib_peak"].get<long>(), 1000);
  EXPECT_FALSE(merged.contains("resources"));
  ASSERT_EQ(merged["shard_resources"].size(), 2u);
  EXPECT_EQ(merged["shard_resources"][1]["first_landings"], 2);
  // The on-board timing: every landing plans in every phase; the merge adds the shards'
  // histograms, so it counts what the whole campaign counted.
  const nlohmann::json& tm = s1["timing"];
  for (const char* phase : {"navigation", "follow", "landing"}) {
    const nlohmann::json& st = tm["planner_solve_us"][phase];
    EXPECT_GT(st["count"].get<long>(), 4) << phase;
    EXPECT_GT(st["p99"].get<double>(), 0.0) << phase;
    EXPECT_GE(st["max"].get<double>(), st["p99"].get<double>()) << phase;
    EXPECT_EQ(merged["timing"]["planner_solve_us"][phase]["count"], st["count"]) << phase;
  }
  EXPECT_EQ(merged["timing"]["onboard_cycle_us"]["count"], tm["onboard_cycle_us"]["count"]);
  EXPECT_EQ(tm["groups"].size(), 2u);

  // The runs really differ (seeds, and the boat heading drawn from them), so equal files
  // are not equal by accident.
  const std::vector<RunRecord> runs = read_runs_csv((dir / "jobs1" / "runs.csv").string());
  ASSERT_EQ(runs.size(), 4u);
  std::set<std::uint64_t> seeds;
  std::set<double> times;
  for (const RunRecord& r : runs) {
    seeds.insert(r.seed);
    times.insert(r.metrics[7]);  // total_time_s
    EXPECT_EQ(r.seed, derive_seed(5, r.group_index, r.run_index));
  }
  EXPECT_EQ(seeds.size(), 4u);
  EXPECT_GT(times.size(), 1u);

  // summary.json has the shape.
  EXPECT_EQ(s1["schema"], "deckland.campaign.v1");
  EXPECT_EQ(s1["campaign"], "tiny");
  EXPECT_EQ(s1["seed"], 5);
  EXPECT_EQ(s1["runs"], 4);
  EXPECT_TRUE(s1["success_criteria"].contains("max_vertical_impact_mps"));
  ASSERT_EQ(s1["groups"].size(), 2u);
  const auto& g = s1["groups"][1];
  EXPECT_EQ(g["name"], "slight");
  EXPECT_EQ(g["method"], "mpc-faa");
  EXPECT_EQ(g["runs"], 2);
  for (const char* key : {"touchdowns", "successes", "success_rate", "metrics"}) {
    EXPECT_TRUE(g.contains(key)) << key;
  }
  for (auto name : kMetricNames) {
    for (const char* f : {"mean", "std", "median", "max"}) {
      EXPECT_TRUE(g["metrics"][std::string(name)].contains(f)) << name << "." << f;
    }
  }
}

TEST(Campaign, SeedAndRunsOptionsOverrideTheFile) {
  const fs::path dir = test_dir("options");
  const std::string path = write_campaign(dir);
  const CampaignSpec spec = load_campaign(path);
  EXPECT_EQ(spec.seed, 5u);
  EXPECT_EQ(spec.name, "tiny");
  EXPECT_EQ(spec.groups[1].method, "mpc-faa");
  EXPECT_EQ(spec.groups[1].source.extra_ranges.size(), 1u);
  EXPECT_EQ(load_campaign(path, std::nullopt, 6).seed, 6u);  // --seed
  const CampaignSpec more = load_campaign(path, 7);          // --runs: every group
  EXPECT_EQ(more.groups[0].runs, 7);
  EXPECT_EQ(more.groups[1].runs, 7);
  EXPECT_EQ(more.total_runs(), 14);
}

TEST(Campaign, APairedGroupFliesTheSeedsOfTheGroupItNames) {
  // seed_group: the second group's runs take the first group's seeds (an ablation on the
  // same landings); without it every group has its own; beyond the groups it is an error.
  const fs::path dir = test_dir("paired");
  std::ofstream(dir / "short.yaml") << kShortScenario;
  std::ofstream(dir / "c.yaml") << "seed: 5\nruns: 2\ngroups:\n"
                                   "  - {name: a, scenario: short.yaml}\n"
                                   "  - {name: b, scenario: short.yaml, seed_group: 0}\n"
                                   "  - {name: c, scenario: short.yaml}\n";
  const CampaignSpec spec = load_campaign((dir / "c.yaml").string());
  ASSERT_EQ(spec.groups.size(), 3u);
  EXPECT_EQ(spec.groups[0].seed_group, 0);
  EXPECT_EQ(spec.groups[1].seed_group, 0);
  EXPECT_EQ(spec.groups[2].seed_group, 2);
  const RunRecord a = run_campaign_run(spec, 0, 1);
  const RunRecord b = run_campaign_run(spec, 1, 1);
  const RunRecord c = run_campaign_run(spec, 2, 1);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_NE(a.seed, c.seed);
  // The same scenario and seed: the same landing.
  for (std::size_t k = 0; k < a.metrics.size(); ++k) {
    EXPECT_TRUE(a.metrics[k] == b.metrics[k] ||
                (std::isnan(a.metrics[k]) && std::isnan(b.metrics[k])))
        << kMetricNames[k];
  }
  std::ofstream(dir / "d.yaml") << "groups:\n  - {name: a, scenario: short.yaml, seed_group: 1}\n";
  EXPECT_THROW(load_campaign((dir / "d.yaml").string()), ConfigError);
}

TEST(Campaign, FileErrorsNameFileAndLine) {
  const fs::path dir = test_dir("errors");
  std::ofstream(dir / "short.yaml") << kShortScenario;
  std::ofstream(dir / "c.yaml") << "name: c\ngroups:\n  - scenario: short.yaml\n"
                                   "    set: {sea.amplitude_m: 7}\n";
  std::string msg;
  try {
    load_campaign((dir / "c.yaml").string());
  } catch (const ConfigError& e) {
    msg = e.what();
  }
  EXPECT_EQ(msg, (dir / "c.yaml").string() +
                     ":4: groups[0].set: sea.amplitude_m: expected a number in [0, 4], got '7'");
  std::ofstream(dir / "d.yaml") << "groups:\n  - scenario: short.yaml\n    rnus: 3\n";
  msg.clear();
  try {
    load_campaign((dir / "d.yaml").string());
  } catch (const ConfigError& e) {
    msg = e.what();
  }
  EXPECT_EQ(msg, (dir / "d.yaml").string() +
                     ":3: groups[0].rnus: expected a known key, got an unknown key 'rnus'");
}

TEST(Simulate, WritesRunJsonAndTraceCsv) {
  const fs::path dir = test_dir("simulate");
  std::ofstream(dir / "short.yaml") << kShortScenario;
  const LoadedScenario loaded = load_scenario_file((dir / "short.yaml").string(), {}, 3);
  const SimulationResult run = simulate(loaded, (dir / "trace.csv").string());
  const nlohmann::json j = run_json(loaded, run);
  for (const char* key : {"schema", "scenario", "seed", "randomized", "metrics", "success",
                          "outcome", "success_criteria", "events", "counters"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["schema"], "deckland.run.v1");
  EXPECT_EQ(j["seed"], 3);
  EXPECT_EQ(j["scenario"]["start_phase"], "follow");
  EXPECT_TRUE(j["randomized"].contains("usv.start.heading_deg"));
  for (auto name : kMetricNames) EXPECT_TRUE(j["metrics"].contains(std::string(name))) << name;
  ASSERT_FALSE(j["events"].empty());
  double t_prev = -1.0;
  for (const auto& e : j["events"]) {
    EXPECT_GE(e["t_s"].get<double>(), t_prev);
    t_prev = e["t_s"].get<double>();
    EXPECT_TRUE(e.contains("from") && e.contains("to") && e.contains("reason"));
  }
  if (run.result.counters.plans > 0) {
    EXPECT_EQ(j["planner_solve_time_s"]["count"].get<long>(),
              static_cast<long>(run.solve_times.seconds.size()));
  }

  // trace.csv: the header, then one row per TraceRow with as many fields.
  std::ifstream in(dir / "trace.csv");
  std::string header, line;
  std::getline(in, header);
  std::string expected;
  for (const auto& c : trace_csv_columns()) expected += (expected.empty() ? "" : ",") + c;
  EXPECT_EQ(header, expected);
  for (const char* col : {"t_s", "uav_x_m", "deck_z_m", "est_x_m", "ref_z_m", "state", "phase",
                          "mpc_iterations", "thrust_cmd_n"}) {
    EXPECT_NE(header.find(col), std::string::npos) << col;
  }
  long rows = 0;
  const auto ncols = static_cast<long>(trace_csv_columns().size());
  while (std::getline(in, line)) {
    ++rows;
    EXPECT_EQ(std::count(line.begin(), line.end(), ',') + 1, ncols) << "row " << rows;
  }
  EXPECT_EQ(rows, run.trace_rows);
  EXPECT_GT(rows, 10);
  // The summary names the outcome and the timeline.
  const std::string text = format_run_summary(j);
  EXPECT_NE(text.find(j["outcome"].get<std::string>()), std::string::npos);
  EXPECT_NE(text.find("timeline"), std::string::npos);
}

}  // namespace
}  // namespace deckland::app
