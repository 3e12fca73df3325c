// The outputs of `deckland simulate` that the figures and the replay read: trace.csv's
// per-cycle solve_us, plan.csv's planned horizons, run.json's touchdown point and waves.
// One short landing (the UAV starts in FOLLOW above the pad, a steep Slight sea with a
// ramp, so that the wave inversion and the ramp matter).
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "deckland/app/replay_page.hpp"
#include "deckland/app/simulate.hpp"
#include "deckland/mpc/trajectory.hpp"

namespace deckland::app {
namespace {

namespace fs = std::filesystem;

constexpr const char* kScenario =
    "name: outputs\n"
    "start_phase: follow\n"
    "time_limit_s: 40\n"
    "usv_history_s: 10\n"
    "seed: 11\n"
    "sea: {amplitude_m: 0.2, period_s: 4.0, steepness: 0.6, direction_deg: 35, ramp_s: 20}\n"
    "usv: {mode: drift, current_mps: [0.2, 0.1]}\n";

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string f;
  while (std::getline(ss, f, ',')) out.push_back(f);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

double to_double(const std::string& s) {
  return s == "nan" ? std::nan("") : std::stod(s);
}

/// A CSV file as rows of named fields.
std::vector<std::map<std::string, std::string>> read_csv(const fs::path& p,
                                                         std::vector<std::string>* header_out) {
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = split(line);
  if (header_out) *header_out = header;
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    const std::vector<std::string> f = split(line);
    EXPECT_EQ(f.size(), header.size()) << p << ": " << line;
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < header.size() && i < f.size(); ++i) row[header[i]] = f[i];
    rows.push_back(std::move(row));
  }
  return rows;
}

/// The surface of eq. 27-28 from run.json's "waves" alone (what the replay draws): the
/// displaced point of the undisturbed point x0.
Eigen::Vector3d displaced_from_json(const nlohmann::json& waves, const Eigen::Vector2d& x0,
                                    double t) {
  const double ramp_s = waves["ramp_s"].get<double>();
  const double ramp_start_s = waves["ramp_start_s"].get<double>();
  double r = 1.0;
  if (ramp_s > 0.0) {
    const double u = std::clamp((t - ramp_start_s) / ramp_s, 0.0, 1.0);
    r = u * u * u * (10.0 + u * (-15.0 + 6.0 * u));
  }
  Eigen::Vector3d p(x0.x(), x0.y(), 0.0);
  for (const auto& c : waves["components"]) {
    const Eigen::Vector2d d(c["direction"][0].get<double>(), c["direction"][1].get<double>());
    const double a = c["amplitude_m"].get<double>();
    const double th = c["wavenumber_radpm"].get<double>() * d.dot(x0) -
                      c["omega_radps"].get<double>() * t + c["phase_rad"].get<double>();
    p.head<2>() -= r * c["steepness"].get<double>() * a * std::sin(th) * d;
    p.z() += r * a * std::cos(th);
  }
  return p;
}

/// The elevation at the horizontal point p: x0 by fixed-point iteration on eq. 27
/// (a contraction, sum q_i A_i k_i <= q < 1).
double elevation_from_json(const nlohmann::json& waves, const Eigen::Vector2d& p, double t) {
  Eigen::Vector2d x0 = p;
  for (int it = 0; it < 200; ++it) {
    const Eigen::Vector3d x = displaced_from_json(waves, x0, t);
    x0 += p - x.head<2>();
  }
  const Eigen::Vector3d x = displaced_from_json(waves, x0, t);
  EXPECT_LT((x.head<2>() - p).norm(), 1e-10);
  return x.z();
}

class SimulateOutputs : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    // ctest runs every test of the suite in its own process, in parallel: one directory
    // per process, or one process's set-up deletes the files another one is reading.
    dir_ = fs::path(testing::TempDir()) /
           ("deckland_simulate_outputs_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::ofstream(dir_ / "s.yaml") << kScenario;
    loaded_ = new LoadedScenario(load_scenario_file((dir_ / "s.yaml").string()));
    run_ = new SimulationResult(
        simulate(*loaded_, (dir_ / "trace.csv").string(), (dir_ / "plan.csv").string()));
    json_ = new nlohmann::json(run_json(*loaded_, *run_));
  }
  static void TearDownTestSuite() {
    fs::remove_all(dir_);
    delete json_;
    delete run_;
    delete loaded_;
  }
  static fs::path dir_;
  static LoadedScenario* loaded_;
  static SimulationResult* run_;
  static nlohmann::json* json_;
};
fs::path SimulateOutputs::dir_;
LoadedScenario* SimulateOutputs::loaded_ = nullptr;
SimulationResult* SimulateOutputs::run_ = nullptr;
nlohmann::json* SimulateOutputs::json_ = nullptr;

TEST_F(SimulateOutputs, TraceSolveTimeIsFiniteExactlyOnPlanningRows) {
  // trace_hz = mission_hz = 50 Hz: every planner cycle is a trace row.
  ASSERT_DOUBLE_EQ(loaded_->scenario.rates.trace_hz, loaded_->scenario.rates.mission_hz);
  std::vector<std::string> header;
  const auto rows = read_csv(dir_ / "trace.csv", &header);
  ASSERT_EQ(header.back(), "solve_us");
  long planning = 0, finite = 0;
  for (const auto& r : rows) {
    const bool planned = r.at("plan_status") == "planned" || r.at("plan_status") == "fallback";
    const double us = to_double(r.at("solve_us"));
    EXPECT_EQ(planned, std::isfinite(us)) << "t = " << r.at("t_s");
    if (planned) {
      ++planning;
      EXPECT_GT(us, 0.0);
      EXPECT_LT(us, 5e6);  // a wall-clock time in microseconds, not seconds or ns
    }
    if (std::isfinite(us)) ++finite;
  }
  EXPECT_GT(planning, 20);
  EXPECT_EQ(finite, run_->result.counters.plans);
  // run.json's statistics are over the same measurements.
  EXPECT_EQ((*json_)["planner_solve_time_s"]["count"].get<long>(), run_->result.counters.plans);
}

TEST_F(SimulateOutputs, PlanCsvHasOneBlockOfTwentyRowsPerPlanStartingAtTheUav) {
  std::vector<std::string> header;
  const auto rows = read_csv(dir_ / "plan.csv", &header);
  EXPECT_EQ(header, plan_csv_columns());
  ASSERT_EQ(mpc::kHorizon, 20);
  ASSERT_EQ(rows.size() % 20, 0u);
  const long plans = static_cast<long>(rows.size() / 20);
  EXPECT_EQ(plans, run_->result.counters.plans);
  EXPECT_EQ(plans, (*json_)["plans"].get<long>());
  // The trace's UAV truth at each planning time (rows at the same t_s).
  std::map<std::string, Eigen::Vector3d> uav_at;
  for (const auto& r : read_csv(dir_ / "trace.csv", nullptr)) {
    uav_at[r.at("t_s")] = Eigen::Vector3d(to_double(r.at("uav_x_m")), to_double(r.at("uav_y_m")),
                                          to_double(r.at("uav_z_m")));
  }
  double t_prev = -1.0;
  long matched = 0;
  for (long p = 0; p < plans; ++p) {
    const std::string t = rows[static_cast<std::size_t>(20 * p)].at("t_plan_s");
    EXPECT_GT(std::stod(t), t_prev);
    t_prev = std::stod(t);
    Eigen::Vector3d prev = Eigen::Vector3d::Constant(std::nan(""));
    for (int k = 0; k < 20; ++k) {
      const auto& r = rows[static_cast<std::size_t>(20 * p + k)];
      EXPECT_EQ(r.at("t_plan_s"), t);
      EXPECT_EQ(r.at("k"), std::to_string(k));
      const Eigen::Vector3d x(to_double(r.at("x_m")), to_double(r.at("y_m")),
                              to_double(r.at("z_m")));
      ASSERT_TRUE(x.allFinite()) << "plan at " << t << " k " << k;
      // 0.1 s apart within the MPC's 8 m/s speed bound (plus slack for softening).
      if (k > 0) {
        EXPECT_LT((x - prev).norm(), 1.5) << "plan at " << t << " k " << k;
      }
      prev = x;
      if (k == 0) {
        // Sample 0 is the MPC's initial state: the UAV's odometry (or the tracked
        // reference), close to the truth at the planning time.
        const auto it = uav_at.find(fmt::format("{:.6g}", std::stod(t)));
        if (it != uav_at.end()) {
          EXPECT_LT((x - it->second).norm(), 0.5) << "plan at " << t;
          ++matched;
        }
      }
    }
  }
  EXPECT_GT(matched, plans / 2);
}

TEST_F(SimulateOutputs, TouchdownPointIsInThePadFrameAndInRunsCsv) {
  const sim::LandingMetrics& m = run_->result.metrics;
  ASSERT_TRUE(run_->result.touchdown) << "the short landing should touch down";
  ASSERT_TRUE(std::isfinite(m.touchdown_x_pad_m) && std::isfinite(m.touchdown_y_pad_m));
  EXPECT_NEAR(std::hypot(m.touchdown_x_pad_m, m.touchdown_y_pad_m), m.position_error_m, 1e-12);
  EXPECT_DOUBLE_EQ((*json_)["metrics"]["touchdown_x_pad_m"].get<double>(), m.touchdown_x_pad_m);
  EXPECT_DOUBLE_EQ((*json_)["metrics"]["touchdown_y_pad_m"].get<double>(), m.touchdown_y_pad_m);
  // runs.csv round trip keeps them (write, read).
  const RunRecord rec = run_record(run_->result, "g/mpc-faa", "mpc-faa", 0, 0);
  write_runs_csv((dir_ / "runs.csv").string(), {rec});
  const auto back = read_runs_csv((dir_ / "runs.csv").string());
  ASSERT_EQ(back.size(), 1u);
  EXPECT_NEAR(back[0].metrics[9], m.touchdown_x_pad_m,
              1e-12 + 1e-9 * std::abs(m.touchdown_x_pad_m));
  EXPECT_NEAR(back[0].metrics[10], m.touchdown_y_pad_m,
              1e-12 + 1e-9 * std::abs(m.touchdown_y_pad_m));
}

TEST_F(SimulateOutputs, RunJsonWavesReproduceTheWorldsSea) {
  const nlohmann::json& w = (*json_)["waves"];
  ASSERT_TRUE(w.is_object());
  const sim::World world(loaded_->scenario, loaded_->seed);
  const sea::WaveField& field = world.waves();
  ASSERT_EQ(w["components"].size(), static_cast<std::size_t>(field.num_components()));
  EXPECT_DOUBLE_EQ(w["ramp_s"].get<double>(), 20.0);
  bool steep = false;
  for (const auto& c : w["components"]) steep = steep || c["steepness"].get<double>() > 0.05;
  EXPECT_TRUE(steep) << "the test needs the inversion of eq. 27";
  // The sea ramps up from the start of the boat's history.
  const double t_ramp = -loaded_->scenario.usv_history_s;
  EXPECT_DOUBLE_EQ(w["ramp_start_s"].get<double>(), t_ramp);
  // Elevation at points and times, during and after the ramp, before t = 0 (history).
  for (const double t : {t_ramp + 1.5, t_ramp + 9.7, t_ramp + 19.0, -3.0, 0.0, 4.3, 25.7}) {
    for (const Eigen::Vector2d& p :
         {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(13.5, -7.25), Eigen::Vector2d(-40.0, 22.0)}) {
      const sea::SurfaceSample s = field.sample(p, t);
      ASSERT_TRUE(s.converged);
      EXPECT_NEAR(elevation_from_json(w, p, t), s.elevation_m, 1e-9) << p.transpose() << " t " << t;
      const Eigen::Vector3d a = displaced_from_json(w, p, t), b = field.displaced_point(p, t);
      EXPECT_LT((a - b).norm(), 1e-9) << p.transpose() << " t " << t;
    }
  }
  // The sea is not trivially flat at these points (the comparison can fail).
  EXPECT_GT(std::abs(field.elevation(Eigen::Vector2d(13.5, -7.25), 25.7)), 1e-3);
  // The replay reads the same components back.
  const RunSea rs = run_sea(*json_, "run.json");
  ASSERT_EQ(static_cast<int>(rs.components.size()), field.num_components());
  for (int i = 0; i < field.num_components(); ++i) {
    EXPECT_EQ(rs.components[static_cast<std::size_t>(i)].phase_rad, field.component(i).phase_rad);
  }
}

}  // namespace
}  // namespace deckland::app
