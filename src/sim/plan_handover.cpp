#include "deckland/sim/plan_handover.hpp"

#include <algorithm>

#include "deckland/sim/world.hpp"

namespace deckland::sim {

bool hand_over_plan(const PlanCycle& cycle, control::FlightController& controller, RunCounters& c,
                    mpc::Trajectory& last_plan) {
  switch (cycle.status) {
    case planner::PlanStatus::kPlanned:
    case planner::PlanStatus::kFallback:
      break;
    case planner::PlanStatus::kNoPrediction:
      ++c.plan_no_prediction;
      return false;
    case planner::PlanStatus::kInvalidInput:
      ++c.plan_invalid_input;
      return false;
    case planner::PlanStatus::kNotDue:
    case planner::PlanStatus::kNotPlanning:
      return false;
  }
  ++c.plans;
  if (cycle.status == planner::PlanStatus::kFallback) ++c.plan_fallbacks;
  c.max_qp_iterations = std::max(c.max_qp_iterations, cycle.qp_iterations);
  if (cycle.max_slack > 1e-6) ++c.softened_plans;
  if (controller.set_trajectory(*cycle.trajectory) != control::TrajectoryAccept::kAccepted) {
    ++c.trajectories_rejected;
  } else {
    last_plan = *cycle.trajectory;
  }
  return true;
}

}  // namespace deckland::sim
