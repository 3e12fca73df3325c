// The scenario's `faults:` list (sim/faults.hpp): what the loader reads, each error it gives
// (file, line, key, expected, got), and the run.json echo read back.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "deckland/app/campaign.hpp"
#include "deckland/app/scenario_loader.hpp"
#include "deckland/app/yaml_config.hpp"

namespace deckland::app {
namespace {

namespace fs = std::filesystem;

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

std::string write_file(const std::string& name, const std::string& text) {
  const fs::path dir = fs::path(testing::TempDir()) / "deckland_scenario_faults_test";
  fs::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

TEST(ScenarioFaults, ReadsEveryStartAndParameter) {
  const std::string p =
      write_file("faults.yaml",
                 "faults:\n"
                 "  - {type: gnss_outage, at_s: 12, duration_s: 5}\n"
                 "  - {type: boat_turn, on: descent, delay_s: 1, magnitude: -30}\n"
                 "  - {type: tag_outliers, at_s: 0, probability: 0.05}\n"
                 "  - {type: rotor_weak, on: flare, rotor: 2, magnitude: 0.7}\n"
                 "  - {type: wind, at_s: 0, magnitude: 6, direction_deg: 90, "
                 "gust_std_mps: 2}\n");
  const sim::Scenario s = load_scenario_file(p).scenario;
  ASSERT_EQ(s.faults.size(), 5u);
  EXPECT_EQ(s.faults[0].type, sim::FaultType::kGnssOutage);
  EXPECT_FALSE(s.faults[0].on_state.has_value());
  EXPECT_DOUBLE_EQ(s.faults[0].start_s, 12.0);
  EXPECT_DOUBLE_EQ(s.faults[0].duration_s, 5.0);
  EXPECT_EQ(s.faults[1].on_state, mission::State::kDescent);
  EXPECT_DOUBLE_EQ(s.faults[1].start_s, 1.0);
  EXPECT_TRUE(std::isinf(s.faults[1].duration_s));  // absent: to the end of the run
  EXPECT_NEAR(s.faults[1].magnitude, -30.0 * std::numbers::pi / 180.0, 1e-12);  // degrees
  EXPECT_DOUBLE_EQ(s.faults[2].probability, 0.05);
  EXPECT_DOUBLE_EQ(s.faults[2].effective_magnitude(), 2.0);  // the type's default
  EXPECT_EQ(s.faults[3].rotor, 2);
  EXPECT_NEAR(s.faults[4].direction_rad, std::numbers::pi / 2.0, 1e-12);
  EXPECT_DOUBLE_EQ(s.faults[4].gust_std_mps, 2.0);
}

TEST(ScenarioFaults, ErrorsNameTheFileTheKeyAndWhatWasExpected) {
  const std::string unknown = write_file("unknown.yaml", "faults:\n  - {type: gremlins}\n");
  EXPECT_NE(error_of([&] {
              load_scenario_file(unknown);
            }).find(unknown + ":2: faults[0].type: expected one of gnss_outage|gnss_jump|"),
            std::string::npos);
  const std::string no_type = write_file("no_type.yaml", "faults:\n  - {at_s: 3}\n");
  EXPECT_EQ(error_of([&] { load_scenario_file(no_type); }),
            no_type + ":2: faults[0].type: expected a fault type, got nothing");
  const std::string magnitude =
      write_file("magnitude.yaml", "faults:\n  - {type: gnss_outage, magnitude: 3}\n");
  EXPECT_EQ(error_of([&] { load_scenario_file(magnitude); }),
            magnitude + ":2: faults[0].magnitude: expected no magnitude for gnss_outage, got one");
  const std::string range =
      write_file("range.yaml", "faults:\n  - {type: rotor_weak, magnitude: 1.5}\n");
  EXPECT_EQ(error_of([&] { load_scenario_file(range); }),
            range + ":2: faults[0].magnitude: expected a number in [0, 1], got '1.5'");
  const std::string both =
      write_file("both.yaml", "faults:\n  - {type: link_outage, on: descent, at_s: 3}\n");
  EXPECT_EQ(error_of([&] { load_scenario_file(both); }),
            both + ":2: faults[0].on: expected either 'on' or 'at_s', got both");
  const std::string state =
      write_file("state.yaml", "faults:\n  - {type: link_outage, on: landed}\n");
  EXPECT_NE(error_of([&] {
              load_scenario_file(state);
            }).find(state + ":2: faults[0].on: expected one of get_altitude|approach|"),
            std::string::npos);
  // A key the type does not use is an unknown key.
  const std::string extra =
      write_file("extra.yaml", "faults:\n  - {type: gnss_outage, rotor: 1}\n");
  EXPECT_EQ(error_of([&] { load_scenario_file(extra); }),
            extra + ":2: faults[0].rotor: expected a known key, got an unknown key 'rotor'");
  const std::string delay =
      write_file("delay.yaml", "faults:\n  - {type: gnss_outage, at_s: 1, delay_s: 2}\n");
  EXPECT_NE(error_of([&] { load_scenario_file(delay); }).find("faults[0].delay_s"),
            std::string::npos);
  // The same through --set.
  EXPECT_NE(error_of([&] {
              load_scenario_file(write_file("plain.yaml", "name: x\n"),
                                 {"faults=[{type: wind, magnitude: 50}]"});
            }).find("faults[0].magnitude: expected a number in [0, 40], got '50'"),
            std::string::npos);
}

TEST(ScenarioFaults, EchoReadsBackToTheSameFaults) {
  const std::string p = write_file("echo_src.yaml",
                                   "faults:\n"
                                   "  - {type: gnss_jump, on: tracking_stable, duration_s: 4, "
                                   "magnitude: 3, direction_deg: 45}\n"
                                   "  - {type: usv_imu_nan, at_s: 7}\n"
                                   "  - {type: boat_turn, on: descent, magnitude: 20}\n");
  const sim::Scenario s = load_scenario_file(p).scenario;
  const nlohmann::json echo = scenario_to_json(s);
  ASSERT_EQ(echo["faults"].size(), 3u);
  EXPECT_EQ(echo["faults"][0]["type"], "gnss_jump");
  EXPECT_EQ(echo["faults"][0]["on"], "tracking_stable");
  EXPECT_FALSE(echo["faults"][1].contains("duration_s"));  // infinite: left out
  const sim::Scenario back = load_scenario_file(write_file("echo.yaml", echo.dump(2))).scenario;
  ASSERT_EQ(back.faults.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(back.faults[i].type, s.faults[i].type);
    EXPECT_EQ(back.faults[i].on_state, s.faults[i].on_state);
    EXPECT_DOUBLE_EQ(back.faults[i].start_s, s.faults[i].start_s);
    EXPECT_EQ(back.faults[i].duration_s, s.faults[i].duration_s);
    EXPECT_NEAR(back.faults[i].effective_magnitude(), s.faults[i].effective_magnitude(), 1e-12);
  }
  EXPECT_NEAR(back.faults[0].direction_rad, std::numbers::pi / 4.0, 1e-12);
  EXPECT_TRUE(std::isnan(back.faults[1].direction_rad));
}

TEST(ScenarioFaults, TheFaultCampaignHasOneFaultPerGroupAndEveryType) {
  const fs::path root(DECKLAND_SOURCE_DIR);
  // Without faults the list is empty: the paper's scenarios run as before.
  EXPECT_TRUE(load_scenario_file((root / "scenarios/paper/drift-moderate.yaml").string())
                  .scenario.faults.empty());
  const CampaignSpec spec =
      load_campaign((root / "scenarios/faults/campaign-faults.yaml").string());
  std::vector<bool> seen(sim::kFaultTypeCount, false);
  for (const CampaignGroup& g : spec.groups) {
    SCOPED_TRACE(g.name);
    EXPECT_EQ(g.runs, 50);
    const sim::Scenario s = load_scenario(g.source, 1).scenario;
    ASSERT_EQ(s.faults.size(), 1u);
    seen[static_cast<std::size_t>(s.faults[0].type)] = true;
  }
  for (int t = 0; t < sim::kFaultTypeCount; ++t) {
    EXPECT_TRUE(seen[static_cast<std::size_t>(t)])
        << sim::to_string(static_cast<sim::FaultType>(t));
  }
}

}  // namespace
}  // namespace deckland::app
