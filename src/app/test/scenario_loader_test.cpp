#include "deckland/app/scenario_loader.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <string>

#include "deckland/app/campaign.hpp"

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

/// Writes `text` to a file in the test's temporary directory and returns its path.
std::string write_file(const std::string& name, const std::string& text) {
  const fs::path dir = fs::path(testing::TempDir()) / "deckland_scenario_loader_test";
  fs::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

std::string source_path(const std::string& rel) {
  return (fs::path(DECKLAND_SOURCE_DIR) / rel).string();
}

TEST(ScenarioLoader, UnknownKeyNamesFileLineAndKey) {
  const std::string p =
      write_file("unknown.yaml", "name: x\nsea:\n  amplitude_m: 0.5\n  amplitud: 2\n");
  EXPECT_EQ(error_of([&] { load_scenario_file(p); }),
            p + ":4: sea.amplitud: expected a known key, got an unknown key 'amplitud'");
  const std::string top = write_file("unknown_top.yaml", "sead: 3\n");
  EXPECT_EQ(error_of([&] { load_scenario_file(top); }),
            top + ":1: sead: expected a known key, got an unknown key 'sead'");
  const std::string deep =
      write_file("unknown_deep.yaml", "sensors:\n  gnss:\n    bias_h: {sigma_m: 1, tau: 5}\n");
  EXPECT_EQ(error_of([&] { load_scenario_file(deep); }),
            deep + ":3: sensors.gnss.bias_h.tau: expected a known key, got an unknown key 'tau'");
}

TEST(ScenarioLoader, AKeyWrittenTwiceIsAnErrorNotASilentlyDroppedBlock) {
  // yaml-cpp keeps the first of two equal keys; the second block would be lost unseen.
  const std::string p =
      write_file("twice.yaml",
                 "planner:\n  follow_rate_hz: 50\nsea: {amplitude_m: 0.5}\nplanner:\n"
                 "  touchdown_timing: {enabled: true}\n");
  EXPECT_EQ(error_of([&] { load_scenario_file(p); }),
            p + ":4: planner: expected each key once, got 'planner' again (first at line 1)");
  const std::string inner =
      write_file("twice_inner.yaml", "sea:\n  amplitude_m: 0.5\n  amplitude_m: 0.7\n");
  EXPECT_EQ(error_of([&] { load_scenario_file(inner); }),
            inner +
                ":3: sea.amplitude_m: expected each key once, got 'amplitude_m' again (first "
                "at line 2)");
}

TEST(ScenarioLoader, WrongTypeNamesWhatWasExpected) {
  const std::string p = write_file("type.yaml", "usv:\n  mode: drift\n  speed_mps: fast\n");
  EXPECT_EQ(error_of([&] { load_scenario_file(p); }),
            p + ":3: usv.speed_mps: expected a number in [0, 10], got 'fast'");
  const std::string q = write_file("type2.yaml", "usv:\n  current_mps: [0.3]\n");
  EXPECT_EQ(error_of([&] { load_scenario_file(q); }),
            q + ":2: usv.current_mps: expected a list of 2 numbers in [-3, 3], got a list of 1 "
                "items");
  const std::string r = write_file("type3.yaml", "usv:\n  mode: zigzag\n");
  EXPECT_EQ(error_of([&] { load_scenario_file(r); }),
            r + ":2: usv.mode: expected one of drift|straight|square|heading, got 'zigzag'");
  const std::string s = write_file("type4.yaml", "sea: 0.5\n");
  EXPECT_EQ(error_of([&] { load_scenario_file(s); }), s + ":1: sea: expected a mapping, got '0.5'");
}

TEST(ScenarioLoader, OutOfRangeValue) {
  const std::string p = write_file("range.yaml", "name: r\nsea:\n  amplitude_m: -1\n");
  EXPECT_EQ(error_of([&] { load_scenario_file(p); }),
            p + ":3: sea.amplitude_m: expected a number in [0, 4], got '-1'");
  const std::string q = write_file("range2.yaml", "mission:\n  max_aborted_landings: 2.5\n");
  EXPECT_EQ(error_of([&] { load_scenario_file(q); }),
            q + ":2: mission.max_aborted_landings: expected an integer in [0, 1000], got '2.5'");
}

TEST(ScenarioLoader, NavigationReferenceRampsAreKeys) {
  const std::string p = write_file(
      "ramps.yaml", "planner: {reference_accel_mps2: 1.5, reference_yaw_rate_radps: 0.5}\n");
  const sim::Scenario s = load_scenario_file(p).scenario;
  EXPECT_EQ(s.planner.reference_accel_mps2, 1.5);
  EXPECT_EQ(s.planner.reference_yaw_rate_radps, 0.5);
  const std::string q = write_file("ramps2.yaml", "planner:\n  reference_yaw_rate_radps: 0\n");
  EXPECT_EQ(error_of([&] { load_scenario_file(q); }),
            q + ":2: planner.reference_yaw_rate_radps: expected a number in [0.01, 10], got '0'");
}

TEST(ScenarioLoader, InconsistentModuleParametersNameTheFile) {
  // Each value is in range, but the state machine's exit radius must not be tighter than
  // its entry radius (mission::MissionParams::validate).
  const std::string p = write_file(
      "inconsistent.yaml", "mission:\n  landing_radius_m: 0.9\n  landing_exit_radius_m: 0.5\n");
  const std::string msg = error_of([&] { load_scenario_file(p); });
  EXPECT_EQ(msg.rfind(p + ": invalid scenario: ", 0), 0u) << msg;
}

// Values that each pass their range but no sea can have: a 0.39 m wavelength under an
// 8 m wave, and a UAV starting below the crests of a Moderate sea.
TEST(ScenarioLoader, PhysicallyImpossibleSeaOrStartNamesTheKeysAndTheLimit) {
  const std::string dm = source_path("scenarios/paper/drift-moderate.yaml");
  const std::string breaking = error_of([&] {
    load_scenario_file(dm, {"sea.amplitude_m=4", "sea.period_s=0.5"});
  });
  EXPECT_NE(breaking.find("sea.amplitude_m, sea.period_s"), std::string::npos) << breaking;
  EXPECT_NE(breaking.find("breaking limit H/L = 1/7"), std::string::npos) << breaking;
  // Just below and above the limit for a 5 s wave (L = 39 m, the scale 1.5 shortest 26 m).
  EXPECT_NO_THROW(load_scenario_file(dm, {"sea.amplitude_m=1.5", "sea.period_s=5"}));
  const std::string low = error_of([&] { load_scenario_file(dm, {"uav.start.altitude_m=1.0"}); });
  EXPECT_NE(low.find("uav.start.altitude_m: expected a start above the highest crest"),
            std::string::npos)
      << low;
  // A follow start is placed at h_t above the pad, not at uav.start.altitude_m.
  const std::string cmp = source_path("scenarios/paper/comparison-landing.yaml");
  EXPECT_NO_THROW(load_scenario_file(cmp, {"uav.start.altitude_m=1.0"}));
}

TEST(ScenarioLoader, ADirectoryIsNotAScenario) {
  const std::string dir = source_path("scenarios");
  const std::string msg = error_of([&] { load_scenario_file(dir); });
  EXPECT_EQ(msg, dir + ": expected a scenario file, got a directory");
}

TEST(ScenarioLoader, ReadsValuesConvertsDegreesAndKeepsDefaults) {
  const std::string p = write_file("values.yaml",
                                   "name: v\nmethod: mpc-no-faa\nstart_phase: follow\n"
                                   "sea: {amplitude_m: 0.8, period_s: 6, direction_deg: 90}\n"
                                   "usv: {mode: square, speed_mps: 2, square_side_m: 50,\n"
                                   "      start: {heading_deg: -45}}\n"
                                   "uav: {start: {bearing_deg: 180}}\n"
                                   "mpc: {bounds: {max_tilt_deg: 30}}\n"
                                   "landing: {approach_altitude_m: 12}\n");
  const LoadedScenario l = load_scenario_file(p);
  const sim::Scenario& s = l.scenario;
  const sim::Scenario d{};
  EXPECT_EQ(s.name, "v");
  EXPECT_EQ(s.method, sim::Method::kMpcNoFaa);
  EXPECT_FALSE(s.planner.faa);
  EXPECT_EQ(s.start_phase, sim::StartPhase::kFollow);
  EXPECT_DOUBLE_EQ(s.waves.amplitude_m, 0.8);
  EXPECT_DOUBLE_EQ(s.waves.period_s, 6.0);
  EXPECT_NEAR(s.waves.direction_rad, std::numbers::pi / 2, 1e-15);
  EXPECT_EQ(s.boat.mode, sim::BoatMode::kSquarePath);
  EXPECT_DOUBLE_EQ(s.boat.square_side_m, 50.0);
  EXPECT_NEAR(s.boat.start_heading_rad, -std::numbers::pi / 4, 1e-15);
  EXPECT_NEAR(s.uav_start.bearing_rad, std::numbers::pi, 1e-15);
  EXPECT_NEAR(s.mpc.bounds.max_tilt_rad, std::numbers::pi / 6, 1e-15);
  // h_a is one Table 3 setting for the state machine and the planner (the profile).
  EXPECT_DOUBLE_EQ(s.landing.approach_altitude_m, 12.0);
  // Untouched keys keep the struct defaults.
  EXPECT_DOUBLE_EQ(s.waves.scale, d.waves.scale);
  EXPECT_DOUBLE_EQ(s.usv_gnss.rate_hz, d.usv_gnss.rate_hz);
  EXPECT_DOUBLE_EQ(s.uav_start.distance_m, d.uav_start.distance_m);
  EXPECT_DOUBLE_EQ(s.apriltag.sigma_px, d.apriltag.sigma_px);
  EXPECT_EQ(l.file_seed, 1u);
}

TEST(ScenarioLoader, MethodNamesAndTheNoFaaAlias) {
  struct Case {
    const char* name;
    sim::Method method;
    bool faa;
  };
  for (const Case& c : {Case{"mpc-faa", sim::Method::kMpcFaa, true},
                        Case{"mpc-nofaa", sim::Method::kMpcNoFaa, false},
                        Case{"mpc-no-faa", sim::Method::kMpcNoFaa, false},
                        Case{"mpc-ne", sim::Method::kMpcNe, false}}) {
    const std::string p =
        write_file("method.yaml", std::string("start_phase: follow\nmethod: ") + c.name + "\n");
    const sim::Scenario s = load_scenario_file(p).scenario;
    EXPECT_EQ(s.method, c.method) << c.name;
    EXPECT_EQ(s.planner.faa, c.faa) << c.name;
    // The echo (run.json) writes the canonical name: the alias comes back as mpc-nofaa.
    const std::string canonical = c.method == sim::Method::kMpcNoFaa ? "mpc-nofaa" : c.name;
    EXPECT_EQ(scenario_to_json(s)["method"], canonical) << c.name;
    EXPECT_EQ(sim::to_string(s.method), canonical);
  }
  for (const char* bad : {"mpc_faa", "MPC-NE", "mpcne", "ne", "mpc-no_faa", ""}) {
    const std::string p =
        write_file("bad_method.yaml", std::string("name: x\nmethod: '") + bad + "'\n");
    const std::string msg = error_of([&] { load_scenario_file(p); });
    EXPECT_EQ(msg, p + ":2: method: expected one of mpc-faa|mpc-nofaa|mpc-no-faa|mpc-ne, got '" +
                       bad + "'")
        << bad;
  }
  // MPC-NE cannot approach the boat: only the landing-only start is valid.
  const std::string p = write_file("ne_full.yaml", "method: mpc-ne\nstart_phase: full\n");
  const std::string msg = error_of([&] { load_scenario_file(p); });
  EXPECT_EQ(msg.rfind(p + ": invalid scenario: Scenario.start_phase: method mpc-ne needs", 0), 0u)
      << msg;
}

TEST(ScenarioLoader, PlanInitModeAndResetThresholds) {
  const std::string p =
      write_file("plan_init.yaml",
                 "planner:\n  plan_init: {mode: reference_attitude, reset_position_m: 0.3,\n"
                 "              reset_velocity_mps: 0.4, reset_attitude_deg: 20}\n");
  const sim::Scenario s = load_scenario_file(p).scenario;
  EXPECT_EQ(s.plan_init.mode, sim::PlanInit::Mode::kReferenceAttitude);
  EXPECT_DOUBLE_EQ(s.plan_init.reset_position_m, 0.3);
  EXPECT_DOUBLE_EQ(s.plan_init.reset_velocity_mps, 0.4);
  EXPECT_NEAR(s.plan_init.reset_attitude_rad, 20.0 * std::numbers::pi / 180.0, 1e-15);
  EXPECT_EQ(scenario_to_json(s)["planner"]["plan_init"]["mode"], "reference_attitude");
  // The default (sim::PlanInit) when the block is absent.
  const sim::Scenario d = load_scenario_file(write_file("no_plan_init.yaml", "name: x\n")).scenario;
  EXPECT_EQ(d.plan_init.mode, sim::PlanInit::Mode::kReference);
  const std::string bad =
      write_file("bad_plan_init.yaml", "planner:\n  plan_init:\n    mode: odometry\n");
  EXPECT_EQ(error_of([&] { load_scenario_file(bad); }),
            bad +
                ":3: planner.plan_init.mode: expected one of "
                "measured|reference_attitude|reference, got 'odometry'");
  const std::string neg =
      write_file("neg_plan_init.yaml", "planner:\n  plan_init: {reset_position_m: -1}\n");
  EXPECT_EQ(
      error_of([&] { load_scenario_file(neg); }),
      neg + ":2: planner.plan_init.reset_position_m: expected a number in [0, 100], got '-1'");
}

TEST(ScenarioLoader, SeaPresetThenExplicitKeys) {
  const std::string p = write_file("preset.yaml", "sea: {preset: slight, period_s: 4}\n");
  const LoadedScenario l = load_scenario_file(p);
  EXPECT_DOUBLE_EQ(l.scenario.waves.amplitude_m, 0.17);  // sea_state_preset(kSlight)
  EXPECT_DOUBLE_EQ(l.scenario.waves.period_s, 4.0);
}

TEST(ScenarioLoader, SetOverridesApplyBeforeReading) {
  const std::string p = write_file("set.yaml", "sea:\n  amplitude_m: 0.5\n");
  const LoadedScenario l = load_scenario_file(p, {"sea.amplitude_m=0.8", "uav.start.bearing_deg=90",
                                                  "usv={mode: heading, heading_deg: 30}"});
  EXPECT_DOUBLE_EQ(l.scenario.waves.amplitude_m, 0.8);
  EXPECT_NEAR(l.scenario.uav_start.bearing_rad, std::numbers::pi / 2, 1e-15);
  EXPECT_EQ(l.scenario.boat.mode, sim::BoatMode::kHoldHeading);
  EXPECT_NEAR(l.scenario.boat.hold_heading_rad, std::numbers::pi / 6, 1e-15);
  // An overridden value has no line in the file: the error names the override.
  EXPECT_EQ(error_of([&] { load_scenario_file(p, {"sea.amplitude_m=9"}); }),
            "--set sea.amplitude_m=9: sea.amplitude_m: expected a number in [0, 4], got '9'");
  EXPECT_EQ(error_of([&] { load_scenario_file(p, {"sea.amplitud=1"}); }),
            "--set sea.amplitud=1: sea.amplitud: expected a known key, got an unknown key "
            "'amplitud'");
  EXPECT_EQ(error_of([&] { load_scenario_file(p, {"sea.amplitude_m"}); }),
            "--set sea.amplitude_m: expected key.path=value, got no '='");
}

TEST(ScenarioLoader, RandomisationDependsOnlyOnSeedAndKey) {
  const std::string one = write_file("rnd1.yaml", "randomize:\n  uav.start.distance_m: [40, 60]\n");
  const std::string two = write_file("rnd2.yaml",
                                     "randomize:\n  uav.start.bearing_deg: [-180, 180]\n"
                                     "  uav.start.distance_m: [40, 60]\n");
  const LoadedScenario a = load_scenario_file(one, {}, 7);
  const LoadedScenario b = load_scenario_file(two, {}, 7);
  const LoadedScenario c = load_scenario_file(one, {}, 8);
  const LoadedScenario a2 = load_scenario_file(one, {}, 7);
  const double d = a.scenario.uav_start.distance_m;
  EXPECT_GE(d, 40.0);
  EXPECT_LT(d, 60.0);
  EXPECT_EQ(d, a2.scenario.uav_start.distance_m);  // same seed, same value
  EXPECT_EQ(d, b.scenario.uav_start.distance_m);   // another key does not shift it
  EXPECT_NE(d, c.scenario.uav_start.distance_m);   // another seed does
  EXPECT_EQ(d, 40.0 + 20.0 * random_unit(7, "uav.start.distance_m"));
  ASSERT_EQ(b.randomized.size(), 2u);
  EXPECT_EQ(b.randomized[0].first, "uav.start.bearing_deg");
  EXPECT_NEAR(b.scenario.uav_start.bearing_rad, b.randomized[0].second * std::numbers::pi / 180,
              1e-12);
  // The file's seed is the default.
  const std::string s =
      write_file("rnd3.yaml", "seed: 8\nrandomize: {uav.start.distance_m: [40, 60]}\n");
  EXPECT_EQ(load_scenario_file(s).scenario.uav_start.distance_m, c.scenario.uav_start.distance_m);
  // A drawn value is validated like a written one.
  const std::string bad = write_file("rnd4.yaml", "randomize:\n  sea.amplitude_m: [5, 6]\n");
  EXPECT_EQ(error_of([&] { load_scenario_file(bad, {}, 1); })
                .rfind(bad + ":2: randomize sea.amplitude_m: sea.amplitude_m: expected a number "
                             "in [0, 4], got '5.",
                       0),
            0u);
  const std::string rev = write_file("rnd5.yaml", "randomize:\n  uav.start.distance_m: [60, 40]\n");
  EXPECT_EQ(error_of([&] { load_scenario_file(rev); }),
            rev +
                ":2: randomize.uav.start.distance_m: expected [lo, hi] with lo <= hi, got [60, "
                "40]");
}

/// Compares two JSON documents, numbers to a relative tolerance.
void expect_json_near(const nlohmann::json& a, const nlohmann::json& b, const std::string& at) {
  if (a.is_number() && b.is_number()) {
    const double x = a.get<double>(), y = b.get<double>();
    EXPECT_NEAR(x, y, 1e-12 * std::max(1.0, std::abs(x))) << at;
    return;
  }
  ASSERT_EQ(a.type(), b.type()) << at;
  if (a.is_object()) {
    ASSERT_EQ(a.size(), b.size()) << at;
    for (const auto& [k, v] : a.items()) {
      ASSERT_TRUE(b.contains(k)) << at << "." << k;
      expect_json_near(v, b[k], at + "." + k);
    }
  } else if (a.is_array()) {
    ASSERT_EQ(a.size(), b.size()) << at;
    for (std::size_t i = 0; i < a.size(); ++i) expect_json_near(a[i], b[i], at);
  } else {
    EXPECT_EQ(a, b) << at;
  }
}

TEST(ScenarioLoader, EchoReadsBackToTheSameParameters) {
  const LoadedScenario l =
      load_scenario_file(source_path("scenarios/paper/square-path-2mps.yaml"), {}, 3);
  const nlohmann::json echo = scenario_to_json(l.scenario);
  // The echo is in the files' schema and units.
  EXPECT_DOUBLE_EQ(echo["sea"]["amplitude_m"].get<double>(), 0.35);
  EXPECT_EQ(echo["usv"]["mode"], "square");
  EXPECT_NEAR(echo["uav"]["start"]["bearing_deg"].get<double>(), l.randomized[1].second, 1e-9);
  const std::string p = write_file("echo.yaml", echo.dump(2));  // JSON is YAML
  const LoadedScenario back = load_scenario_file(p);
  expect_json_near(scenario_to_json(back.scenario), echo, "scenario");
  // Defaults survive too: a sensor value the file does not set.
  EXPECT_DOUBLE_EQ(back.scenario.uvdar.led_baseline_m, sim::Scenario{}.uvdar.led_baseline_m);
}

TEST(ScenarioLoader, ShippedScenariosLoad) {
  for (const char* f :
       {"scenarios/default.yaml", "scenarios/paper/drift-moderate.yaml",
        "scenarios/paper/square-path-2mps.yaml", "scenarios/paper/calm-7mps.yaml"}) {
    SCOPED_TRACE(f);
    const LoadedScenario l = load_scenario_file(source_path(f), {}, 11);
    EXPECT_FALSE(l.scenario.name.empty());
  }
  const LoadedScenario drift =
      load_scenario_file(source_path("scenarios/paper/drift-moderate.yaml"), {}, 11);
  EXPECT_DOUBLE_EQ(drift.scenario.waves.amplitude_m, 0.5);  // §5.4
  EXPECT_DOUBLE_EQ(drift.scenario.waves.period_s, 5.0);
  EXPECT_EQ(drift.scenario.boat.mode, sim::BoatMode::kDrift);
  EXPECT_GE(drift.scenario.uav_start.distance_m, 40.0);  // §5.4: at least 40 m
  const LoadedScenario calm =
      load_scenario_file(source_path("scenarios/paper/calm-7mps.yaml"), {}, 11);
  EXPECT_DOUBLE_EQ(calm.scenario.boat.speed_mps, 7.0);
  EXPECT_EQ(calm.scenario.boat.mode, sim::BoatMode::kStraightLine);
  // drift-moderate with the wind of issue #15, and its campaign with and without the
  // disturbance observer.
  const LoadedScenario wind =
      load_scenario_file(source_path("scenarios/wind/drift-moderate-wind.yaml"), {}, 11);
  EXPECT_TRUE(wind.scenario.flight.wind.enabled);
  EXPECT_DOUBLE_EQ(wind.scenario.flight.wind.mean_w.x(), 4.0);
  EXPECT_DOUBLE_EQ(wind.scenario.flight.wind.mean_w.y(), -3.0);
  EXPECT_DOUBLE_EQ(wind.scenario.flight.wind.gust_std_mps.z(), 0.5);
  EXPECT_DOUBLE_EQ(wind.scenario.waves.amplitude_m, drift.scenario.waves.amplitude_m);
  const CampaignSpec wc =
      load_campaign(source_path("scenarios/wind/campaign-drift-moderate-wind.yaml"));
  ASSERT_EQ(wc.groups.size(), 2u);
  EXPECT_EQ(wc.groups[0].runs, 100);
  EXPECT_TRUE(load_scenario(wc.groups[0].source, 3).scenario.disturbance_observer.enabled);
  EXPECT_FALSE(load_scenario(wc.groups[1].source, 3).scenario.disturbance_observer.enabled);
}

}  // namespace
}  // namespace deckland::app
