#pragma once
/// @file
/// What one closed-loop landing run produces (DESIGN.md §10): the ground-truth touchdown
/// metrics, the outcome, the mission events, the counters, and the trace rows with their
/// sink. sim::World (world.hpp) fills them; the app writes them (run.json, trace.csv,
/// plan.csv, runs.csv).

#include <Eigen/Core>

#include <cstdint>
#include <limits>
#include <string_view>
#include <vector>

#include "deckland/math/euler_state.hpp"
#include "deckland/mission/landing_profile.hpp"
#include "deckland/mission/state.hpp"
#include "deckland/mpc/landing_mpc.hpp"
#include "deckland/onboard/pilot.hpp"
#include "deckland/planner/trajectory_generator.hpp"
#include "deckland/sim/faults.hpp"
#include "deckland/sim/post_contact.hpp"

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
  kAborted,        ///< the state machine gave up (Aborted) and the hold was not safe
  kDiverged,       ///< a simulator state became non-finite
  /// The state machine gave up (Aborted) and the UAV held safely: no contact through
  /// Scenario::abort_hold_s, above the minimum altitude at its end. Not a success.
  kSafeAbort,
  // After a first deck contact that met the touchdown criteria (post_contact.hpp); a later
  // hull or water contact is kHullContact / kWaterContact.
  kBounced,     ///< all feet left the deck by more than PostContactParams::max_bounce_m
  kTippedOver,  ///< tilt against the deck beyond the static tip-over angle
  kSlidOff,     ///< the UAV centre left the pad rectangle
  kNotSettled,  ///< no failure, but not settled (feet on the pad, motors idle) in time
};
/// "success", "water_contact", "hull_contact", "outside_pad", "impact_too_fast",
/// "roll_error", "pitch_error", "time_limit", "aborted", "diverged", "safe_abort",
/// "bounced", "tipped_over", "slid_off", "not_settled".
std::string_view to_string(Outcome o);

/// A state-machine transition.
struct EventRecord {
  double t_s = 0.0;
  mission::State from = mission::State::kIdle;
  mission::State to = mission::State::kIdle;
  mission::Reason reason = mission::Reason::kUavReady;
};

/// An aborted landing (a LANDING -> FOLLOW/Climb fallback) or the mission's end in Aborted,
/// with the injected faults active then (run.json "aborts").
struct AbortRecord {
  EventRecord event{};
  FaultMask active_faults = 0;  ///< bit i: Scenario::faults[i]
};

/// Counters over the run: the on-board stack's (onboard::PilotCounters) and the world's.
struct RunCounters : onboard::PilotCounters {
  long link_sent = 0;
  long link_lost = 0;
  long queue_overflows = 0;
  long fault_dropped = 0;  ///< measurements and packets an injected fault removed
};

struct RunResult {
  bool touchdown = false;  ///< a foot touched the pad (ground truth)
  bool success = false;
  Outcome outcome = Outcome::kTimeLimit;
  LandingMetrics metrics{};
  std::vector<EventRecord> events;  ///< every mission transition, in order
  std::vector<AbortRecord> aborts;  ///< every aborted landing and the Aborted end, in order
  std::vector<FaultRecord> faults;  ///< the scenario's faults, when each started
  double aborted_time_s = kNaN;     ///< the state machine's Aborted [s]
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
  /// The landing profile the pilot flew (the scenario's, as the method adapts it).
  mission::LandingProfile landing_profile{};
  /// The on-board stack's cycle and planner wall-clock times (PilotPort::timings).
  onboard::CycleTimings timings{};
  /// The judgement at the first deck contact alone (the touchdown criteria of
  /// compute_metrics); `outcome` is it when it failed, else the post-contact one.
  Outcome touchdown_outcome = Outcome::kTimeLimit;
  /// After the first deck contact (post_contact.hpp); judged == false without one.
  PostContactRecord post_contact{};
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

/// Receives the trace. Optional hook: plan() receives every new plan (PlanStatus kPlanned or
/// kFallback): its time, the planned horizon (mpc::kHorizon samples at t_s + k mpc::kStepS,
/// sample 0 the initial state) and the solve's wall-clock time (onboard::CycleOutput::
/// solve_us: steady_clock around the planner's update) [us].
class TraceSink {
 public:
  virtual ~TraceSink() = default;
  virtual void row(const TraceRow& r) = 0;
  virtual void plan(double /*t_s*/, const mpc::Trajectory& /*horizon*/, double /*solve_us*/) {}
};

}  // namespace deckland::sim
