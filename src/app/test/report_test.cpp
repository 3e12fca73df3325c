// `deckland report` (app/report.hpp) on synthetic campaign outputs written with the
// campaign's own writers (write_runs_csv, summarize_campaign): statistics against hand
// computations, the setup split of "<setup>/<method>" names, the two formats, and errors.
#include "deckland/app/report.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "deckland/app/yaml_config.hpp"

namespace deckland::app {
namespace {

namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

fs::path test_dir(const std::string& name) {
  const fs::path d = fs::path(testing::TempDir()) / "deckland_report_test" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

RunRecord run(int group_index, const std::string& group, const std::string& method, int i,
              bool touchdown, bool success, double pos, double impact, double roll, double pitch,
              double landing, int aborted) {
  RunRecord r;
  r.group = group;
  r.method = method;
  r.group_index = group_index;
  r.run_index = i;
  r.seed = 100u + static_cast<unsigned>(i);
  r.touchdown = touchdown;
  r.success = success;
  r.outcome = success ? "success" : (touchdown ? "impact_too_fast" : "time_limit");
  if (touchdown) {
    r.metrics = {
        pos, 0.1, impact, roll, pitch, 0.0, landing, landing + 10.0, static_cast<double>(aborted)};
  } else {
    r.metrics = {kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, 120.0, static_cast<double>(aborted)};
  }
  return r;
}

/// Two setups x two methods, plus a group without '/', written as `deckland campaign` does.
fs::path write_fixture(const std::string& name) {
  const fs::path d = test_dir(name);
  CampaignMeta meta;
  meta.campaign = "cmp";
  meta.seed = 1;
  meta.groups = {{"a0.5-T5/mpc-faa", "mpc-faa"},
                 {"a0.5-T5/mpc-ne", "mpc-ne"},
                 {"a0.8-T8/mpc-faa", "mpc-faa"},
                 {"a0.8-T8/mpc-ne", "mpc-ne"},
                 {"lonely", "mpc-nofaa"}};
  meta.success_criteria = {{"rule", "the rule"}};
  std::vector<RunRecord> runs;
  // Group 0: three successes; position 0.1, 0.2, 0.3; impact 0.5, 0.7, 0.6.
  runs.push_back(run(0, "a0.5-T5/mpc-faa", "mpc-faa", 0, true, true, 0.1, 0.5, 1.0, -1.0, 10, 0));
  runs.push_back(run(0, "a0.5-T5/mpc-faa", "mpc-faa", 1, true, true, 0.2, 0.7, 2.0, 1.0, 12, 1));
  runs.push_back(run(0, "a0.5-T5/mpc-faa", "mpc-faa", 2, true, true, 0.3, 0.6, 3.0, 3.0, 14, 0));
  // Group 1: one success, one touchdown too fast, one without touchdown (2 aborts).
  runs.push_back(run(1, "a0.5-T5/mpc-ne", "mpc-ne", 0, true, true, 0.4, 0.9, 0.0, 0.0, 30, 0));
  runs.push_back(run(1, "a0.5-T5/mpc-ne", "mpc-ne", 1, true, false, 0.8, 1.9, 4.0, 2.0, 40, 1));
  runs.push_back(run(1, "a0.5-T5/mpc-ne", "mpc-ne", 2, false, false, 0, 0, 0, 0, 0, 2));
  // Group 2: one success; group 3: no touchdown at all; group 4: one success.
  runs.push_back(run(2, "a0.8-T8/mpc-faa", "mpc-faa", 0, true, true, 0.25, 0.8, 1.5, 0.5, 20, 0));
  runs.push_back(run(3, "a0.8-T8/mpc-ne", "mpc-ne", 0, false, false, 0, 0, 0, 0, 0, 3));
  runs.push_back(run(4, "lonely", "mpc-nofaa", 0, true, true, 0.5, 0.4, 0.5, 0.5, 9, 0));
  write_runs_csv((d / "runs.csv").string(), runs);
  std::ofstream(d / "summary.json") << summarize_campaign(meta, runs).dump(2) << '\n';
  return d;
}

TEST(Report, SetupOfGroupSplitsAtTheLastSlash) {
  EXPECT_EQ(setup_of_group("a0.5-T5/mpc-faa"), "a0.5-T5");
  EXPECT_EQ(setup_of_group("sea/a0.5-T5/mpc-ne"), "sea/a0.5-T5");
  EXPECT_EQ(setup_of_group("plain"), "plain");
}

TEST(Report, StatisticsPerSetupAndMethod) {
  const Report rep = build_report(write_fixture("stats").string());
  EXPECT_EQ(rep.campaign, "cmp");
  ASSERT_EQ(rep.setups, (std::vector<std::string>{"a0.5-T5", "a0.8-T8", "lonely"}));
  ASSERT_EQ(rep.groups.size(), 5u);

  const ReportGroup& faa = rep.groups[0];
  EXPECT_EQ(faa.setup, "a0.5-T5");
  EXPECT_EQ(faa.method, "mpc-faa");
  EXPECT_EQ(faa.runs, 3);
  EXPECT_EQ(faa.failures(), 0);
  EXPECT_DOUBLE_EQ(faa.success_rate(), 1.0);
  EXPECT_EQ(faa.aborted_landings, 1);
  EXPECT_NEAR(faa.position_error_m.mean, 0.2, 1e-12);
  EXPECT_NEAR(faa.position_error_m.std, 0.1, 1e-12);  // sample std of 0.1, 0.2, 0.3
  EXPECT_NEAR(faa.landing_duration_s.mean, 12.0, 1e-12);
  EXPECT_NEAR(faa.vertical_impact_velocity_mps.mean, 0.6, 1e-12);
  EXPECT_NEAR(faa.vertical_impact_velocity_mps.max, 0.7, 1e-12);
  EXPECT_NEAR(faa.roll_error_deg.std, 1.0, 1e-12);
  EXPECT_NEAR(faa.pitch_error_deg.std, 2.0, 1e-12);

  const ReportGroup& ne = rep.groups[1];
  EXPECT_EQ(ne.method, "mpc-ne");
  EXPECT_EQ(ne.runs, 3);
  EXPECT_EQ(ne.successes, 1);
  EXPECT_EQ(ne.failures(), 2);
  EXPECT_EQ(ne.touchdowns, 2);
  EXPECT_NEAR(ne.success_rate(), 1.0 / 3.0, 1e-12);
  EXPECT_EQ(ne.aborted_landings, 3);  // aborts of runs without touchdown count too
  // Touchdown metrics over the two runs that touched down (the failed one included).
  EXPECT_NEAR(ne.position_error_m.mean, 0.6, 1e-12);
  EXPECT_NEAR(ne.position_error_m.std, std::sqrt(0.08), 1e-12);
  EXPECT_NEAR(ne.vertical_impact_velocity_mps.max, 1.9, 1e-12);
  EXPECT_NEAR(ne.landing_duration_s.mean, 35.0, 1e-12);

  const ReportGroup& none = rep.groups[3];
  EXPECT_EQ(none.touchdowns, 0);
  EXPECT_EQ(none.failures(), 1);
  EXPECT_TRUE(std::isnan(none.position_error_m.mean));
  EXPECT_EQ(rep.groups[4].setup, "lonely");
  EXPECT_EQ(rep.groups[4].method, "mpc-nofaa");
}

TEST(Report, MarkdownHasOneRowPerGroupInSetupOrder) {
  const std::string md = format_report_markdown(build_report(write_fixture("md").string()));
  const auto row0 = md.find("| a0.5-T5 | mpc-faa | 3 | 100 % | 0 | 1 | 0.200 | 0.100 | 12.0 |");
  const auto row1 = md.find("| a0.5-T5 | mpc-ne | 3 | 33 % | 2 | 3 | 0.600 |");
  const auto row3 = md.find("| a0.8-T8 | mpc-ne | 1 | 0 % | 1 | 3 | - | - | - | - | - | - | - |");
  ASSERT_NE(row0, std::string::npos) << md;
  ASSERT_NE(row1, std::string::npos) << md;
  ASSERT_NE(row3, std::string::npos) << md;
  EXPECT_LT(row0, row1);
  EXPECT_LT(row1, row3);
  EXPECT_NE(md.find("Success: the rule."), std::string::npos);
}

TEST(Report, JsonSchemaAndNulls) {
  const nlohmann::json j = report_json(build_report(write_fixture("json").string()));
  EXPECT_EQ(j["schema"], "deckland.report.v1");
  ASSERT_EQ(j["setups"].size(), 3u);
  EXPECT_EQ(j["setups"][0]["setup"], "a0.5-T5");
  ASSERT_EQ(j["setups"][0]["methods"].size(), 2u);
  const auto& ne = j["setups"][0]["methods"][1];
  EXPECT_EQ(ne["group"], "a0.5-T5/mpc-ne");
  EXPECT_EQ(ne["failures"], 2);
  EXPECT_NEAR(ne["vertical_impact_velocity_mps"]["max"].get<double>(), 1.9, 1e-12);
  const auto& none = j["setups"][1]["methods"][1];
  EXPECT_TRUE(none["position_error_m"]["mean"].is_null());
  EXPECT_EQ(none["position_error_m"]["count"], 0);
  // Round trip through text: valid JSON.
  EXPECT_EQ(nlohmann::json::parse(j.dump())["schema"], "deckland.report.v1");
}

TEST(Report, RunsPerOutcomeInAllThreeForms) {
  const Report rep = build_report(write_fixture("outcomes").string());
  // Group 1: one success, one impact too fast, one time limit, in kOutcomeOrder.
  const auto& ne = rep.groups[1].outcomes;
  ASSERT_EQ(ne.size(), 3u);
  EXPECT_EQ(ne[0], (std::pair<std::string, int>{"success", 1}));
  EXPECT_EQ(ne[1], (std::pair<std::string, int>{"time_limit", 1}));
  EXPECT_EQ(ne[2], (std::pair<std::string, int>{"impact_too_fast", 1}));
  const std::string md = format_report_markdown(rep);
  EXPECT_NE(md.find("| setup | method | runs | success | time_limit | impact_too_fast |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| a0.5-T5 | mpc-ne | 3 | 1 | 1 | 1 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| a0.8-T8 | mpc-ne | 1 | 0 | 1 | 0 |"), std::string::npos) << md;
  const nlohmann::json j = report_json(rep);
  EXPECT_EQ(j["setups"][0]["methods"][1]["outcomes"]["impact_too_fast"], 1);
  EXPECT_FALSE(j["setups"][0]["methods"][0]["outcomes"].contains("time_limit"));
  // An outcome deckland does not write is a malformed runs.csv, named (a fuzz finding: its
  // bytes were not UTF-8 and broke the JSON).
  const fs::path bad = test_dir("bad_outcome");
  CampaignMeta meta;
  meta.campaign = "cmp";
  meta.groups = {{"g", "mpc-faa"}};
  std::vector<RunRecord> runs{run(0, "g", "mpc-faa", 0, true, true, 0.1, 0.5, 1.0, -1.0, 10, 0)};
  runs[0].outcome = "gremlins";
  write_runs_csv((bad / "runs.csv").string(), runs);
  std::ofstream(bad / "summary.json") << summarize_campaign(meta, runs).dump(2) << '\n';
  try {
    build_report(bad.string());
    FAIL() << "no error for an unknown outcome";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("outcome: expected one of success|safe_abort|"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("got 'gremlins'"), std::string::npos) << e.what();
  }
}

TEST(Report, ErrorsNameTheFile) {
  const fs::path missing = fs::path(testing::TempDir()) / "deckland_report_test" / "nope";
  fs::remove_all(missing);
  try {
    build_report(missing.string());
    FAIL() << "no error for a missing directory";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("not a directory"), std::string::npos) << e.what();
  }

  const fs::path no_summary = write_fixture("no_summary");
  fs::remove(no_summary / "summary.json");
  try {
    build_report(no_summary.string());
    FAIL() << "no error for a missing summary.json";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("summary.json: cannot open"), std::string::npos)
        << e.what();
  }

  const fs::path bad_json = write_fixture("bad_json");
  std::ofstream(bad_json / "summary.json") << "{ not json";
  EXPECT_THROW(build_report(bad_json.string()), ConfigError);

  const fs::path bad_schema = write_fixture("bad_schema");
  std::ofstream(bad_schema / "summary.json") << R"({"schema": "other", "groups": []})";
  EXPECT_THROW(build_report(bad_schema.string()), ConfigError);

  const fs::path bad_csv = write_fixture("bad_csv");
  std::ofstream(bad_csv / "runs.csv", std::ios::app) << "a0.5-T5/mpc-faa,mpc-faa,0,9\n";
  try {
    build_report(bad_csv.string());
    FAIL() << "no error for a malformed runs.csv row";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("runs.csv:11"), std::string::npos) << e.what();
  }

  // A run whose group is not in summary.json (directories of two campaigns mixed).
  const fs::path mixed = write_fixture("mixed");
  std::ofstream(mixed / "summary.json")
      << summarize_campaign(CampaignMeta{"cmp", 1, 0.0, {}, {{"other/mpc-faa", "mpc-faa"}}, {}}, {})
             .dump();
  try {
    build_report(mixed.string());
    FAIL() << "no error for runs of an unknown group";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("is not a group of"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace deckland::app
