#pragma once
/// @file
/// The MPC-NE baseline on board (Gupta et al., RA-L 2023; the comparison of §5.6): its
/// AprilTag-only deck estimator (baseline::MpcNeDeckEstimator) and its point-mass planner
/// with the landing cost (baseline::MpcNePlanner), in the same Pilot as our method: the
/// same state machine, touchdown detector and plan hand-over, so that events,
/// landing_duration_s and aborted_landings mean the same thing for both.
///
/// What MPC-NE's estimator sees: the valid AprilTag detections, in arrival order, and
/// nothing else. No GNSS and no USV IMU (MPC-NE has no link: those packets are kUnused), no
/// UVDAR, no range finder, and no boat history before the mission: the waves are identified
/// from the tag alone, so the first FFT comes min_fill_s (5 s) after the first detection, and
/// the first descent waits for NeIntegrationParams::min_observation_s (60 s) of tag data.
/// The UAV starts in view of the tag (sim::StartPhase::kFollow, which sim::Scenario requires
/// for this method: MPC-NE cannot approach a boat it does not see, §5.6).
///
/// How its progress maps onto the mission state machine:
///  - The state machine runs unchanged with these inputs (complete_mission_input()):
///    * t_last_link_s = now: MPC-NE needs no link, so "UAV ready" is requested && flying;
///    * t_last_visual_s = the estimator's last_measurement_time() (t_meas of the last
///      accepted detection) plus NeIntegrationParams::tag_loss_bridge_s, at most now: every
///      visual guard and timeout (USV visible / followable, the Descent measurement timeout,
///      the Flare "pad lost") runs on MPC-NE's own tag stream and its prediction through loss;
///    * prediction_feasible = est.identified() and the wave buffer spans min_observation_s:
///      MPC-NE has no landing trigger, the only extra precondition of its descent is that the
///      waves are identified;
///    * pad_position_cov_trace_m2 = 0: MPC-NE has no covariance gate;
///    * the pad pose and velocity (and so the height above the deck, "stable above", "pad
///      close") come from MPC-NE's own prediction.
///  - So: Tracking -> Tracking stable when stable above the pad at h_t (held 1 s, as ours);
///    Tracking stable -> Descent when, in addition, the UAV is within landing_radius_m of the
///    pad and the waves are identified (held landing_hold_s). From Descent on the planner
///    runs its landing phase (reference on the deck, landing cost J_L on): J_L alone decides
///    when the UAV goes the last metre. Descent -> Flare at the flare height is only a label
///    for the last metre (MPC-NE plans the same in both; it has no flare), kept so that the
///    fallbacks (pad lost, pad missed) and Flare -> Landed on the touchdown detector work as
///    for our method. Its flare height is kFlareHeight_m. A LANDING -> Tracking fallback is an
///    aborted landing, as for ours.
///  - States in which our method navigates (Get altitude, Approach, Climb) are reached only
///    transiently at the start, after the tag was lost for follow_visual_timeout_s, or by the
///    minimum-altitude guard; MPC-NE has no navigation, so there its planner flies its
///    FOLLOW reference (h_t above the last detected pad), which climbs out of the guard and
///    re-acquires the tag.
///
/// Planning: the planner updates at its rate (every 50 Hz planner tick) from the UAV
/// odometry (position and velocity measured, acceleration from its own previous plan, as
/// MpcNePlanner documents). No allocation after construction.

#include "deckland/baseline/mpc_ne_deck_estimator.hpp"
#include "deckland/baseline/mpc_ne_planner.hpp"
#include "deckland/onboard/pilot.hpp"

namespace deckland::onboard {

/// How MPC-NE is flown inside our mission state machine: choices the authors' code does not
/// make (it has no state machine), each tuned outside the comparison (issue 14; the tuning
/// setup and its numbers are in the README's comparison section).
struct NeIntegrationParams {
  /// The descent may start only once the wave buffer spans this much tag data [s]. The
  /// original's FFT runs from the first 5 s, but its bins move while the 100 s buffer fills,
  /// and its forecast is poor then (deck_estimator_test.cpp); when its authors' landings
  /// started is not public. 60 s: chosen on scenarios/tuning/mpc-ne-tuning.yaml (A = 0.45 m,
  /// T = 5.5 s, campaign seed 777, 30 runs per group; the README gives the table): with the
  /// 3 s bridge, 5 / 30 / 60 / 80 / 100 s gave 20 / 30 / 47 / 17 / 23 % success.
  double min_observation_s = 60.0;
  /// The prediction stands in for the tag for this long after the last detection [s]: the
  /// original's predictors extrapolate through any loss of the tag, and below about 1.3 m the
  /// 1 m tag leaves the camera's view, so MPC-NE lands blind. Our state machine's visual
  /// timeouts count from the end of this bridge. 3 s: chosen on the same tuning campaign
  /// (0 / 3 / 10 s: 13 / 47 / 17 % success at 60 s of observation; without a bridge most
  /// descents end in the blind zone on the 1 s measurement timeout, with 10 s the blind
  /// extrapolation of the boat's wave-driven velocity puts the feet beside the pad).
  double tag_loss_bridge_s = 3.0;

  /// @throws std::invalid_argument naming the first invalid field.
  void validate() const;
};

struct NePilotParams {
  /// The shared parameters; MPC-NE takes its FOLLOW height, planning rate, gear height and
  /// touchdown press from them (mission h_t, planner follow_rate_hz, planner
  /// landing_gear_height_m, planner flare_floor_m), so the two methods differ in the method
  /// only.
  PilotParams pilot{};
  baseline::MpcNeDeckParams deck{};
  baseline::MpcNePlannerParams planner{};
  NeIntegrationParams integration{};
};

class NePilot final : public Pilot {
 public:
  /// MPC-NE's flare height [m]: the 1 m of the state machine's original default. MPC-NE
  /// sees only the tag, which leaves the camera below ~1.3 m; a lower flare would let
  /// Descent's 1 s measurement timeout end its landings before the flare.
  static constexpr double kFlareHeight_m = 1.0;

  /// MPC-NE's planner parameters with the shared fields taken from p.pilot.
  static baseline::MpcNePlannerParams planner_params(const NePilotParams& p);
  /// The shared parameters as MPC-NE flies them (its 1 m flare, see the file comment).
  static PilotParams adapted(const PilotParams& p);

  /// @throws std::invalid_argument for invalid parameters.
  explicit NePilot(const NePilotParams& params);

  /// The planner state for a mission state: navigation states fly the FOLLOW reference.
  static mission::State planner_state(mission::State s);

  const baseline::MpcNeDeckEstimator& estimator() const { return est_; }
  const baseline::MpcNePlanner& planner() const { return planner_; }
  long tags_used() const { return tags_used_; }
  long tags_rejected() const { return tags_rejected_; }

 private:
  AddStatus on_add(const sensing::UsvGnssMeasurement& m) override;
  AddStatus on_add(const sensing::UsvImuMeasurement& m) override;
  AddStatus on_add(const sensing::AprilTagMeasurement& m) override;
  AddStatus on_add(const sensing::UvdarMeasurement& m) override;
  void on_feed(double t_s) override;
  void on_predict(double t_s, planner::DeckPrediction& out) override;
  void complete_mission_input(double t_s, mission::MissionInput& in) const override;
  PlanStep on_plan(const planner::UavPlanState& x, mission::State state) override;
  PlanSummary plan_summary() const override;
  void add_estimator_counters(PilotCounters& c) const override;

  NeIntegrationParams integration_;
  baseline::MpcNeDeckEstimator est_;
  baseline::MpcNePlanner planner_;
  long tags_used_ = 0;
  long tags_rejected_ = 0;
};

}  // namespace deckland::onboard
