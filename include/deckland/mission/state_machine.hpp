#pragma once
/// @file
/// The landing state machine of the paper's Fig. 3 (§4.2) with the fallbacks of
/// DESIGN.md §5: a pure, deterministic core (setters/update/getters, no I/O, no clock, no
/// allocation in update()). The caller feeds one MissionInput per planner cycle and reads
/// the state, the phase and at most one transition event per update.

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <limits>

#include "deckland/mission/mission_params.hpp"
#include "deckland/mission/state.hpp"

namespace deckland::mission {

namespace detail {
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

/// Everything the machine looks at, per update. Any NaN field means "not available": a
/// guard that needs it is false (so the machine never advances on it), and a fallback
/// condition that needs it counts as failing (so a landing in progress backs off).
struct MissionInput {
  double t_s = detail::kNaN;       ///< time of this update [s], non-decreasing
  bool landing_requested = false;  ///< the landing command (Idle waits for it)
  bool uav_flying = false;         ///< the flight stack reports the UAV airborne and ready
  Eigen::Vector3d p_w_uav = Eigen::Vector3d::Constant(detail::kNaN);  ///< UAV position in W [m]
  Eigen::Vector3d v_w_uav = Eigen::Vector3d::Constant(detail::kNaN);  ///< UAV velocity in W [m/s]
  /// UAV centre of gravity above the pad surface [m]. If NaN, p_w_uav.z - p_w_pad.z is used.
  double height_above_deck_m = detail::kNaN;
  Eigen::Vector3d p_w_pad = Eigen::Vector3d::Constant(detail::kNaN);  ///< pad centre in W [m]
  Eigen::Vector3d v_w_pad = Eigen::Vector3d::Constant(detail::kNaN);  ///< pad velocity in W [m/s]
  double pad_position_cov_trace_m2 = detail::kNaN;  ///< trace of the pad position covariance [m^2]
  double t_last_link_s = detail::kNaN;    ///< time of the last USV message over the link [s]
  double t_last_visual_s = detail::kNaN;  ///< time of the last AprilTag/UVDAR measurement [s]
  /// The predicted USV trajectory is feasible for the UAV (see evaluate_feasibility()).
  bool prediction_feasible = false;
  bool touchdown_detected = false;  ///< TouchdownDetector output (never simulator contact)
  /// The detector has the votes of a touchdown and waits for their persistence
  /// (TouchdownStatus::kCandidate). In Flare it holds the fallbacks: a UAV whose feet are
  /// probably on the deck must not be flown away from it on a timeout (issue 14: measured,
  /// a pad-lost timeout 0.09 s after the first contact lifted a landed UAV 0.29 m and tipped
  /// it over; the old first-contact judgement had called it a success).
  bool touchdown_suspected = false;
};

/// One transition.
struct MissionEvent {
  double t_s = detail::kNaN;
  State from = State::kIdle;
  State to = State::kIdle;
  Reason reason = Reason::kUavReady;
  int aborted_landings = 0;  ///< the count after this transition
};

/// Result of update(): a status for the input itself.
enum class UpdateStatus : std::uint8_t {
  kOk,
  kInvalidTime,        ///< t_s is NaN or infinite: the input was ignored
  kTimeWentBackwards,  ///< t_s < the previous update's: the input was ignored
};

struct MissionOutput {
  UpdateStatus status = UpdateStatus::kOk;
  State state = State::kIdle;
  Phase phase = Phase::kNone;
  bool transitioned = false;  ///< true when `event` is a new transition of this update
  MissionEvent event{};
};

/// The guards as evaluated in the last accepted update (diagnostics and tests). The
/// "held" flags include the hold time; the raw ones are the instantaneous conditions.
struct GuardStatus {
  bool uav_ready = false;  ///< requested && flying && link fresh
  bool link_fresh = false;
  bool altitude_reached = false;  ///< |z - h_a| < altitude_tolerance_m
  bool usv_visible = false;       ///< visual age <= visual_acquire_timeout_s
  bool usv_followable = false;    ///< visual age <= follow_visual_timeout_s
  bool stable_above = false;      ///< instantaneous entry condition
  bool stable_above_held = false;
  bool pad_close = false;  ///< horizontal distance < landing_radius_m
  bool prediction_feasible = false;
  bool covariance_ok = false;       ///< trace < covariance_trace_max_m2
  bool landing_conditions = false;  ///< the three above
  bool landing_conditions_held = false;
  bool flare_height_reached = false;
  bool touchdown = false;
  bool touchdown_suspected = false;
  bool over_pad = false;
  bool below_min_altitude = false;
  double horizontal_distance_m = detail::kNaN;  ///< |p_uav - p_pad| in x, y
  double height_above_deck_m = detail::kNaN;    ///< the value used
};

/// Fixed-capacity log of the most recent transitions (oldest first); no allocation.
class EventLog {
 public:
  static constexpr std::size_t kCapacity = 128;
  void push(const MissionEvent& e);
  void clear() { total_ = 0; }
  /// Events retained: min(total(), kCapacity).
  std::size_t size() const { return total_ < kCapacity ? total_ : kCapacity; }
  /// All events ever pushed since the last clear().
  std::size_t total() const { return total_; }
  /// i-th retained event, 0 = oldest retained. Precondition: i < size().
  const MissionEvent& operator[](std::size_t i) const;

 private:
  std::array<MissionEvent, kCapacity> buf_{};
  std::size_t total_ = 0;
};

/// The landing state machine (Fig. 3 of the paper).
///
/// Transitions, evaluated once per update() in this priority order:
/// 1. Landed/Aborted are terminal.
/// 2. !landing_requested -> Idle (kLandingCancelled), from any non-Idle state.
/// 3. mission timeout -> Aborted.
/// 4. Flare: touchdown -> Landed (before the min-altitude guard: the UAV is on something).
/// 5. min-altitude guard: z < min_altitude_m in Approach, Tracking, Tracking stable, and
///    in Descent/Flare when not over the pad -> Climb.
/// 6. the state's own guards, following the cascade of Fig. 3 (a failing guard falls
///    back to the first earlier guard that still holds):
///    - Idle -> Get altitude: UAV ready.
///    - Get altitude -> Approach: altitude reached; -> Idle: not ready.
///    - Approach -> Tracking: USV visible; -> Get altitude: altitude lost (exit tolerance);
///      -> Idle: not ready (the approach target comes over the link).
///    - Tracking -> Tracking stable: stable above, held; Tracking/Tracking stable ->
///      Approach or Get altitude or Idle: USV not visible for follow_visual_timeout_s.
///    - Tracking stable -> Descent: landing conditions, held; -> Tracking: not stable
///      (exit thresholds, debounced).
///    - Descent -> Flare: flare height; -> Tracking: a landing condition failing (exit
///      thresholds, debounced) or a measurement timeout.
///    - Flare -> Tracking: pad missed (debounced) or lost; -> Descent: above the flare exit
///      height.
///    - Climb -> Tracking (USV followable) / Get altitude (ready) / Idle, at
///      min_altitude_m + climb_margin_m.
/// Every LANDING -> Tracking/Climb fallback counts as an aborted landing; one beyond
/// max_aborted_landings goes to Aborted instead. Hold and debounce timers restart on
/// every transition.
class MissionStateMachine {
 public:
  /// @throws std::invalid_argument if params.validate() does.
  MissionStateMachine(const MissionParams& params, const LandingProfile& profile);

  /// One cycle. Never throws, never allocates. At most one transition per call.
  MissionOutput update(const MissionInput& in);

  /// Back to Idle with no history (counters, timers and the event log cleared).
  void reset();

  State state() const { return state_; }
  Phase phase() const { return phase_of(state_); }
  int aborted_landings() const { return aborted_landings_; }
  double state_entry_time_s() const { return t_state_entry_; }
  /// Time of the first Idle -> Get altitude, NaN before it [s].
  double mission_start_time_s() const { return t_mission_start_; }
  const GuardStatus& guards() const { return guards_; }
  const EventLog& events() const { return log_; }
  const MissionParams& params() const { return params_; }
  const LandingProfile& profile() const { return profile_; }

 private:
  struct Target {
    State to;
    Reason reason;
  };
  void evaluate_guards(const MissionInput& in);
  bool evaluate_transition(const MissionInput& in, Target& target);
  Target follow_lost_target(double z_w_uav) const;
  /// Hold timer: true once `cond` held continuously for `hold_s` (since `since`).
  static bool held(bool cond, double t, double hold_s, double& since);

  MissionParams params_;
  LandingProfile profile_;
  State state_ = State::kIdle;
  double t_last_ = detail::kNaN;
  double t_state_entry_ = detail::kNaN;
  double t_mission_start_ = detail::kNaN;
  int aborted_landings_ = 0;
  // Timers: time since which a condition has held continuously (NaN: not holding).
  double stable_since_ = detail::kNaN;
  double not_stable_since_ = detail::kNaN;
  double landing_ok_since_ = detail::kNaN;
  double landing_fail_since_ = detail::kNaN;
  double pad_miss_since_ = detail::kNaN;
  double search_since_ = detail::kNaN;  ///< over the boat in Approach without a visual
  GuardStatus guards_{};
  EventLog log_{};
};

}  // namespace deckland::mission
