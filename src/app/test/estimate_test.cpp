// `deckland estimate` (app/estimate.hpp): the report has its keys, the estimator's 1 s pad-z
// prediction beats a constant-velocity one on the simulated boat in the Moderate sea, and a
// run is a pure function of (scenario, seed).

#include "deckland/app/estimate.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "deckland/app/scenario_loader.hpp"

namespace deckland::app {
namespace {

namespace fs = std::filesystem;

std::string source_path(const std::string& rel) {
  return (fs::path(DECKLAND_SOURCE_DIR) / rel).string();
}

double number(const nlohmann::json& j) {
  return j.is_number() ? j.get<double>() : std::nan("");
}

TEST(Estimate, DriftModerateReportAndPredictionBeatsConstantVelocity) {
  const LoadedScenario loaded =
      load_scenario_file(source_path("scenarios/paper/drift-moderate.yaml"), {}, 1);
  EstimateOptions opt;
  opt.duration_s = 60.0;
  opt.seed = loaded.seed;
  const nlohmann::json r = run_estimate(loaded.scenario, opt);

  for (const char* k : {"run", "usv_motion", "estimation_rmse", "prediction_rmse", "counters",
                        "wave_frequencies", "acceptance", "estimator", "link", "wall_time_s"}) {
    EXPECT_TRUE(r.contains(k)) << k;
  }
  for (const char* k : {"heave_m", "roll_deg", "pitch_deg"}) {
    EXPECT_GT(number(r["usv_motion"][k]["std"]), 0.0) << k;
    EXPECT_GE(number(r["usv_motion"][k]["max"]), number(r["usv_motion"][k]["std"])) << k;
  }
  EXPECT_TRUE(r["usv_motion"]["speed_mps"].contains("mean"));
  const nlohmann::json& e = r["estimation_rmse"];
  for (const char* k : {"position_m", "attitude_rad", "velocity_mps", "euler_rate_radps"}) {
    for (const char* part : {"all", "visual", "paper"}) {
      EXPECT_GT(number(e[k][part]), 0.0) << k << " " << part;
      EXPECT_TRUE(std::isfinite(number(e[k][part]))) << k << " " << part;
    }
  }
  const double visual_fraction = number(e["visual_fraction"]);
  EXPECT_GT(visual_fraction, 0.0);
  EXPECT_LE(visual_fraction, 1.0);

  const nlohmann::json& p = r["prediction_rmse"];
  for (const char* q : {"pad_z_m", "roll_rad", "pitch_rad"}) {
    for (const char* h : {"0.5", "1.0", "2.0"}) {
      EXPECT_TRUE(std::isfinite(number(p[q][h]["ours"]))) << q << " " << h;
      EXPECT_TRUE(std::isfinite(number(p[q][h]["constant_velocity"]))) << q << " " << h;
    }
  }
  EXPECT_LT(number(p["pad_z_m"]["1.0"]["ours"]), number(p["pad_z_m"]["1.0"]["constant_velocity"]));

  const nlohmann::json& ch = r["counters"]["estimator_channels"];
  for (const char* c :
       {"gnss_position", "imu_attitude", "imu_rate", "apriltag_pose", "uvdar_position"}) {
    ASSERT_TRUE(ch.contains(c)) << c;
    EXPECT_GT(ch[c]["used"].get<long>(), 0) << c;
    EXPECT_TRUE(ch[c].contains("rejected")) << c;
  }
  EXPECT_GE(r["wave_frequencies"]["identifications"].get<int>(), 1);
  EXPECT_EQ(r["wave_frequencies"]["true_components"].size(), 3U);

  // The RMSE band against the paper (its acceptance): each visual RMSE within a factor of 3
  // of the paper's (better by more than 3 would mean the sensors or the sea are too kind;
  // worse by more than 3 a broken estimator), the boat rolling and pitching by degrees, and
  // the 1 s pad-z prediction at most half the constant-velocity one's error.
  const nlohmann::json& acc = r["acceptance"];
  EXPECT_FALSE(acc["visual_more_than_3x_better_than_paper"].get<bool>());
  for (const char* k : {"position_m", "attitude_rad", "velocity_mps", "euler_rate_radps"}) {
    const double ratio = number(acc["visual_rmse_over_paper"][k]);
    EXPECT_GE(ratio, 1.0 / 3.0) << k;
    EXPECT_LE(ratio, 3.0) << k;
  }
  EXPECT_TRUE(acc["roll_pitch_several_deg"].get<bool>());
  EXPECT_TRUE(acc["pad_z_1s_at_most_half_of_constant_velocity"].get<bool>());
}

TEST(Estimate, DeterministicPerSeed) {
  const LoadedScenario loaded =
      load_scenario_file(source_path("scenarios/paper/square-path-2mps.yaml"), {}, 5);
  EstimateOptions opt;
  opt.duration_s = 6.0;
  opt.history_s = 4.0;
  opt.seed = 5;
  nlohmann::json a = run_estimate(loaded.scenario, opt);
  nlohmann::json b = run_estimate(loaded.scenario, opt);
  a.erase("wall_time_s");
  b.erase("wall_time_s");
  EXPECT_EQ(a.dump(), b.dump());
  opt.seed = 6;
  nlohmann::json c = run_estimate(loaded.scenario, opt);
  c.erase("wall_time_s");
  EXPECT_NE(a["estimation_rmse"].dump(), c["estimation_rmse"].dump());
}

TEST(Estimate, RejectsBadOptions) {
  const sim::Scenario sc;
  EstimateOptions opt;
  opt.duration_s = -1.0;
  EXPECT_THROW(run_estimate(sc, opt), std::invalid_argument);
  opt.duration_s = 1.0;
  opt.prediction_period_s = 0.013;  // not a whole number of 0.01 s boat steps
  EXPECT_THROW(run_estimate(sc, opt), std::invalid_argument);
}

}  // namespace
}  // namespace deckland::app
