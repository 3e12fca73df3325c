#pragma once
/// @file
/// (internal to deckland_sim) The module parameters of a scenario's closed-loop run: what
/// World::Impl hands to the flight simulator, the controller, the touchdown detector, the
/// planner and the state machine, where the scenario's blocks are joined (the UAV's mass
/// into the controller and the detector, the pad's size into the planner, the method's
/// switch).

#include <Eigen/Core>

#include <numbers>

#include "deckland/control/flight_controller.hpp"
#include "deckland/math/euler_state.hpp"
#include "deckland/mission/mission_params.hpp"
#include "deckland/mission/touchdown_detector.hpp"
#include "deckland/planner/trajectory_generator.hpp"
#include "deckland/sim/scenario.hpp"
#include "deckland/sim/uav_flight_sim.hpp"

namespace deckland::sim::detail {

inline constexpr double kRadToDeg = 180.0 / std::numbers::pi;

/// Ticks of dt_s per period of rate_hz (at least 1).
int steps_per(double rate_hz, double dt_s);

/// The flight simulator with the scenario's UAV.
FlightSimParams flight_params(const Scenario& s);

/// The controller, with the UAV's mass, thrust range, inertia and allocation when
/// Scenario::controller_from_uav.
control::FlightControllerParams controller_params(const Scenario& s);

/// The touchdown detector with the UAV's mass and motor lag, and the range finder's
/// reading when standing on the deck.
mission::TouchdownParams touchdown_params(const Scenario& s);

/// The start altitude of StartPhase::kFollow: h_t above the still-water pad.
double start_follow_altitude(const Scenario& s);

/// The planner: the pad's size, the gear height, the mission's flare height, and FAA on
/// or off by the method (the single switch point of the method).
planner::PlannerParams planner_params(const Scenario& s);

/// The state machine: MPC-NE keeps MissionParams' 1 m flare; kFollow passes Get altitude
/// and Approach at once.
mission::MissionParams mission_params(const Scenario& s);

/// A body's pose, velocity and body rates as ZYX Euler angles and Euler rates.
math::EulerState euler_state_of(const Eigen::Vector3d& p, const Eigen::Matrix3d& R,
                                const Eigen::Vector3d& v, const Eigen::Vector3d& omega_b);

}  // namespace deckland::sim::detail
