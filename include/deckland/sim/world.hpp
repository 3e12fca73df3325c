#pragma once
/// @file
/// The closed-loop world of the paper's Fig. 5 (DESIGN.md §10-11): sea and boat, the
/// boat's sensors over the radio link, the on-board visual sensors, the USV estimator and
/// predictor, the landing state machine, the MPC trajectory generator, the flight
/// controller and the UAV flight simulator, with the touchdown detector and the
/// ground-truth landing metrics.
///
/// One World tick is one UAV physics step (1 kHz). Per tick, in this order:
///  1. the boat is kept one USV step (100 Hz, its own RK4) ahead of the UAV; the deck
///     at UAV time is interpolated between the two boat states (contact, sensors);
///  2. the boat's GNSS and IMU sample at USV time and go over the radio link into delay
///     queues; the UAV's odometry, AprilTag and UVDAR sample at UAV time and wait in
///     delay queues for their processing latency (measurements are used only once
///     t >= t_arrival);
///  3. the touchdown detector samples the UAV IMU, the range finder and the commanded
///     thrust (never the contact ground truth);
///  4. every mission cycle (50 Hz): arrived measurements go to the estimator, which
///     advances to now; the predictor gives the pad over 20 x 0.1 s; the state machine
///     updates from the UAV odometry and the prediction; the planner plans when due
///     (10 Hz NAVIGATION, 50 Hz FOLLOW/LANDING) and hands its trajectory to the tracker;
///  5. the position loop (100 Hz) and the rate loop + allocation (500 Hz) update from the
///     latest UAV odometry and gyro;
///  6. the UAV physics step with the feet against the deck (the pad rectangle) and the
///     water; the hull outside the pad is checked separately;
///  7. at the first foot contact the metrics are taken from ground truth.
/// The run ends at Landed (+ settle), at a water or hull contact, at Aborted, at a
/// numerical divergence, or at the time limit.
///
/// No I/O, no globals; everything is allocated at construction.

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <memory>
#include <string_view>
#include <vector>

#include "deckland/math/euler_state.hpp"
#include "deckland/mission/state.hpp"
#include "deckland/mission/state_machine.hpp"
#include "deckland/mpc/landing_mpc.hpp"
#include "deckland/planner/trajectory_generator.hpp"
#include "deckland/sim/scenario.hpp"

namespace deckland::sim {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Ground truth at the first foot contact (DESIGN.md §10). NaN when there was none.
struct LandingMetrics {
  /// Distance in the pad plane from the pad centre to the UAV centre [m].
  double position_error_m = kNaN;
  /// |relative velocity of the UAV to the deck point under it|, in the pad plane [m/s].
  double horizontal_velocity_error_mps = kNaN;
  /// Closing speed along the pad normal (positive toward the deck) [m/s].
  double vertical_impact_velocity_mps = kNaN;
  /// UAV minus deck ZYX Euler angles, wrapped to (-180, 180] [deg].
  double roll_error_deg = kNaN;
  double pitch_error_deg = kNaN;
  double yaw_error_deg = kNaN;
  /// From the start of the last Descent to the first contact [s].
  double landing_duration_s = kNaN;
  /// From t = 0 (mission start) to the first contact (the run's end without one) [s].
  double total_time_s = kNaN;
  /// LANDING -> FOLLOW/Climb fallbacks (the state machine's count) [-].
  int aborted_landings = 0;
  /// The UAV centre at the first contact in the pad frame P (x forward, y left, from the
  /// pad centre; position_error_m = hypot(x, y)) [m].
  double touchdown_x_pad_m = kNaN;
  double touchdown_y_pad_m = kNaN;
};

/// The first failed criterion (or success).
enum class Outcome : std::uint8_t {
  kSuccess,
  kWaterContact,   ///< a foot touched the water first
  kHullContact,    ///< the UAV touched the hull outside the pad first
  kOutsidePad,     ///< touchdown with the UAV centre outside the pad rectangle
  kImpactTooFast,  ///< vertical impact above the limit
  kRollError,      ///< |roll error| above the limit
  kPitchError,     ///< |pitch error| above the limit
  kTimeLimit,      ///< no touchdown within the time limit
  kAborted,        ///< the state machine gave up (Aborted)
  kDiverged,       ///< a simulator state became non-finite
};
/// "success", "water_contact", "hull_contact", "outside_pad", "impact_too_fast",
/// "roll_error", "pitch_error", "time_limit", "aborted", "diverged".
std::string_view to_string(Outcome o);

/// A state-machine transition.
struct EventRecord {
  double t_s = 0.0;
  mission::State from = mission::State::kIdle;
  mission::State to = mission::State::kIdle;
  mission::Reason reason = mission::Reason::kUavReady;
};

/// Counters over the run.
struct RunCounters {
  long plans = 0;           ///< planner solves (kPlanned + kFallback)
  long plan_fallbacks = 0;  ///< PlanStatus::kFallback (QP failure -> fallback plan)
  long plan_no_prediction = 0;
  long plan_invalid_input = 0;
  long max_qp_iterations = 0;
  long softened_plans = 0;         ///< plans with a state-bound slack > 1e-6
  long trajectories_rejected = 0;  ///< the tracker refused a plan
  long plan_resets = 0;  ///< MPC starts reset from the reference to the odometry (PlanInit)
  /// Estimator: measurements refused at add() (invalid, too old, ...) and updates
  /// rejected by the chi-square gate, summed over the channels.
  long estimator_add_rejected = 0;
  long estimator_gated = 0;
  long estimator_forced = 0;
  long estimator_accepted = 0;
  int wave_identifications = 0;
  long link_sent = 0;
  long link_lost = 0;
  long apriltag_valid = 0;  ///< valid AprilTag detections delivered to the estimator
  long uvdar_valid = 0;
  long queue_overflows = 0;
};

struct RunResult {
  bool touchdown = false;  ///< a foot touched the pad (ground truth)
  bool success = false;
  Outcome outcome = Outcome::kTimeLimit;
  LandingMetrics metrics{};
  std::vector<EventRecord> events;  ///< every mission transition, in order
  RunCounters counters{};
  mission::State final_state = mission::State::kIdle;
  double end_time_s = 0.0;             ///< simulated time at the end [s]
  double first_contact_time_s = kNaN;  ///< ground-truth first foot contact [s]
  /// What the first contact touched: "deck", "water", "hull" or "none".
  std::string_view first_contact_surface = "none";
  double touchdown_detected_time_s = kNaN;  ///< TouchdownDetector latch time [s]
  double landed_time_s = kNaN;              ///< mission Landed [s]
  /// Estimated pad position error at the first contact (estimate - truth), for the
  /// estimator's share of the landing error [m].
  Eigen::Vector3d pad_estimate_error_w = Eigen::Vector3d::Constant(kNaN);
  std::uint64_t seed = 0;
};

/// One row of the time series (at WorldRates::trace_hz).
struct TraceRow {
  double t_s = 0.0;
  math::EulerState uav{};           ///< UAV truth (CoG, ZYX Euler, velocity, Euler rates)
  math::EulerState deck{};          ///< pad truth (pad centre P)
  math::EulerState pad_estimate{};  ///< the estimator's pad now (NaN before it starts)
  double pad_cov_trace_m2 = kNaN;
  /// The tracker's reference now (position, velocity, acceleration, heading).
  Eigen::Vector3d ref_p_w = Eigen::Vector3d::Constant(kNaN);
  Eigen::Vector3d ref_v_w = Eigen::Vector3d::Constant(kNaN);
  Eigen::Vector3d ref_a_w = Eigen::Vector3d::Constant(kNaN);
  double ref_heading_rad = kNaN;
  mission::State state = mission::State::kIdle;
  mission::Phase phase = mission::Phase::kNone;
  planner::PlanStatus plan_status = planner::PlanStatus::kNotPlanning;  ///< last plan's
  mpc::MpcStatus mpc_status = mpc::MpcStatus::kInvalidInput;
  int mpc_iterations = 0;
  double d_to_deck_m = kNaN;   ///< feet above the deck used for Q_t (last plan) [m]
  double thrust_cmd_n = kNaN;  ///< commanded collective thrust [N]
  int feet_in_contact = 0;
  double t_last_visual_s = kNaN;  ///< arrival of the last visual measurement used [s]
  double t_last_link_s = kNaN;    ///< arrival of the last USV link message [s]
  bool touchdown_detected = false;
  Eigen::Vector4d rotor_omega_radps = Eigen::Vector4d::Zero();
  /// Wall-clock time of the planner solve (TrajectoryGenerator::update: reference and
  /// MPC) of the newest plan since the previous row (at trace_hz = mission_hz: the plan
  /// of this row's tick), std::chrono::steady_clock; NaN without a new plan [us].
  double solve_us = kNaN;
};

/// Receives the trace. Optional hooks: plan_begin()/plan_end() bracket every due planner
/// update; plan() receives every new plan (PlanStatus kPlanned or kFallback): its time,
/// the MPC's planned horizon (mpc::kHorizon samples at t_s + k mpc::kStepS, sample 0 the
/// initial state) and the solve's wall-clock time (steady_clock around the planner's
/// update, measured by the world; the only clock the core reads) [us].
class TraceSink {
 public:
  virtual ~TraceSink() = default;
  virtual void row(const TraceRow& r) = 0;
  virtual void plan_begin(double /*t_s*/) {}
  virtual void plan_end(double /*t_s*/, const planner::PlanOutput& /*out*/) {}
  virtual void plan(double /*t_s*/, const mpc::Trajectory& /*horizon*/, double /*solve_us*/) {}
};

class World;

/// One landing: a pure function of (scenario, seed).
/// @throws std::invalid_argument if the scenario (or a module's parameters) is invalid.
RunResult run_landing(const Scenario& scenario, std::uint64_t seed, TraceSink* sink = nullptr);

/// The seed of one random stream of a run (SplitMix64 of seed and stream id).
std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t stream);

/// The random streams of a run. Tools that rebuild part of the world (`deckland estimate`)
/// use the same ids, so one seed gives the same sea and the same boat sensors.
enum Stream : std::uint64_t {
  kWaves = 1,
  kUsvGnss,
  kUsvImu,
  kLink,
  kAprilTag,
  kUvdar,
  kOdometry,
  kUavImu,
  kRangeFinder,
  kFlight,
  kWander = 101,  ///< `deckland estimate`'s UAV wander
};

/// The run's sea: the scenario's waves with the run's phases, ramping up from the start
/// of the boat's history at t_start_s (Scenario::waves).
sea::WaveParams seeded_waves(const Scenario& s, std::uint64_t seed, double t_start_s);

/// The world, stepwise (tests and tools); run_landing() is World(s, seed).run(sink).
class World {
 public:
  /// @throws std::invalid_argument for an invalid scenario.
  World(const Scenario& scenario, std::uint64_t seed);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  /// One UAV physics step. Returns false once the run has ended.
  bool step(TraceSink* sink = nullptr);
  /// Steps until the end and returns the result.
  RunResult run(TraceSink* sink = nullptr);

  double time_s() const;
  bool finished() const;
  mission::State mission_state() const;
  const RunResult& result() const;  ///< so far (final after the end)
  const Scenario& scenario() const;
  /// The sea the run uses (the scenario's waves with the run's seeded phases).
  const sea::WaveField& waves() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace deckland::sim
