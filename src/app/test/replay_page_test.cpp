#include "deckland/app/replay_page.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "deckland/app/simulate.hpp"
#include "deckland/app/yaml_config.hpp"
#include "deckland/mpc/trajectory.hpp"
#include "deckland/sea/wave_field.hpp"

namespace deckland::app {
namespace {

/// A run.json with the keys the replay reads.
nlohmann::json make_run(std::uint64_t seed, double first_contact_s) {
  return {{"schema", "deckland.run.v1"},
          {"scenario_name", "unit"},
          {"seed", seed},
          {"outcome", "success"},
          {"success", true},
          {"touchdown", true},
          {"first_contact_time_s", first_contact_s},
          {"metrics", {{"position_error_m", 0.1}}},
          {"success_criteria", {{"pad_length_m", 2.5}, {"pad_width_m", 1.7}}},
          {"waves", waves_json(sea::WaveField(sea::WaveParams{.amplitude_m = 0.5,
                                                              .direction_rad = 0.5,
                                                              .steepness = 0.2,
                                                              .ramp_s = 3.0,
                                                              .phase_seed = seed}))}};
}

/// A plan.csv with `plans` plans at 50 Hz from t = 0 (x = t_plan + k, y = k, z = 1).
std::string make_plans(int plans) {
  std::string s = "t_plan_s,k,x_m,y_m,z_m,yaw_deg\n";
  for (int p = 0; p < plans; ++p) {
    for (int k = 0; k < mpc::kHorizon; ++k) {
      s += fmt::format("{:.3f},{},{},{},1,0\n", 0.02 * p, k, 0.02 * p + k, k);
    }
  }
  return s;
}

/// A trace.csv with the real header and `rows` rows at 50 Hz (times 0.02 k).
std::string make_trace(int rows, double dt = 0.02) {
  const auto& cols = trace_csv_columns();
  std::string s;
  for (std::size_t i = 0; i < cols.size(); ++i) s += (i ? "," : "") + cols[i];
  s += '\n';
  for (int r = 0; r < rows; ++r) {
    for (std::size_t i = 0; i < cols.size(); ++i) {
      if (i) s += ',';
      const std::string& c = cols[i];
      if (c == "t_s") {
        s += std::to_string(r * dt);
      } else if (c == "state") {
        s += r < rows / 2 ? "tracking" : "descent";
      } else if (c == "phase") {
        s += r < rows / 2 ? "FOLLOW" : "LANDING";
      } else if (c == "plan_status") {
        s += "planned";
      } else if (c == "mpc_status") {
        s += "ok";
      } else if (c == "uav_z_m") {
        s += std::to_string(7.0 - 0.01 * r);
      } else if (c == "ref_x_m") {
        s += r == 0 ? "nan" : std::to_string(0.5 * r);
      } else {
        s += "0";
      }
    }
    s += '\n';
  }
  return s;
}

TEST(ReplayPage, RunSeaIsRunJsonsComponents) {
  const nlohmann::json run = make_run(7, 1.0);
  const RunSea rs = run_sea(run, "run.json");
  const sea::WaveField f(sea::WaveParams{
      .amplitude_m = 0.5, .direction_rad = 0.5, .steepness = 0.2, .ramp_s = 3.0, .phase_seed = 7});
  ASSERT_EQ(static_cast<int>(rs.components.size()), f.num_components());
  EXPECT_DOUBLE_EQ(rs.ramp_s, 3.0);
  for (int i = 0; i < f.num_components(); ++i) {
    const sea::WaveComponent& a = rs.components[static_cast<std::size_t>(i)];
    const sea::WaveComponent& b = f.component(i);
    EXPECT_DOUBLE_EQ(a.amplitude_m, b.amplitude_m);
    EXPECT_DOUBLE_EQ(a.omega_radps, b.omega_radps);
    EXPECT_DOUBLE_EQ(a.wavenumber_radpm, b.wavenumber_radpm);
    EXPECT_DOUBLE_EQ(a.direction.x(), b.direction.x());
    EXPECT_DOUBLE_EQ(a.direction.y(), b.direction.y());
    EXPECT_DOUBLE_EQ(a.steepness, b.steepness);
    EXPECT_DOUBLE_EQ(a.phase_rad, b.phase_rad);
    EXPECT_NEAR(
        run["waves"]["components"][static_cast<std::size_t>(i)]["wavelength_m"].get<double>(),
        2.0 * std::numbers::pi / b.wavenumber_radpm, 1e-12);
  }
}

TEST(ReplayPage, RunSeaRejectsAnOlderOrMalformedRunJson) {
  nlohmann::json run = make_run(1, 1.0);
  run.erase("waves");
  try {
    run_sea(run, "dir/run.json");
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("dir/run.json: waves:"), std::string::npos) << msg;
    EXPECT_NE(msg.find("run deckland simulate again"), std::string::npos) << msg;
  }
  run = make_run(1, 1.0);
  run["waves"]["components"][1]["amplitude_m"] = "big";
  try {
    run_sea(run, "run.json");
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("run.json: waves.components[1].amplitude_m"),
              std::string::npos)
        << e.what();
  }
  run = make_run(1, 1.0);
  run["waves"]["components"][0]["direction"] = {1.0};
  EXPECT_THROW(run_sea(run, "run.json"), ConfigError);
}

TEST(ReplayPage, DataKeepsRowsAtTheRatePlusTheContactAndLastRows) {
  // 101 rows at 50 Hz (0 .. 2 s), kept at 10 Hz: every fifth row, plus the contact row
  // (first row at or after 1.01 s, i.e. 1.02 s) and the last row (2.0 s, on the grid).
  const nlohmann::json d = replay_data(make_run(1, 1.01), "run.json", make_trace(101), "trace.csv",
                                       make_plans(100), "plan.csv", 10.0);
  const auto& t = d["trace"]["t"];
  std::vector<double> got;
  for (const auto& v : t) got.push_back(v.get<double>());
  std::vector<double> want;
  for (int k = 0; k <= 20; ++k) {
    want.push_back(0.1 * k);
    if (k == 10) want.push_back(1.02);
  }
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], want[i], 1e-9) << i;
  EXPECT_EQ(d["trace"]["uav"].size(), 6 * got.size());
  EXPECT_EQ(d["trace"]["ref"].size(), 3 * got.size());
  EXPECT_TRUE(d["trace"]["ref"][0].is_null());  // NaN becomes null
  EXPECT_NEAR(d["trace"]["uav"][2].get<double>(), 7.0, 1e-9);
  EXPECT_EQ(d["trace"]["states"], nlohmann::json({"tracking", "descent"}));
  EXPECT_EQ(d["sea"]["components"].size(), 3u);
  // Plans at 50 Hz kept at 10 Hz: t = 0, 0.1, ..., 1.9 (100 plans to 1.98 s), each with
  // kHorizon points of x = t + k, y = k, z = 1.
  const auto& h = d["horizon"];
  EXPECT_EQ(h["kind"], "plan");
  ASSERT_EQ(h["t"].size(), 20u);
  ASSERT_EQ(h["xyz"].size(), 20u * mpc::kHorizon * 3u);
  for (std::size_t p = 0; p < 20; ++p) {
    EXPECT_NEAR(h["t"][p].get<double>(), 0.1 * static_cast<double>(p), 1e-9);
    for (std::size_t k = 0; k < static_cast<std::size_t>(mpc::kHorizon); ++k) {
      const std::size_t o = (p * mpc::kHorizon + k) * 3;
      EXPECT_NEAR(h["xyz"][o].get<double>(), 0.1 * static_cast<double>(p + 10 * k), 1e-9);
      EXPECT_NEAR(h["xyz"][o + 1].get<double>(), static_cast<double>(k), 1e-9);
      EXPECT_NEAR(h["xyz"][o + 2].get<double>(), 1.0, 1e-9);
    }
  }
}

TEST(ReplayPage, DataRejectsAMalformedPlanCsv) {
  const nlohmann::json run = make_run(1, 1.0);
  const std::string trace = make_trace(5);
  auto fails = [&](const std::string& plans, const std::string& what) {
    try {
      replay_data(run, "run.json", trace, "trace.csv", plans, "d/plan.csv", 50.0);
      ADD_FAILURE() << "expected ConfigError for " << what;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("d/plan.csv:"), std::string::npos) << e.what();
    }
  };
  std::string p = make_plans(3);
  fails(p.substr(0, p.rfind('\n', p.size() - 2) + 1), "a short last plan");  // 19 rows
  fails("t,k,x\n", "another header");
  std::string swapped = make_plans(2);
  swapped.replace(swapped.find("\n0.000,1,"), 9, "\n0.000,2,");
  fails(swapped, "a skipped k");
  // An empty plan.csv (header only: no plan in the run) is valid.
  const nlohmann::json d =
      replay_data(run, "run.json", trace, "trace.csv", make_plans(0), "plan.csv", 50.0);
  EXPECT_EQ(d["horizon"]["t"].size(), 0u);
}

TEST(ReplayPage, DataRejectsAMalformedTrace) {
  const nlohmann::json run = make_run(1, 1.0);
  // A missing column names the file, line 1 and the column.
  std::string trace = make_trace(5);
  trace.replace(trace.find("deck_yaw_deg"), 12, "deck_yaw_xx");
  try {
    replay_data(run, "run.json", trace, "d/trace.csv", make_plans(1), "plan.csv", 50.0);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("d/trace.csv:1: missing columns: deck_yaw_deg"),
              std::string::npos)
        << e.what();
  }
  // Time that does not increase.
  EXPECT_THROW(replay_data(run, "run.json", make_trace(5, 0.0), "trace.csv", make_plans(1),
                           "plan.csv", 50.0),
               ConfigError);
  // A short row.
  trace = make_trace(5);
  trace += "1.0,2.0\n";
  EXPECT_THROW(replay_data(run, "run.json", trace, "trace.csv", make_plans(1), "plan.csv", 50.0),
               ConfigError);
  // Another schema.
  nlohmann::json other = run;
  other["schema"] = "deckland.campaign.v1";
  EXPECT_THROW(
      replay_data(other, "run.json", make_trace(5), "trace.csv", make_plans(1), "plan.csv", 50.0),
      ConfigError);
}

TEST(ReplayPage, ScriptSafeBreaksOnlyTheHtmlHazards) {
  EXPECT_EQ(script_safe("a<b</SCRIPT>c<!--d</div>"), "a<b<\\/SCRIPT>c<\\!--d</div>");
  const nlohmann::json j = {{"name", "</script><b>"}, {"x", 1.5}};
  const std::string s = json_script_safe(j);
  EXPECT_EQ(s.find('<'), std::string::npos);
  EXPECT_EQ(nlohmann::json::parse(s), j);  // the same data
}

TEST(ReplayPage, HtmlFillsEveryPlaceholderOnce) {
  const nlohmann::json data = {{"run", {{"scenario_name", "a<b"}}}, {"v", "@VIEWER_JS@"}};
  const std::string page = build_replay_html(
      "<title>@TITLE@</title><s>@THREE_JS@</s><s>@ORBIT_JS@</s><d>@DATA@</d><s>@VIEWER_JS@</s>",
      "viewer()", "THREE", "ORBIT", data);
  EXPECT_EQ(page, "<title>a&lt;b</title><s>THREE</s><s>ORBIT</s><d>" + json_script_safe(data) +
                      "</d><s>viewer()</s>");
  EXPECT_THROW(build_replay_html("@TITLE@ @THREE_JS@ @ORBIT_JS@ @DATA@", "", "", "", data),
               std::runtime_error);
  EXPECT_THROW(build_replay_html("@TITLE@ @THREE_JS@ @ORBIT_JS@ @DATA@ @VIEWER_JS@ @DATA@", "", "",
                                 "", data),
               std::runtime_error);
}

}  // namespace
}  // namespace deckland::app
