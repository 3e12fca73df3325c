#pragma once
/// @file
/// The MPC-NE baseline (Gupta et al., RA-L 2023; the comparison of §5.6, issue 5) in the
/// closed-loop world: its AprilTag-only deck estimator (baseline::MpcNeDeckEstimator) and its
/// point-mass planner with the landing cost (baseline::MpcNePlanner), driven by the same
/// world, sensors, tracker, SE(3) controller, contact, touchdown metrics and success criteria
/// as our method. world.cpp calls it at four marked hooks (Method::kMpcNe only).
///
/// What MPC-NE's estimator sees: the valid AprilTag detections, in arrival order, after the
/// detector's latency (the world's tag delay queue), and nothing else. No GNSS, no USV IMU
/// over the link (MPC-NE has no link; those messages are drained and dropped), no UVDAR, and
/// no boat history before t = 0: the waves are identified from the tag alone, so the first
/// FFT comes min_fill_s (20 s) after the first detection. The UAV starts in view of the tag
/// (Scenario::start_phase must be StartPhase::kFollow, checked at construction: MPC-NE cannot
/// approach a boat it does not see, §5.6).
///
/// How its progress maps onto the mission state machine (the same MissionStateMachine as our
/// method, so that events, landing_duration_s and aborted_landings mean the same thing):
///  - The state machine runs unchanged with these inputs (adapt_mission_input()):
///    * t_last_link_s = now: MPC-NE needs no link, so "UAV ready" is requested && flying;
///    * t_last_visual_s = the estimator's last_measurement_time() (t_meas of the last
///      accepted detection): every visual guard and timeout (USV visible / followable, the
///      Descent measurement timeout, the Flare "pad lost") runs on MPC-NE's own tag stream;
///    * prediction_feasible = est.identified(): MPC-NE has no landing trigger, the only extra
///      precondition of its descent is that the waves are identified;
///    * pad_position_cov_trace_m2 = 0: MPC-NE has no covariance gate;
///    * the pad pose and velocity (and so the height above the deck, "stable above", "pad
///      close") come from MPC-NE's own prediction (x, y and yaw of the last detection, zero
///      horizontal velocity, heave/roll/pitch from the oscillator-bank filters).
///  - So: Tracking -> Tracking stable when stable above the pad at h_t (held 1 s, as ours);
///    Tracking stable -> Descent when, in addition, the UAV is within landing_radius_m of the
///    pad and the waves are identified (held landing_hold_s). From Descent on the planner
///    runs its landing phase (reference on the deck, landing cost J_L on): J_L alone decides
///    when the UAV goes the last metre. Descent -> Flare at flare_height_m is only a label
///    for the last metre (MPC-NE plans the same in both; it has no flare), kept so that the
///    fallbacks (pad lost, pad missed) and Flare -> Landed on the touchdown detector work as
///    for our method. A LANDING -> Tracking fallback is an aborted landing, as for ours.
///  - States in which our method navigates (Get altitude, Approach, Climb) are reached only
///    transiently at the start (the kFollow start passes them in the first cycles), after
///    the tag was lost for follow_visual_timeout_s, or by the minimum-altitude guard; MPC-NE
///    has no navigation, so there its planner flies its FOLLOW reference (h_t above the last
///    detected pad), which climbs out of the guard and re-acquires the tag.
///
/// Planning: the planner updates at its rate (every 50 Hz planner tick) from the UAV
/// odometry (position and velocity measured, acceleration from its own previous plan, as
/// MpcNePlanner documents) and its trajectory goes to the tracker like ours. No allocation
/// after construction.

#include "deckland/baseline/mpc_ne_deck_estimator.hpp"
#include "deckland/baseline/mpc_ne_planner.hpp"
#include "deckland/control/flight_controller.hpp"
#include "deckland/mission/state_machine.hpp"
#include "deckland/mpc/trajectory.hpp"
#include "deckland/planner/deck_prediction.hpp"
#include "deckland/planner/trajectory_generator.hpp"
#include "deckland/sensing/measurements.hpp"
#include "deckland/sim/scenario.hpp"

namespace deckland::sim {

struct RunCounters;

class MpcNePilot {
 public:
  /// The scenario's MpcNeParams with the shared fields taken from the scenario (see
  /// MpcNeParams).
  static baseline::MpcNePlannerParams planner_params(const Scenario& s);

  /// @throws std::invalid_argument for invalid parameters or a start other than kFollow.
  explicit MpcNePilot(const Scenario& s);

  /// One arrived AprilTag detection. True if the estimator accepted it.
  bool add(const sensing::AprilTagMeasurement& tag);

  /// The deck prediction at t0 + k 0.1 s (out.valid false before the first detection).
  void predict(double t0_s, planner::DeckPrediction& out) const;

  /// Overwrites the inputs MPC-NE defines differently (see the file comment).
  void adapt_mission_input(double t_s, mission::MissionInput& in) const;

  /// The planner state for a mission state: navigation states fly the FOLLOW reference.
  static mission::State planner_state(mission::State s);

  bool due(double t_s, mission::State state) const;

  /// One planning cycle: plans if due and hands a plan to the controller; updates the
  /// counters and, if the tracker accepted it, last_plan. Never throws, never allocates.
  const baseline::MpcNePlanOutput& plan(const planner::UavPlanState& uav, mission::State state,
                                        const planner::DeckPrediction& deck,
                                        control::FlightController& controller,
                                        RunCounters& counters, mpc::Trajectory& last_plan);

  const baseline::MpcNeDeckEstimator& estimator() const { return est_; }
  const baseline::MpcNePlanner& planner() const { return planner_; }
  long tags_used() const { return tags_used_; }
  long tags_rejected() const { return tags_rejected_; }

 private:
  baseline::MpcNeDeckEstimator est_;
  baseline::MpcNePlanner planner_;
  long tags_used_ = 0;
  long tags_rejected_ = 0;
};

}  // namespace deckland::sim
