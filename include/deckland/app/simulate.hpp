#pragma once
/// @file
/// One landing for `deckland simulate` (README "Output files"): run.json of schema
/// deckland.run.v1, trace.csv, plan.csv, and the human summary. The command lives in
/// cmd_simulate.cpp; this is the part tests call in-process.

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "deckland/app/campaign_io.hpp"
#include "deckland/app/scenario_loader.hpp"
#include "deckland/sim/world.hpp"

namespace deckland::app {

/// The trace.csv header (one name per TraceRow field, angles in degrees).
const std::vector<std::string>& trace_csv_columns();

/// The plan.csv header: t_plan_s, k, x_m, y_m, z_m, yaw_deg; mpc::kHorizon rows per plan
/// (k = 0..kHorizon-1 at t_plan_s + k mpc::kStepS, k = 0 the MPC's initial state).
const std::vector<std::string>& plan_csv_columns();

/// Wall-clock time of each planner solve that gave a plan (TraceSink::plan, measured by
/// the world with std::chrono::steady_clock around the planner's update) [s].
struct SolveTimes {
  std::vector<double> seconds;
  double median_s() const;
  double p99_s() const;
  double max_s() const;
};

/// One run's result with what the app measured around it.
struct SimulationResult {
  sim::RunResult result;
  SolveTimes solve_times;
  double wall_s = 0.0;  ///< wall time of run_landing [s]
  long trace_rows = 0;
  long plan_rows = 0;  ///< plans written to plan.csv (or that would have been)
  /// The sea the world used (World::waves()), for run.json's "waves".
  sea::WaveField waves = sea::WaveField::calm();
};

/// Runs the landing; writes trace.csv to `trace_path` and plan.csv to `plan_path` when
/// they are not empty.
SimulationResult simulate(const LoadedScenario& loaded, const std::string& trace_path,
                          const std::string& plan_path = {});

/// run.json's "waves": the Gerstner components of a wave field as it holds them
/// (sea::WaveComponent: amplitude_m, wavelength_m, wavenumber_radpm, omega_radps,
/// direction [x, y] unit vector, direction_deg, steepness q_i, phase_rad) plus the model,
/// the ramp_s of r(t) and gravity.
nlohmann::json waves_json(const sea::WaveField& field);

/// run.json (schema deckland.run.v1): scenario echo, seed, randomised values, metrics,
/// success, outcome, success criteria, events, counters, solve times, waves.
nlohmann::json run_json(const LoadedScenario& loaded, const SimulationResult& run);

/// The campaign record of a run (runs.csv row).
RunRecord run_record(const sim::RunResult& result, const std::string& group,
                     const std::string& method, int group_index, int run_index);

/// The short human summary printed by `deckland simulate`.
std::string format_run_summary(const nlohmann::json& run);

}  // namespace deckland::app
