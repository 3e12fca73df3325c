#pragma once
/// @file
/// Parameters of the landing MPC (§4.1 and Table 4 of the paper).
///
/// Input scaling: the QP works with u = w^2 / w_max^2 (so u is in [w_min^2/w_max^2, 1],
/// hover about 0.34), and du_k = u_k - u_{k-1}. R = r_du I weighs du in these units. The
/// paper's R = 0.1 I is on its own input units; the authors' prototype (prochazo/
/// mpc_faa_matlab) also works with normalised rotor inputs (hover 0.35), so r_du = 0.1
/// on the normalised du is the reading used here. In squared rotor speeds it is
/// R = 0.1 / w_max^4 = 7.2e-13 (rad/s)^-4: a du of 10 % of w_max^2 (2.5 N of thrust
/// change on one rotor) costs 1e-3, the same as a 6 mm position error at weight 30.

#include <Eigen/Core>

#include "deckland/math/euler_state.hpp"

namespace deckland::mpc {

/// State bounds of Table 4, enforced softly (penalised slacks, see LandingMpc).
struct StateBounds {
  double max_tilt_rad = 0.7854;           ///< |roll|, |pitch|, Table 4 [rad]
  double max_horizontal_speed_mps = 8.0;  ///< |vx|, |vy|, Table 4 [m/s]
  double max_vertical_speed_mps = 4.0;    ///< |vz|, Table 4 [m/s]
  double max_euler_rate_radps = 2.0;      ///< |roll, pitch, yaw rate|, Table 4 [rad/s]
};

struct MpcParams {
  StateBounds bounds{};
  /// R = r_du I on the scaled du (eq. 18, Table 4: 0.1; see the file comment).
  double r_du = 0.1;
  /// P, the terminal weight on e_N (eq. 18, Table 4: zero).
  math::Vector12 terminal_weight = math::Vector12::Zero();
  /// Slew bound |du_k| per 0.1 s step, in units of w_max^2. Not in the paper: the motors
  /// (time constant 0.03 s) settle well within a step; this keeps one step's change of a
  /// rotor's thrust under 30 % of its maximum (7.5 N). Design choice.
  double du_max = 0.3;
  /// Minimum altitude of the UAV's centre of gravity above the water level wherever
  /// the UAV is not over the pad (DESIGN.md §4-5) [m]. Design choice.
  double min_altitude_m = 1.0;
  double water_level_z_m = 0.0;  ///< z of the water surface in W [m] (DESIGN.md §2: 0)
  /// Exact-penalty weights of the slacks that soften the state bounds: cost
  /// rho_lin s + 1/2 rho_quad s^2 per slack. rho_lin exceeds the bounds' multipliers
  /// seen in practice, so the slack stays 0 whenever the bounds can be met.
  double slack_weight_linear = 1.0e5;
  double slack_weight_quadratic = 1.0e3;
  /// QP iteration caps per solve (issue 15 item 4). Warm-started landing cycles take a
  /// handful; a cold start far from the reference with many active bounds (each flight's
  /// first plan) takes ~500, and the first solves after a phase change up to ~200, at ~7 us
  /// an iteration on the 2-core EPYC of README "Real-time".
  ///
  /// realtime_iterations bounds a solve's time: at that cap the plan falls back (the
  /// previous plan moved by the stages that passed, or hover without one) and the next solve
  /// goes on from the capped working set (landing_mpc.cpp), so a cold start spreads over a
  /// few cycles. The fallback is flown for at most max_capped_in_row planning periods in a
  /// row: the solve after that many capped ones runs to max_iterations. (A cap alone, 80
  /// with no such bound, was measured on 2026-12-22: at campaign-drift-moderate seed 2026 one
  /// run's Approach solves hit it cycle after cycle, flew the fallback for 28 s and ended in
  /// the water.) 200 iterations are ~1.4 ms, inside the 2 ms of the budget; 2 in a row
  /// is 0.2 s of fallback in NAVIGATION (10 Hz) and 0.04 s in FOLLOW and LANDING (50 Hz),
  /// well inside the 2 s the previous plan covers. Both chosen on campaign seed 77 (README).
  int realtime_iterations = 200;
  int max_capped_in_row = 2;
  /// The hard cap: a solve that reaches it is a failed one (fallback).
  int max_iterations = 1000;

  /// @throws std::invalid_argument naming the first invalid field.
  void validate() const;
};

}  // namespace deckland::mpc
