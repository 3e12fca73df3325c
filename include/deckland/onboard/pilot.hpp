#pragma once
/// @file
/// The whole on-board landing stack as one object a host feeds and cycles (DESIGN.md §1):
/// the USV estimator and predictor, the landing state machine (§4.2, Fig. 3), the touchdown
/// detector, the trajectory generator (§4.3) and the hand-over of its plans to the tracker.
/// The host is the simulator (sim::World), a ROS node, or a user's own flight stack: it
/// delivers every measurement with add() when it arrives on the UAV's computer, and calls
/// cycle() at the mission rate (50 Hz, §5.3). The result is the trajectory for the host's
/// tracker (mpc::Trajectory, 0.1 s samples over the 2 s horizon), the mission state and
/// phase, and a status.
///
/// Like PX4's MulticopterPositionControl around PositionControl, the Pilot owns the timing
/// and the plumbing, while the pure parts (estimation::UsvEstimator, planner::
/// TrajectoryGenerator, mission::MissionStateMachine) keep their own interfaces. Two
/// implementations: onboard::FaaPilot (MPC-FAA and its no-FAA ablation, faa_pilot.hpp) and
/// onboard::NePilot (the MPC-NE baseline, ne_pilot.hpp).
///
/// One cycle (cycle()):
///  1. the estimator takes the range finder's newest deck return and advances to t;
///  2. the predictor gives the pad over the horizon: every cycle in FOLLOW and LANDING, at
///     the 10 Hz planner rate in NAVIGATION (the state machine reads the last prediction at
///     the current time in between);
///  3. the state machine updates from the odometry, the prediction, the link and visual
///     contact times and the touchdown detector;
///  4. the planner plans when due (10 Hz NAVIGATION, 50 Hz FOLLOW and LANDING), from the MPC
///     initial state PlanInit chooses, and a new plan is handed over: counted, offered to
///     the pilot's copy of the tracker's interpolation (which PlanInit samples), and returned.
///
/// Nothing here reads ground truth, does I/O or keeps globals; nothing allocates after
/// construction except the estimator's re-discretisation when the wave model changes.

#include <Eigen/Core>

#include <cstdint>
#include <limits>
#include <string_view>

#include "deckland/control/disturbance_observer.hpp"
#include "deckland/control/trajectory_tracker.hpp"
#include "deckland/math/euler_state.hpp"
#include "deckland/mission/feasibility.hpp"
#include "deckland/mission/landing_profile.hpp"
#include "deckland/mission/mission_params.hpp"
#include "deckland/mission/state_machine.hpp"
#include "deckland/mission/touchdown_detector.hpp"
#include "deckland/mpc/trajectory.hpp"
#include "deckland/onboard/cycle_timing.hpp"
#include "deckland/planner/deck_prediction.hpp"
#include "deckland/planner/trajectory_generator.hpp"
#include "deckland/sensing/measurements.hpp"

namespace deckland::onboard {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Where each MPC solve starts (the x0 of eq. 19-21). The paper's MPC runs inside the MRS
/// MPC tracker, which starts every solve from its own reference; `kReference` does the
/// same with the previous plan as the tracker interpolates it (the SE(3) controller closes
/// the loop around it), and resets to the odometry whenever the UAV is further from the
/// reference than the thresholds (or no current plan exists).
struct PlanInit {
  enum class Mode : std::uint8_t {
    kMeasured,           ///< all 12 states from the UAV odometry
    kReferenceAttitude,  ///< position, velocity, yaw measured; roll, pitch, rates from the plan
    kReference,          ///< all from the plan, reset to the odometry beyond the thresholds
  };
  Mode mode = Mode::kReference;
  /// Reset thresholds [m], [m/s]: a few times the SE(3) tracking error of a landing
  /// (centimetres to a decimetre), well below the pad's half-width.
  double reset_position_m = 0.5;
  double reset_velocity_mps = 0.5;
  /// ... and beyond this rotation between the reference and the measured attitude [rad]
  /// (a UAV that cannot follow the planned attitude, e.g. a large heading change).
  double reset_attitude_rad = 0.2;

  /// @throws std::invalid_argument naming the first invalid field.
  void validate() const;
};
/// "measured", "reference_attitude", "reference".
std::string_view to_string(PlanInit::Mode m);

/// The downward range finder on the UAV (its driver's output).
struct RangeReturn {
  double t_s = kNaN;         ///< measurement time [s]
  bool valid = false;        ///< false: no return within the sensor's range
  double distance_m = kNaN;  ///< along -z of C from the sensor's origin [m]
};

/// What the touchdown detector needs besides the range (mission::TouchdownDetector): the
/// UAV IMU's specific force and the commanded thrust, at the IMU rate.
struct TouchdownSample {
  double t_s = kNaN;
  double thrust_cmd_n = kNaN;           ///< commanded collective thrust, 0 when disarmed [N]
  double specific_force_z_mps2 = kNaN;  ///< accelerometer, body z (+g at hover) [m/s^2]
};

/// What add() did with a measurement.
enum class AddStatus : std::uint8_t {
  kAccepted,  ///< stored; used from the next cycle on
  kUnused,    ///< this pilot does not use this kind of measurement (MPC-NE: GNSS, IMU, UVDAR)
  kRejected,  ///< invalid, non-finite, too old, or refused by the estimator (counted)
};
std::string_view to_string(AddStatus s);

/// The host's side of one cycle.
struct CycleInput {
  double t_s = kNaN;               ///< the host's clock [s], non-decreasing
  bool landing_requested = false;  ///< the landing command (Idle waits for it)
  bool armed = false;              ///< the motors are armed and the UAV flies
};

/// The status of one cycle.
enum class CycleStatus : std::uint8_t {
  kOk,
  kNoOdometry,         ///< no valid UAV odometry yet: the mission ran, the planner did not
  kInvalidTime,        ///< t_s is NaN or infinite: ignored
  kTimeWentBackwards,  ///< t_s before the previous cycle's: ignored
};
std::string_view to_string(CycleStatus s);

/// The planner's side of a cycle, as a host reports it.
struct PlanSummary {
  planner::PlanStatus status = planner::PlanStatus::kNotPlanning;
  mpc::MpcStatus mpc_status = mpc::MpcStatus::kInvalidInput;
  int iterations = 0;
  double d_to_deck_m = 0.0;  ///< feet above the deck of the last plan [m]
};

struct CycleOutput {
  CycleStatus status = CycleStatus::kOk;
  mission::State state = mission::State::kIdle;
  mission::Phase phase = mission::Phase::kNone;
  bool transitioned = false;  ///< `event` is a transition of this cycle
  mission::MissionEvent event{};
  /// The new plan of this cycle for the host's tracker (PlanStatus kPlanned or kFallback),
  /// nullptr without one; valid until the next cycle.
  const mpc::Trajectory* trajectory = nullptr;
  PlanSummary plan{};
  /// Wall-clock time of the planner solve behind `trajectory` (steady_clock around the
  /// reference and the MPC); NaN without a new plan [us].
  double solve_us = kNaN;
  /// Wall-clock time of this whole cycle (steady_clock from the call to the return: the
  /// estimator's updates, the prediction, the state machine and the planner) [us].
  double cycle_us = kNaN;
  /// The same cycle's CPU time in the calling thread (a preempted cycle's wall time is
  /// longer) [us]; NaN where the clock is missing.
  double cycle_cpu_us = kNaN;
  bool deck_prediction_valid = false;
  /// The external acceleration on the UAV that `trajectory` assumes [m/s^2] (offset-free
  /// MPC, control/disturbance_observer.hpp): the host's position controller subtracts it
  /// from the trajectory's acceleration in its thrust feed-forward
  /// (control::FlightController::set_disturbance). Zero when the planner does not use it.
  Eigen::Vector3d disturbance_accel_w = Eigen::Vector3d::Zero();
};

/// Counters over the pilot's life.
struct PilotCounters {
  long plans = 0;           ///< planner solves (kPlanned + kFallback)
  long plan_fallbacks = 0;  ///< PlanStatus::kFallback (QP failure -> fallback plan)
  long plan_no_prediction = 0;
  long plan_invalid_input = 0;
  long max_qp_iterations = 0;
  long softened_plans = 0;         ///< plans with a state-bound slack > 1e-6
  long trajectories_rejected = 0;  ///< the tracker refused a plan (not handed to the host)
  long plan_resets = 0;  ///< MPC starts reset from the reference to the odometry (PlanInit)
  /// Estimator: measurements refused at add() (invalid, too old, ...) and updates
  /// rejected by the chi-square gate, summed over the channels.
  long estimator_add_rejected = 0;
  long estimator_gated = 0;
  long estimator_forced = 0;
  long estimator_accepted = 0;
  int wave_identifications = 0;
  /// Touchdown timing (FaaPilot): cycles the Descent's guide was held for a quieter deck.
  long timing_hold_cycles = 0;
  long apriltag_valid = 0;  ///< valid AprilTag detections the estimator took
  long uvdar_valid = 0;
  long odometry_rejected = 0;  ///< invalid or non-finite UAV odometry
};

/// The parameters every pilot shares. The host fills them from its configuration
/// (sim: sim::Scenario; ROS: the same YAML).
struct PilotParams {
  /// h_a, h_t, v_la, v_fa, the flare height, the guide acceleration and the alignment
  /// time (mission/landing_profile.hpp): one profile for the state machine and the planner.
  mission::LandingProfile landing{};
  mission::MissionParams mission{};
  mission::TouchdownParams touchdown{};
  mission::FeasibilityLimits feasibility{};
  planner::PlannerParams planner{};
  mpc::MpcParams mpc{};
  uav::UavParams uav{};
  PlanInit plan_init{};
  /// The rate the host calls cycle() at (mission_hz, §5.3) [Hz].
  double cycle_rate_hz = 50.0;
  /// The range finder's origin in C [m] and its noise [m] (sim::RangeFinderParams'
  /// defaults: 5 cm below the CoG, LIDAR-Lite v3's +-2.5 cm).
  Eigen::Vector3d range_finder_position_c{0.0, 0.0, -0.05};
  /// The external-acceleration observer (wind, a weak rotor, a mass error) and whether the
  /// planner uses it (control/disturbance_observer.hpp; MPC-FAA only: MPC-NE as published
  /// has none).
  control::DisturbanceObserverParams disturbance{};
  double range_finder_noise_std_m = 0.02;

  /// @throws std::invalid_argument naming the first invalid field.
  void validate() const;
};

class Pilot {
 public:
  virtual ~Pilot() = default;
  Pilot(const Pilot&) = delete;
  Pilot& operator=(const Pilot&) = delete;

  /// The UAV's own odometry (the flight stack's state estimate).
  AddStatus add(const sensing::UavOdometry& m);
  /// The USV's GNSS and IMU packets as they arrive over the link.
  AddStatus add(const sensing::UsvGnssMeasurement& m) { return on_add(m); }
  AddStatus add(const sensing::UsvImuMeasurement& m) { return on_add(m); }
  /// Visual detections of the USV (AprilTag on the pad, UVDAR markers), placed in W.
  AddStatus add(const sensing::AprilTagMeasurement& m) { return on_add(m); }
  AddStatus add(const sensing::UvdarMeasurement& m) { return on_add(m); }
  /// The downward range finder: the touchdown detector's range, and (FaaPilot) a deck
  /// height measurement when its beam hits the predicted pad.
  AddStatus add(const RangeReturn& m);
  /// The IMU and thrust sample of the touchdown detector (with the newest range).
  void add(const TouchdownSample& s);

  /// Applies the measurements added so far and advances the estimate to t, without a
  /// mission cycle: the estimator running on the companion computer before the mission
  /// starts (the boat's history).
  void advance_estimation(double t_s) { on_feed(t_s); }

  /// One mission cycle at the host's time. Never throws; allocation-free.
  const CycleOutput& cycle(const CycleInput& in);

  /// Counters so far (the estimator's are summed when asked).
  PilotCounters counters() const;
  /// Every cycle's and every planner solve's wall-clock time so far (cycle_timing.hpp).
  const CycleTimings& timings() const { return timings_; }
  const PilotParams& params() const { return params_; }
  /// The profile this pilot flies (PilotParams::landing as the method adapts it).
  const mission::LandingProfile& landing_profile() const { return params_.landing; }
  const planner::DeckPrediction& deck_prediction() const { return deck_pred_; }
  const mission::MissionStateMachine& mission() const { return msm_; }
  const mission::TouchdownDetector& touchdown() const { return detector_; }
  /// The last plan the tracker accepted.
  const mpc::Trajectory& accepted_plan() const { return last_plan_; }
  /// Arrival of the last USV link message and of the last visual measurement used [s].
  double t_last_link_s() const { return t_last_link_; }
  double t_last_visual_s() const { return t_last_visual_; }
  const CycleOutput& last_output() const { return out_; }
  /// The observer's external acceleration on the UAV in W [m/s^2] (zero before the first
  /// odometry and thrust; held from the touchdown on).
  const Eigen::Vector3d& disturbance_accel_w() const { return dob_.accel_w(); }

 protected:
  /// The method's parameters (as it adapts PilotParams).
  /// @throws std::invalid_argument for invalid parameters.
  explicit Pilot(const PilotParams& params);

  /// A new plan of a planning cycle, for the hand-over.
  struct PlanStep {
    planner::PlanStatus status = planner::PlanStatus::kNotPlanning;
    long qp_iterations = 0;
    double max_slack = 0.0;                       ///< largest state-bound slack of the QP
    const mpc::Trajectory* trajectory = nullptr;  ///< the plan (kPlanned, kFallback)
    double solve_us = kNaN;
    Eigen::Vector3d disturbance_w = Eigen::Vector3d::Zero();  ///< the plan assumes it
  };

  virtual AddStatus on_add(const sensing::UsvGnssMeasurement& m) = 0;
  virtual AddStatus on_add(const sensing::UsvImuMeasurement& m) = 0;
  virtual AddStatus on_add(const sensing::AprilTagMeasurement& m) = 0;
  virtual AddStatus on_add(const sensing::UvdarMeasurement& m) = 0;
  /// Step 1: the measurements into the estimate, advanced to t.
  virtual void on_feed(double t_s) = 0;
  /// Step 2: the prediction at t0 + k 0.1 s (out.valid false without one).
  virtual void on_predict(double t_s, planner::DeckPrediction& out) = 0;
  /// Step 3: the method's inputs of the state machine: the pad covariance, the feasibility
  /// of the prediction, the contact times (the rest is filled in).
  virtual void complete_mission_input(double t_s, mission::MissionInput& in) const = 0;
  /// Step 4: one planning cycle from the odometry state x.
  virtual PlanStep on_plan(const planner::UavPlanState& x, mission::State state) = 0;
  virtual PlanSummary plan_summary() const = 0;
  /// The method's estimator counters.
  virtual void add_estimator_counters(PilotCounters& c) const = 0;

  /// The UAV state from the newest odometry (position, ZYX Euler, velocity, Euler rates).
  math::EulerState uav_state() const;
  bool have_odometry() const { return have_odom_; }
  const sensing::UavOdometry& odometry() const { return odom_; }
  const RangeReturn& range() const { return range_; }
  /// The pad's position-covariance trace of the prediction at time t [m^2].
  double cov_trace_at(double t_s) const;
  bool prediction_feasible() const;
  /// The tracker's interpolation of the accepted plans (PlanInit samples it).
  control::TrajectoryTracker& tracker() { return tracker_; }
  void note_link(double t_arrival) { t_last_link_ = t_arrival; }
  void note_visual(double t_arrival) { t_last_visual_ = t_arrival; }
  PilotCounters& own_counters() { return counters_; }
  /// Wall-clock time of this cycle that is not the UAV's (a simulator's wait for a worker
  /// at a simulated deadline): left out of CycleOutput::cycle_us [us].
  void note_untimed_us(double us) { untimed_us_ += us; }

 private:
  /// cycle() without its timing.
  void run_cycle(const CycleInput& in);
  /// Counts a planning cycle and hands a new plan over.
  bool hand_over(const PlanStep& step);
  /// Aborted: the safe hold. On entry the hold point is the UAV's position, raised to at
  /// least the minimum altitude plus the climb margin (MissionParams); the trajectory climbs
  /// there at the planner's climb speed and hovers, heading kept. Re-issued at the
  /// navigation rate so the tracker never runs out of it.
  void hold(double t_s, const math::EulerState& x, bool entered);

  PilotParams params_;
  mission::MissionStateMachine msm_;
  mission::TouchdownDetector detector_;
  control::TrajectoryTracker tracker_;
  planner::DeckPrediction deck_pred_{};
  sensing::UavOdometry odom_{};
  bool have_odom_ = false;
  RangeReturn range_{};
  double t_last_link_ = kNaN;
  double t_last_visual_ = kNaN;
  mpc::Trajectory last_plan_{};
  PilotCounters counters_{};
  CycleTimings timings_{};
  double untimed_us_ = 0.0;
  CycleOutput out_{};
  long cycles_ = 0;
  double t_last_cycle_ = kNaN;
  int n_slow_prediction_ = 1;  ///< cycles per prediction in NAVIGATION
  control::DisturbanceObserver dob_;
  double thrust_n_ = kNaN;  ///< newest commanded collective thrust (TouchdownSample)
  double t_thrust_ = kNaN;
  mpc::Trajectory hold_{};
  Eigen::Vector3d hold_start_w_ = Eigen::Vector3d::Zero();
  double hold_z_ = kNaN;
  double hold_heading_ = 0.0;
  double hold_t0_ = kNaN;
};

}  // namespace deckland::onboard
