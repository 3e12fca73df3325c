#pragma once
/// @file
/// The real-time landing MPC of §4.1 of the paper: delta-u augmented hover model
/// (eq. 19-20), condensed QP (eq. 21-24) with the time-varying Q_t of FAA (eq. 25,
/// Table 4), solved by the dual active-set solver, and the roll-out of the optimal du
/// through the linear model into the trajectory of Fig. 4b.
///
/// Frames. The hover linearisation holds at yaw 0, so every solve works in the
/// yaw-aligned frame Y of the current UAV state (DESIGN.md §3): origin at the UAV's
/// position p0, rotated by its yaw psi0 about z. States and references are mapped by
///   p_y = Rz(psi0)' (p_w - p0),  v_y = Rz(psi0)' v_w,  yaw_y = yaw_w - psi0
/// (roll, pitch and the Euler rates are unchanged, since Rz(-psi0) Rz(psi) Ry Rx =
/// Rz(psi - psi0) Ry Rx). The reference yaw is unwrapped along the horizon starting from
/// wrap(yaw_ref_1 - psi0), so a reference across +-pi is reached the short way. The
/// trajectory is mapped back to W.
///
/// Decision variables (kNv = 85): du_0..du_{N-1} (4 each, scaled rotor inputs, see
/// mpc_params.hpp), then kNumSlack slacks s >= 0 that soften the state bounds, one per
/// group: tilt (|roll|, |pitch|), horizontal speed, vertical speed, Euler rates and
/// minimum altitude. Constraints (stage-major, kRowsPerStage rows for each stage k,
/// which constrain u_k and x_{k+1}):
///   rotor limits   w_min^2/w_max^2 <= u_k = u_prev + sum_{i<=k} du_i <= 1   (hard)
///   state bounds   (x_{k+1,j} - s_g b_j) / b_j <= 1,  (x_{k+1,j} + s_g b_j) / b_j >= -1
///                  for roll, pitch, vx, vy, vz and the three Euler rates (soft;
///                  vx and vy are the components in W, as in the paper, so their rows
///                  are rotated by psi0 every solve)
///   altitude       z_{k+1} + s_alt >= z_water + h_min, only when not over the pad (soft)
/// and the simple bounds |du_k| <= du_max (slew rate, hard), s >= 0. Rows are scaled by
/// their bound. The slacks cost rho_lin s + 1/2 rho_quad s^2 (an exact penalty), so the
/// QP is feasible whenever the hard input constraints are, and these always admit
/// du = 0 (u_prev is clamped into the rotor limits first).
///
/// Cost: CondensedModel's J with Q = weights.at(d), P = MpcParams::terminal_weight and
/// R = r_du I. The reference sample i is the desired state at t + (i+1) dt.
///
/// Each solve warm-starts the solver with the previous working set shifted by one
/// stage. Nothing is allocated in solve(). Failures never throw: the result carries a
/// status and a fallback trajectory (the previous plan shifted by one stage, projected
/// onto the input limits and rolled out from the current state; hold u_prev if there is
/// no previous plan).

#include <Eigen/Core>
#include <array>
#include <memory>
#include <span>

#include "deckland/math/euler_state.hpp"
#include "deckland/mpc/condensed_model.hpp"
#include "deckland/mpc/dual_active_set.hpp"
#include "deckland/mpc/mpc_params.hpp"
#include "deckland/mpc/qp.hpp"
#include "deckland/mpc/trajectory.hpp"
#include "deckland/mpc/weights.hpp"
#include "deckland/uav/dynamics.hpp"
#include "deckland/uav/uav_params.hpp"

namespace deckland::mpc {

inline constexpr int kNumSlack = 5;
inline constexpr int kNv = kNdu + kNumSlack;  ///< 85
/// Per stage: 4 rotor rows, 2 x 8 soft state rows, 1 altitude row.
inline constexpr int kRowsPerStage = uav::kNu + 2 * 8 + 1;  ///< 21
inline constexpr int kNc = kRowsPerStage * kHorizon;        ///< 420

/// Slack groups (index into the slacks, variable kNdu + group).
enum class SlackGroup : int { kTilt = 0, kHorizontalSpeed, kVerticalSpeed, kEulerRate, kAltitude };

using MpcQp = DenseQp<kNv, kNc>;
using MpcQpSolver = QpSolver<kNv, kNc>;
using MpcDualActiveSet = DualActiveSetSolver<kNv, kNc>;

enum class MpcStatus {
  kSolved,        ///< QP solved; trajectory is the optimal plan
  kFallback,      ///< QP failed (see qp_status); trajectory is the fallback plan
  kInvalidInput,  ///< NaN/Inf in the inputs; no trajectory (size 0), u_first holds u_prev
};

std::string_view to_string(MpcStatus status);

struct MpcResult {
  MpcStatus status = MpcStatus::kInvalidInput;
  QpStatus qp_status = QpStatus::kInvalidInput;
  int iterations = 0;
  double objective = 0.0;  ///< 1/2 x'Hx + g'x of the QP (without the constant term)
  double max_slack = 0.0;  ///< largest slack: > 0 means a state bound was softened
  std::array<Eigen::Vector4d, kHorizon> du{};         ///< du_0..du_{N-1}, scaled
  Eigen::Vector4d u_first = Eigen::Vector4d::Zero();  ///< u_0 = u_prev + du_0, scaled
  Trajectory trajectory{};  ///< samples k = 0..N-1 at t + k dt (sample 0 = x0)
};

class LandingMpc {
 public:
  /// @throws std::invalid_argument if a parameter is invalid.
  LandingMpc(const MpcParams& params, const uav::UavParams& uav);
  ~LandingMpc();
  LandingMpc(const LandingMpc&) = delete;
  LandingMpc& operator=(const LandingMpc&) = delete;

  /// One MPC cycle.
  /// @param t_s          time of x0_w [s] (samples are at t_s + k dt)
  /// @param x0_w         current UAV state in W (12 states of math::idx)
  /// @param u_prev       input applied over the last step, scaled u = w^2 / w_max^2
  /// @param reference_w  desired states at t_s + (i+1) dt, i = 0..N-1, in W
  /// @param weights      the phase's weight set (Q_t = weights.at(d_to_deck))
  /// @param d_to_deck    vertical distance of the landing feet above the deck [m]
  /// @param over_pad     true drops the minimum-altitude bound (the UAV is over the pad)
  MpcResult solve(double t_s, const math::Vector12& x0_w, const Eigen::Vector4d& u_prev,
                  const std::array<math::Vector12, kHorizon>& reference_w, const WeightSet& weights,
                  double d_to_deck, bool over_pad);

  /// Forgets the previous plan and working set (e.g. after a phase jump).
  void reset();

  /// The external acceleration on the UAV in W [m/s^2] (control::DisturbanceObserver),
  /// held constant over the horizon: the offset-free MPC's disturbance. It enters the
  /// prediction as an extra input (ZOH, exact for the linear model), so the plan leans into
  /// a wind it knows. The trajectory stays kinematic (a_w includes it: the tracker
  /// interpolates p, v and a as one quintic, and an a_w that is not the derivative of v
  /// makes its acceleration swing at the sample rate); the host's SE(3) subtracts the same
  /// disturbance from its thrust feed-forward (control::Se3Controller::set_disturbance).
  /// Zero (the paper's model) until set; kept until changed. Non-finite values set zero.
  void set_disturbance(const Eigen::Vector3d& accel_w);
  const Eigen::Vector3d& disturbance() const { return disturbance_w_; }

  /// Uses another solver (e.g. the ALGLIB baseline in the benchmark) instead of the
  /// built-in one; nullptr restores the built-in solver. Not owned. No warm start.
  void set_solver(MpcQpSolver* solver) { external_solver_ = solver; }

  /// The QP of the last solve (for benchmarks and tests).
  const MpcQp& last_qp() const;
  const CondensedModel& condensed() const { return *condensed_; }
  const uav::HoverLinearisation& linearisation() const { return lin_; }
  const uav::DiscreteLinearModel& model() const { return discrete_; }
  const MpcParams& params() const { return params_; }
  /// Scaled rotor-input limits and the hover input.
  double u_min() const { return u_min_; }
  double u_max() const { return 1.0; }
  double u_hover() const { return u_hover_; }
  /// w^2 per unit of scaled input, w_max^2 [(rad/s)^2].
  double input_scale() const { return discrete_.input_scale; }

 private:
  struct Workspace;
  void build_constant_rows();
  bool inputs_finite(const math::Vector12& x0_w, const Eigen::Vector4d& u_prev,
                     const std::array<math::Vector12, kHorizon>& reference_w, double d) const;
  void roll_out(double t_s, const Eigen::Vector4d& u_prev, const VectorDu& du, MpcResult& out);
  /// Keeps the solver's working set of the solve at t_s for the next solve's warm start.
  void keep_working_set(double t_s);
  /// The kept working set moved by the whole stages between its solve and t_s.
  std::span<const ActiveConstraint> shifted_working_set(double t_s);
  void fallback(double t_s, const Eigen::Vector4d& u_prev, MpcResult& out);

  MpcParams params_;
  uav::UavParams uav_;
  Eigen::Vector3d disturbance_w_ = Eigen::Vector3d::Zero();
  uav::HoverLinearisation lin_;
  uav::DiscreteLinearModel discrete_;
  std::unique_ptr<CondensedModel> condensed_;
  std::unique_ptr<Workspace> ws_;
  MpcQpSolver* external_solver_ = nullptr;
  double u_min_ = 0.0;
  double u_hover_ = 0.0;
};

}  // namespace deckland::mpc
