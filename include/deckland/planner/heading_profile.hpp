#pragma once
/// @file
/// The heading reference of the NAVIGATION and FOLLOW phases: a turn that starts at the UAV's
/// own yaw rate, changes it at no more than a yaw acceleration, turns at no more than a yaw
/// rate and brakes to arrive at the target heading (issue 15 item 4). The turn was a step of
/// the yaw rate, to its bound and back to zero: the hover linearisation's yaw moment comes
/// from the rotors' drag torques alone (c_m = 0.016 m per newton, control/motor_allocation.hpp),
/// so the MPC saturated the rotor inputs over the stages of the step, and a flight's first plan
/// took 346 QP iterations (3 ms) where a feasible turn takes 17.

namespace deckland::planner {

/// The heading [rad] and its rate [rad/s] at one time of a turn.
struct HeadingTurn {
  double yaw = 0.0;
  double rate = 0.0;
};

/// The bounds of a turn.
struct TurnLimits {
  double max_rate_radps = 1.0;    ///< |yaw rate| [rad/s]
  double max_accel_radps2 = 0.5;  ///< |yaw acceleration| [rad/s^2]
};

/// The time-optimal turn under `limits` from heading yaw0 turning at rate0 toward a target
/// heading that turns at target_rate (the deck's yaw rate in FOLLOW, 0 in NAVIGATION) and is
/// `target` at time t: evaluated t >= 0 after the turn's start. In the target's turning frame
/// it brakes first if it turns the wrong way, accelerates, coasts at the rate bound if it gets
/// there and brakes to rest on the target (the short way round), then turns with it; if it
/// cannot stop in time it brakes to rest past it (the next plan turns back). The bounds apply
/// in that frame (a deck turns at a few hundredths of a rad/s). A relative rate beyond the
/// bound counts as at the bound. Non-positive limits are the caller's error
/// (PlannerParams::validate()).
HeadingTurn turn_toward(double yaw0, double rate0, double target, const TurnLimits& limits,
                        double t, double target_rate = 0.0);

}  // namespace deckland::planner
