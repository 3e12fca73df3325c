#pragma once
/// @file
/// (internal to deckland_sim) The module parameters of a scenario's closed-loop run: what
/// World::Impl hands to the flight simulator and the controller, where the scenario's
/// blocks are joined (the UAV's mass into the controller). The on-board stack's are in
/// sim/pilot_setup.hpp.

#include <Eigen/Core>

#include <numbers>

#include "deckland/control/flight_controller.hpp"
#include "deckland/math/euler_state.hpp"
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

/// The start altitude of StartPhase::kFollow: h_t above the still-water pad.
double start_follow_altitude(const Scenario& s);

/// A body's pose, velocity and body rates as ZYX Euler angles and Euler rates.
math::EulerState euler_state_of(const Eigen::Vector3d& p, const Eigen::Matrix3d& R,
                                const Eigen::Vector3d& v, const Eigen::Vector3d& omega_b);

}  // namespace deckland::sim::detail
