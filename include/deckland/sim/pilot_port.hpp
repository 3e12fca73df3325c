#pragma once
/// @file
/// The world's side of the on-board stack (DESIGN.md §1): what sim::World hands to the UAV's
/// computer and reads back. In process this is the scenario's onboard::Pilot itself
/// (LocalPilotPort, made by make_pilot_port); a software-in-the-loop host puts a port here
/// that carries the same calls to an on-board stack in another process (the ROS simulator
/// node sends them as ROS messages to deckland_node and takes its plans back).
///
/// The world calls add() for every measurement when it arrives on the UAV's computer,
/// advance_estimation() at the mission rate during the boat's history, and cycle() at the
/// mission rate from t = 0; it reads the rest for its metrics and its trace only.

#include <memory>

#include "deckland/mission/landing_profile.hpp"
#include "deckland/mission/state.hpp"
#include "deckland/onboard/pilot.hpp"
#include "deckland/planner/deck_prediction.hpp"
#include "deckland/sensing/measurements.hpp"
#include "deckland/sim/scenario.hpp"

namespace deckland::sim {

class PilotPort {
 public:
  virtual ~PilotPort() = default;

  virtual void add(const sensing::UavOdometry& m) = 0;
  virtual void add(const sensing::UsvGnssMeasurement& m) = 0;
  virtual void add(const sensing::UsvImuMeasurement& m) = 0;
  virtual void add(const sensing::AprilTagMeasurement& m) = 0;
  virtual void add(const sensing::UvdarMeasurement& m) = 0;
  virtual void add(const onboard::RangeReturn& m) = 0;
  virtual void add(const onboard::TouchdownSample& s) = 0;
  /// Before t = 0 (the boat's history): the estimate advanced to t, no mission cycle.
  virtual void advance_estimation(double t_s) = 0;
  /// One mission cycle (onboard::Pilot::cycle); the output is valid until the next call.
  virtual const onboard::CycleOutput& cycle(const onboard::CycleInput& in) = 0;

  // --- read back for the metrics and the trace -------------------------------------------
  virtual const mission::LandingProfile& landing_profile() const = 0;
  virtual mission::State state() const = 0;
  virtual mission::Phase phase() const = 0;
  virtual int aborted_landings() const = 0;
  /// The on-board touchdown detector's verdict and its time (NaN before) [s].
  virtual bool touchdown_detected() const = 0;
  virtual double touchdown_time_s() const = 0;
  virtual double t_last_visual_s() const = 0;
  virtual double t_last_link_s() const = 0;
  /// The plan summary of the last cycle.
  virtual const onboard::PlanSummary& last_plan() const = 0;
  /// The newest deck prediction (valid false without one).
  virtual const planner::DeckPrediction& deck_prediction() const = 0;
  virtual onboard::PilotCounters counters() const = 0;
  /// The on-board cycle's and the planner's wall-clock times (empty when the stack runs
  /// elsewhere and keeps its own).
  virtual onboard::CycleTimings timings() const = 0;
};

/// The in-process port: the calls go straight to an onboard::Pilot.
class LocalPilotPort final : public PilotPort {
 public:
  explicit LocalPilotPort(std::unique_ptr<onboard::Pilot> pilot);

  void add(const sensing::UavOdometry& m) override { pilot_->add(m); }
  void add(const sensing::UsvGnssMeasurement& m) override { pilot_->add(m); }
  void add(const sensing::UsvImuMeasurement& m) override { pilot_->add(m); }
  void add(const sensing::AprilTagMeasurement& m) override { pilot_->add(m); }
  void add(const sensing::UvdarMeasurement& m) override { pilot_->add(m); }
  void add(const onboard::RangeReturn& m) override { pilot_->add(m); }
  void add(const onboard::TouchdownSample& s) override { pilot_->add(s); }
  void advance_estimation(double t_s) override { pilot_->advance_estimation(t_s); }
  const onboard::CycleOutput& cycle(const onboard::CycleInput& in) override {
    return pilot_->cycle(in);
  }

  const mission::LandingProfile& landing_profile() const override {
    return pilot_->landing_profile();
  }
  mission::State state() const override { return pilot_->mission().state(); }
  mission::Phase phase() const override { return pilot_->mission().phase(); }
  int aborted_landings() const override { return pilot_->mission().aborted_landings(); }
  bool touchdown_detected() const override { return pilot_->touchdown().touchdown(); }
  double touchdown_time_s() const override { return pilot_->touchdown().detection_time_s(); }
  double t_last_visual_s() const override { return pilot_->t_last_visual_s(); }
  double t_last_link_s() const override { return pilot_->t_last_link_s(); }
  const onboard::PlanSummary& last_plan() const override { return pilot_->last_output().plan; }
  const planner::DeckPrediction& deck_prediction() const override {
    return pilot_->deck_prediction();
  }
  onboard::PilotCounters counters() const override { return pilot_->counters(); }
  onboard::CycleTimings timings() const override { return pilot_->timings(); }

 private:
  std::unique_ptr<onboard::Pilot> pilot_;
};

/// The in-process port of the scenario's method (make_pilot).
/// @throws std::invalid_argument for invalid parameters.
std::unique_ptr<PilotPort> make_pilot_port(const Scenario& s);

}  // namespace deckland::sim
