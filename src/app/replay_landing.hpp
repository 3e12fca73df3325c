#pragma once
/// @file
/// The closed-loop landing replay on a recorded deck trajectory, shared by
/// `deckland mpc-replay` and `deckland bench mpc` (README "mpc-replay").
///
/// The UAV starts with its feet start_height above the deck at row start_row, level,
/// with the deck's yaw and velocity, and lands with planner::TrajectoryGenerator's
/// Descent and Flare (§4.3; the landing profile's v_la down to the flare height, then v_fa,
/// Table 3), the same generator and profile as the closed loop. The planner runs once per
/// recorded row (0.1 s); its deck prediction over the horizon is the recorded future (a
/// perfect predictor, as in the authors' prototype). Touchdown: the first of the four landing
/// feet (landing_gear_height below the centre of gravity along the body z, at
/// +-foot_half_span in x and y) reaches the deck plane.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "deckland/math/euler_state.hpp"
#include "deckland/mission/landing_profile.hpp"
#include "deckland/mpc/landing_mpc.hpp"
#include "deckland/planner/trajectory_generator.hpp"
#include "deckland/uav/uav_params.hpp"

namespace deckland::app {

/// Rows of a deck CSV (t,x,y,z,roll,pitch,yaw,vx,vy,vz,roll_rate,pitch_rate,yaw_rate).
struct DeckRecording {
  std::vector<double> t;
  std::vector<math::Vector12> x;
  double dt = 0.1;
  int rows() const { return static_cast<int>(x.size()); }
  /// Deck state at time t (cubic Hermite on the pose with the recorded rates, linear on
  /// the rates); clamped to the recording.
  math::Vector12 at(double time) const;
};

/// @throws ConfigError with a clear message for a missing file, a wrong header, a bad
/// value, too few rows or rows not 0.1 s apart.
DeckRecording load_deck_csv(const std::string& path);

enum class PlantKind { kLinear, kNonlinear };

struct ReplayConfig {
  mpc::MpcParams mpc{};
  uav::UavParams uav{};
  /// The planner (its weights, faa, tilt_consistent_reference, the pad of paper §5.1);
  /// the landing-gear height is taken from `uav`.
  planner::PlannerParams planner{};
  mission::LandingProfile landing{};  ///< the same defaults as `simulate`
  PlantKind plant = PlantKind::kLinear;
  int start_row = 183;
  double start_height_m = 5.0;
  int substeps = 100;  ///< plant steps per MPC step (1 ms)
};

/// Reads MPC, limit, weight and landing overrides (README "mpc-replay config").
/// @throws ConfigError "file:line: key: expected ..., got ...".
void load_replay_config(const std::string& path, ReplayConfig& cfg);

/// What one MPC cycle was given (to re-run the same QPs in the benchmark).
struct CycleInput {
  double t = 0.0;
  math::Vector12 x0 = math::Vector12::Zero();
  Eigen::Vector4d u_prev = Eigen::Vector4d::Zero();
  std::array<math::Vector12, mpc::kHorizon> reference{};
  mpc::WeightSet weights{};  ///< the phase's weight set (TrajectoryGenerator::weights_for)
  bool flare = false;
  double d = 0.0;
  bool over_pad = true;
};

struct TraceRow {
  double t = 0.0;
  math::Vector12 uav = math::Vector12::Zero();
  math::Vector12 deck = math::Vector12::Zero();
  Eigen::Vector4d u = Eigen::Vector4d::Zero();
  Eigen::Vector4d du = Eigen::Vector4d::Zero();
  double solve_us = 0.0;
  mpc::MpcStatus status = mpc::MpcStatus::kSolved;
};

struct ReplayResult {
  bool touched_down = false;
  double touchdown_time_s = 0.0;  ///< from the start of the replay
  double position_error_m = 0.0;  ///< in the pad plane, pad centre to UAV centre
  double roll_error_deg = 0.0;    ///< UAV - deck, signed
  double pitch_error_deg = 0.0;
  double yaw_error_deg = 0.0;
  double vertical_impact_velocity_mps = 0.0;  ///< closing speed along the pad normal
  double horizontal_velocity_error_mps = 0.0;
  int cycles = 0;
  int fallbacks = 0;
  std::vector<double> solve_us;
  std::vector<TraceRow> trace;
  std::vector<CycleInput> inputs;
};

/// @throws std::invalid_argument for a start row too close to the end of the recording.
ReplayResult run_replay(const DeckRecording& deck, const ReplayConfig& cfg);

/// Nearest-rank percentile (p in [0, 100]) of a copy of v; 0 for an empty v.
double percentile(std::vector<double> v, double p);

}  // namespace deckland::app
