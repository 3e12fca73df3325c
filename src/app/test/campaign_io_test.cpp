#include "deckland/app/campaign_io.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include "deckland/app/timing_json.hpp"
#include "deckland/app/yaml_config.hpp"

namespace deckland::app {
namespace {

TEST(CampaignIo, SummaryStatsOfKnownValues) {
  const SummaryStats s = summarize_values({1.0, 2.0, 3.0, 4.0, std::nan("")});
  EXPECT_EQ(s.count, 4);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_DOUBLE_EQ(s.max, 4.0);
  EXPECT_NEAR(s.std, std::sqrt(5.0 / 3.0), 1e-12);
  EXPECT_TRUE(std::isnan(summarize_values({}).mean));
}

TEST(CampaignIo, SeedsAreDistinctAndStable) {
  std::set<std::uint64_t> seeds;
  for (int g = 0; g < 10; ++g) {
    for (int i = 0; i < 100; ++i) {
      seeds.insert(derive_seed(1, g, i));
    }
  }
  EXPECT_EQ(seeds.size(), 1000u);
  EXPECT_EQ(derive_seed(7, 2, 3), derive_seed(7, 2, 3));
  EXPECT_NE(derive_seed(7, 2, 3), derive_seed(8, 2, 3));
}

TEST(CampaignIo, ShardParsingAndPartition) {
  const Shard s = parse_shard("2/3");
  EXPECT_EQ(s.k, 2);
  EXPECT_EQ(s.n, 3);
  EXPECT_THROW(parse_shard("0/3"), ConfigError);
  EXPECT_THROW(parse_shard("4/3"), ConfigError);
  EXPECT_THROW(parse_shard("a/b"), ConfigError);
  EXPECT_THROW(parse_shard("3"), ConfigError);
  // Every index lands in exactly one shard.
  for (long i = 0; i < 50; ++i) {
    int owners = 0;
    for (int k = 1; k <= 3; ++k) {
      owners += Shard{k, 3}.contains(i) ? 1 : 0;
    }
    EXPECT_EQ(owners, 1);
  }
}

TEST(CampaignIo, RunParallelCoversEveryIndexOnce) {
  std::vector<int> hits(257, 0);
  int last_progress = 0;
  run_parallel(
      2, static_cast<int>(hits.size()), [&](int i) { hits[static_cast<std::size_t>(i)] += 1; },
      [&](int done) { last_progress = done; });
  for (int h : hits) {
    EXPECT_EQ(h, 1);
  }
  EXPECT_EQ(last_progress, 257);
}

RunRecord make_run(int g, int i, bool touchdown, double pos) {
  RunRecord r;
  r.group = g == 0 ? "calm" : "rough";
  r.method = "mpc-faa";
  r.group_index = g;
  r.run_index = i;
  r.seed = derive_seed(1, g, i);
  r.touchdown = touchdown;
  r.success = touchdown && pos < 1.0;
  r.outcome = r.success ? "success" : "missed_pad";
  r.metrics.fill(touchdown ? 0.5 : std::nan(""));
  r.metrics[0] = touchdown ? pos : std::nan("");
  return r;
}

TEST(CampaignIo, CsvRoundTripAndShardMergeEqualsWhole) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "deckland_campaign_io_test";
  fs::remove_all(dir);
  CampaignMeta meta;
  meta.campaign = "t";
  meta.seed = 1;
  meta.groups = {{"calm", "mpc-faa"}, {"rough", "mpc-faa"}};
  std::vector<RunRecord> all;
  for (int g = 0; g < 2; ++g) {
    for (int i = 0; i < 5; ++i) {
      all.push_back(make_run(g, i, i != 3, 0.1 * (i + 1) + g));
    }
  }
  std::vector<std::string> shard_dirs;
  long global = 0;
  std::vector<std::vector<RunRecord>> shards(2);
  for (const auto& r : all) {
    shards[static_cast<std::size_t>(global++ % 2)].push_back(r);
  }
  for (int k = 0; k < 2; ++k) {
    const fs::path d = dir / fmt::format("shard{}", k);
    fs::create_directories(d);
    write_runs_csv((d / "runs.csv").string(), shards[static_cast<std::size_t>(k)]);
    std::ofstream((d / "summary.json").string())
        << summarize_campaign(meta, shards[static_cast<std::size_t>(k)]).dump();
    shard_dirs.push_back(d.string());
  }
  const nlohmann::json merged = merge_campaign_dirs(shard_dirs, (dir / "merged").string());
  const nlohmann::json whole = summarize_campaign(meta, all);
  EXPECT_EQ(merged["groups"], whole["groups"]);
  EXPECT_EQ(merged["groups"][0]["touchdowns"], 4);
  EXPECT_EQ(merged["groups"][1]["successes"], 0);
  EXPECT_NEAR(merged["groups"][0]["metrics"]["position_error_m"]["mean"].get<double>(),
              (0.1 + 0.2 + 0.3 + 0.5) / 4, 1e-12);
  const auto back = read_runs_csv((dir / "merged" / "runs.csv").string());
  ASSERT_EQ(back.size(), all.size());
  EXPECT_EQ(back[3].seed, all[3].seed);
  EXPECT_TRUE(std::isnan(back[3].metrics[0]));
  // Overlapping shards are refused.
  EXPECT_THROW(merge_campaign_dirs({shard_dirs[0], shard_dirs[0]}, (dir / "bad").string()),
               ConfigError);
  fs::remove_all(dir);
}

TEST(CampaignIo, TouchdownPointColumnsRoundTripThroughMerge) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "deckland_campaign_io_touchdown_test";
  fs::remove_all(dir);
  CampaignMeta meta;
  meta.campaign = "t";
  meta.seed = 2;
  meta.groups = {{"a0.5-T5/mpc-faa", "mpc-faa"}};
  std::vector<RunRecord> all;
  for (int i = 0; i < 6; ++i) {
    RunRecord r = make_run(0, i, i != 2, 0.1 * i);
    r.group = "a0.5-T5/mpc-faa";
    // Values with no short decimal form, and a negative one: the CSV must keep them.
    r.metrics[9] = i == 2 ? std::nan("") : std::sqrt(2.0) * 0.1 * (i - 3);
    r.metrics[10] = i == 2 ? std::nan("") : -1.0 / (7.0 + i);
    all.push_back(r);
  }
  std::vector<std::string> shard_dirs;
  for (int k = 0; k < 2; ++k) {
    std::vector<RunRecord> part;
    for (std::size_t i = static_cast<std::size_t>(k); i < all.size(); i += 2)
      part.push_back(all[i]);
    const fs::path d = dir / fmt::format("shard{}", k);
    fs::create_directories(d);
    write_runs_csv((d / "runs.csv").string(), part);
    std::ofstream((d / "summary.json").string()) << summarize_campaign(meta, part).dump();
    shard_dirs.push_back(d.string());
  }
  const nlohmann::json merged = merge_campaign_dirs(shard_dirs, (dir / "merged").string());
  std::ifstream in(dir / "merged" / "runs.csv");
  std::string header;
  std::getline(in, header);
  EXPECT_NE(header.find(",touchdown_x_pad_m,touchdown_y_pad_m"), std::string::npos) << header;
  const auto back = read_runs_csv((dir / "merged" / "runs.csv").string());
  ASSERT_EQ(back.size(), all.size());
  for (std::size_t i = 0; i < all.size(); ++i) {
    for (std::size_t m : {std::size_t{9}, std::size_t{10}}) {
      if (std::isnan(all[i].metrics[m])) {
        EXPECT_TRUE(std::isnan(back[i].metrics[m])) << i;
      } else {
        EXPECT_EQ(back[i].metrics[m], all[i].metrics[m]) << i << " " << kMetricNames[m];
      }
    }
  }
  // summary.json has their statistics like every metric (mean over the touchdowns).
  double sum = 0.0;
  for (const auto& r : all) sum += std::isnan(r.metrics[9]) ? 0.0 : r.metrics[9];
  EXPECT_NEAR(merged["groups"][0]["metrics"]["touchdown_x_pad_m"]["mean"].get<double>(), sum / 5,
              1e-12);
  fs::remove_all(dir);
}

TEST(CampaignIo, ReadsAnOlderRunsCsvWithoutTheTouchdownPoint) {
  namespace fs = std::filesystem;
  const fs::path p = fs::temp_directory_path() / "deckland_campaign_io_old_runs.csv";
  std::ofstream(p) << "group,method,group_index,run_index,seed,touchdown,success,outcome,"
                      "position_error_m,horizontal_velocity_error_mps,"
                      "vertical_impact_velocity_mps,roll_error_deg,pitch_error_deg,"
                      "yaw_error_deg,landing_duration_s,total_time_s,aborted_landings\n"
                      "g,mpc-faa,0,0,7,1,1,success,0.2,0.3,0.4,1,2,3,10,40,0\n";
  const auto runs = read_runs_csv(p.string());
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_DOUBLE_EQ(runs[0].metrics[0], 0.2);
  EXPECT_DOUBLE_EQ(runs[0].metrics[7], 40.0);
  EXPECT_TRUE(std::isnan(runs[0].metrics[9]));
  EXPECT_TRUE(std::isnan(runs[0].metrics[10]));
  // A required metric missing is still an error that names it.
  std::ofstream(p) << "group,method,group_index,run_index,seed,touchdown,success,outcome,"
                      "position_error_m\n";
  try {
    read_runs_csv(p.string());
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("horizontal_velocity_error_mps"), std::string::npos)
        << e.what();
  }
  fs::remove(p);
}

TEST(CampaignIo, TimingHistogramsRoundTripAndBadOnesNameTheKey) {
  onboard::CycleTimings t;
  for (int i = 1; i <= 200; ++i) {
    t.record(mission::Phase::kFollow, 40.0 + i, 60.0 + i);
    t.record(mission::Phase::kNavigation, std::nan(""), 10.0 * i);
  }
  const nlohmann::json j = campaign_timing_json({{"g", t}}, 2);
  EXPECT_EQ(j["jobs"], 2);
  EXPECT_EQ(j["planner_solve_us"]["follow"]["count"], 200);
  EXPECT_TRUE(j["planner_solve_us"]["landing"]["p99"].is_null());
  const auto back = campaign_timing_from_json(j, "s.json");
  ASSERT_EQ(back.size(), 1u);
  const onboard::CycleTimings& b = back.at("g");
  EXPECT_EQ(b.cycle_us.count(), t.cycle_us.count());
  EXPECT_EQ(b.cycle_us.quantile_us(0.99), t.cycle_us.quantile_us(0.99));
  EXPECT_EQ(b.planner_solve_us[1].max_us(), 240.0);
  EXPECT_DOUBLE_EQ(b.planner_solve_us[1].mean_us(), t.planner_solve_us[1].mean_us());

  nlohmann::json bad = j;
  bad["groups"]["g"]["histograms"]["onboard_cycle_us"]["bins"] = {{100000, 1}};
  try {
    campaign_timing_from_json(bad, "s.json");
    ADD_FAILURE() << "accepted a bin out of range";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("s.json: histograms.onboard_cycle_us.bins"),
              std::string::npos)
        << e.what();
  }
  bad = j;
  bad["groups"]["g"]["histograms"]["planner_solve_us"].erase("landing");
  EXPECT_THROW(campaign_timing_from_json(bad, "s.json"), ConfigError);
}

}  // namespace
}  // namespace deckland::app
