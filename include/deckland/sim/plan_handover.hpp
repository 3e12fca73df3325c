#pragma once
/// @file
/// The hand-over of one planner cycle to the flight controller, shared by the world's
/// planner (MPC-FAA / MPC-noFAA) and the MPC-NE pilot: the run counters of the cycle and,
/// for a new plan, the trajectory to the tracker.

#include "deckland/control/flight_controller.hpp"
#include "deckland/mpc/trajectory.hpp"
#include "deckland/planner/trajectory_generator.hpp"

namespace deckland::sim {

struct RunCounters;

/// What a planner cycle produced, as the hand-over needs it.
struct PlanCycle {
  planner::PlanStatus status = planner::PlanStatus::kNotPlanning;
  long qp_iterations = 0;
  double max_slack = 0.0;                       ///< largest state-bound slack of the QP
  const mpc::Trajectory* trajectory = nullptr;  ///< the plan (kPlanned, kFallback)
};

/// Counts the cycle in c. For a new plan (kPlanned or kFallback) hands its trajectory to
/// the controller and, if the tracker accepts it, keeps it as last_plan. Returns true for a
/// new plan. Never throws, never allocates.
bool hand_over_plan(const PlanCycle& cycle, control::FlightController& controller, RunCounters& c,
                    mpc::Trajectory& last_plan);

}  // namespace deckland::sim
