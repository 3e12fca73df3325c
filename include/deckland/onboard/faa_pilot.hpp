#pragma once
/// @file
/// MPC-FAA on board (the paper's method, §4; and its no-FAA ablation of Fig. 8 with
/// PlannerParams::faa = false): the USV estimator (eq. 1-3) fed with the link's GNSS and
/// IMU, the AprilTag and UVDAR detections and the range finder's deck returns; its
/// predictor over the MPC horizon; and the MPC trajectory generator (§4.3), each solve
/// starting where PlanInit says.

#include "deckland/estimation/usv_estimator.hpp"
#include "deckland/estimation/usv_predictor.hpp"
#include "deckland/onboard/identification_worker.hpp"
#include "deckland/onboard/pilot.hpp"
#include "deckland/planner/touchdown_timing.hpp"
#include "deckland/planner/trajectory_generator.hpp"

namespace deckland::onboard {

struct FaaPilotParams {
  PilotParams pilot{};
  estimation::UsvEstimatorParams estimator{};
  /// Feed the range finder's deck returns to the USV estimator (sensing::
  /// DeckRangeMeasurement): below ~1.3 m the 1 m tag leaves the camera, and the last metre
  /// is otherwise flown on prediction.
  bool use_range_finder = true;
  /// The wave identification off the cycle, on a worker thread (identification_worker.hpp;
  /// the estimator's identify_inline is then ignored). Off: inline in advance_to().
  bool identification_on_worker = true;
  IdentificationWorkerParams identification{};
  /// Touchdown timing (planner/touchdown_timing.hpp): in Descent, hold the guide until the
  /// predicted deck is quiet at its touchdown. Off by default (the paper's descent).
  planner::TouchdownTimingParams touchdown_timing{};
};

class FaaPilot final : public Pilot {
 public:
  /// @throws std::invalid_argument for invalid parameters.
  explicit FaaPilot(const FaaPilotParams& params);

  const estimation::UsvEstimator& estimator() const { return est_; }
  const planner::TrajectoryGenerator& planner() const { return planner_; }
  const planner::TouchdownTimer& touchdown_timer() const { return timer_; }
  /// Cycles the touchdown timing held the Descent's guide, summed over the flight.
  long timing_hold_cycles() const { return timing_hold_cycles_; }
  /// The identification's worker (nullptr when it runs inline).
  const IdentificationWorker* identification_worker() const { return worker_.get(); }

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

  AddStatus counted(estimation::AddResult r);
  template <class M>
  AddStatus add_visual(const M& m, long& valid_count);
  /// The range finder's return as a deck-height measurement, placed in W with the
  /// odometry, when the beam's hit point falls on the predicted pad (shrunk by 0.2 m:
  /// elsewhere it may be the hull's edge or the water).
  void feed_deck_range();
  /// The MPC's initial state (PlanInit): x holds the odometry on entry.
  void plan_initial_state(double t_s, math::EulerState& x);
  /// Touchdown timing: the Descent's hold for this cycle, from the odometry state x.
  void time_touchdown(double t_s, const math::EulerState& x, mission::State state);

  estimation::UsvEstimator est_;
  estimation::UsvPredictor predictor_;
  estimation::PadPrediction pad_pred_{};
  planner::TrajectoryGenerator planner_;
  std::unique_ptr<IdentificationWorker> worker_;
  planner::TouchdownTimer timer_;
  /// The deck's predicted motion the timing reads (12 s at 0.1 s: T_go from h_t plus the wait).
  std::array<math::EulerState, 120> timing_motion_{};
  long timing_hold_cycles_ = 0;
  bool use_range_finder_;
  double t_last_range_fed_ = -std::numeric_limits<double>::infinity();
};

}  // namespace deckland::onboard
