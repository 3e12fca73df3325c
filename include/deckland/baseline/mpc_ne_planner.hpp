#pragma once
/// @file
/// The MPC-NE baseline's planner (Gupta et al., RA-L 2023; §5.6 of the paper), with the same
/// driver interface as our planner::TrajectoryGenerator so that a method switch can call
/// either: `update(uav_state, mission_state, deck_prediction) -> output with trajectory and
/// status`, no simulator types.
///
/// MPC-NE only has a landing phase (the comparison of §5.6 starts every method tracking above
/// the boat). States:
///  - Tracking, Tracking stable (FOLLOW): hold tracking_altitude_m above the predicted pad
///    (the current deck height, no heave following), at the pad's x, y; no landing cost.
///  - Descent, Flare (LANDING; MPC-NE has no separate flare): track the pad itself, the CoG
///    reference being the predicted deck height plus the landing-gear height minus
///    touchdown_press_m, with the deck's heave rate as vz reference and the landing cost J_L
///    on. J_L alone decides when the UAV goes down (no landing trigger); the mission state
///    machine decides only that the UAV is landing.
///  - Navigation states (Get altitude, Approach, Climb): MPC-NE has none (it needs the tag
///    in view): kNotPlanning. Idle, Landed, Aborted: kNotPlanning.
/// Heading: no yaw alignment with the deck (as the paper says of MPC-NE): the reference is
/// the UAV's heading when the planner first ran (latched until reset()).
///
/// Initial state of the point-mass model: position and velocity from the UAV state;
/// acceleration from the previous plan at this time (the MPC's own model state, as the MRS
/// MPC tracker does), or, with no recent plan, from the attitude assuming the thrust holds
/// the weight: a_xy = g (R e3)_xy / (R e3)_z, a_z = 0. Heading and heading rate from the yaw
/// and yaw rate.
///
/// Rate: follow_rate_hz in every planning state (our planner's 50 Hz in FOLLOW/LANDING).

#include <array>

#include "deckland/baseline/point_mass_mpc.hpp"
#include "deckland/mission/state.hpp"
#include "deckland/mpc/trajectory.hpp"
#include "deckland/planner/deck_prediction.hpp"
#include "deckland/planner/trajectory_generator.hpp"

namespace deckland::baseline {

struct MpcNePlannerParams {
  PointMassMpcParams mpc{};
  double tracking_altitude_m = 7.0;     ///< FOLLOW height above the deck, as ours (Table 3) [m]
  double follow_rate_hz = 50.0;         ///< planning rate, as ours (§5.3) [Hz]
  double landing_gear_height_m = 0.15;  ///< CoG above the feet (uav::UavParams) [m]
  /// How far below the deck surface the feet reference goes while landing [m]: the same
  /// press as our planner's flare_floor_m, so that touchdown is reached and detected; the
  /// two methods then differ in the method, not in this detail.
  double touchdown_press_m = 0.3;
  /// A plan older than this is not used as the model's acceleration state [s].
  double plan_timeout_s = 0.2;
  /// Landing phase: the UAV's descent relative to the predicted deck is at most this, as a
  /// floor vz_k >= min(0, v_deck,z(k) - max_closing_mps) beside the absolute max_descent_mps
  /// (the floor slows or stops a descent toward a rising deck, never forces a climb) [m/s].
  /// MPC-NE's descent limits are not public; a fair engineer who tunes it for a deck that
  /// heaves at 2 m/s and a 1.5 m/s touchdown criterion bounds the closing speed, not the
  /// absolute one (with only the absolute 1.5 m/s and the reference 0.3 m under a rising deck,
  /// the closing speed reached 3 m/s: 110 impacts in the issue-14 comparison). 1.0 m/s keeps
  /// 0.5 m/s of the criterion for the tracker's error and the prediction's; our method's
  /// flare descends at 0.5 m/s relative. 0 disables the floor.
  double max_closing_mps = 1.0;

  /// @throws std::invalid_argument naming the first invalid field.
  void validate() const;
};

struct MpcNePlanOutput {
  planner::PlanStatus status = planner::PlanStatus::kNotPlanning;
  PointMassStatus mpc_status = PointMassStatus::kInvalidInput;
  mpc::Trajectory trajectory{};  ///< valid for kPlanned and kFallback
  PointMassReference reference{};
  double feet_height_above_deck_m = 0.0;  ///< vertical, above the pad point [m]
  double landing_cost = 0.0;              ///< J_L of the plan
  int qp_iterations = 0;
};

class MpcNePlanner {
 public:
  /// @throws std::invalid_argument for invalid parameters.
  explicit MpcNePlanner(const MpcNePlannerParams& params = {});

  /// Plans if a plan is due; never throws, never allocates.
  const MpcNePlanOutput& update(const planner::UavPlanState& uav, mission::State state,
                                const planner::DeckPrediction& deck);

  bool due(double t_s, mission::State state) const;
  /// True for the states this planner plans in (FOLLOW and LANDING except Landed).
  static bool plans_in(mission::State state);
  void reset();

  const MpcNePlannerParams& params() const { return params_; }
  const MpcNePlanOutput& last() const { return out_; }
  const PointMassMpc& mpc() const { return mpc_; }

 private:
  bool build_reference(const planner::UavPlanState& uav, mission::State state,
                       const planner::DeckPrediction& deck);

  MpcNePlannerParams params_;
  PointMassMpc mpc_;
  MpcNePlanOutput out_{};
  double t_last_plan_s_;
  mission::State last_state_ = mission::State::kIdle;
  bool heading_latched_ = false;
  double heading_ref_ = 0.0;
};

}  // namespace deckland::baseline
