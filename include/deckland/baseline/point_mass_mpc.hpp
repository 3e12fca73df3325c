#pragma once
/// @file
/// The MPC of the MPC-NE baseline (Gupta et al., "Landing a UAV in harsh winds and turbulent
/// open waters", IEEE RA-L 2023), as described publicly and in issue 5: the UAV as a point
/// mass with heading, its jerk and heading acceleration as inputs, a cost on the state error
/// and the input increments, and the landing cost
///   J_L = alpha_L sum_k f(z~_k) (roll_k^2 + pitch_k^2),
/// with roll_k, pitch_k the deck's predicted tilt and f a sigmoid of the height z~ of the
/// UAV's feet above the predicted deck, so that being low while the deck is tilted costs and
/// the UAV waits for a quiescent deck (there is no separate landing trigger).
///
/// Model (per axis a in {x, y, z}, exact discretisation at dt = 0.1 s, zero-order hold on the
/// jerk j):
///   [p; v; acc]_{k+1} = [1 dt dt^2/2; 0 1 dt; 0 0 1] [p; v; acc]_k + [dt^3/6; dt^2/2; dt] j_k
/// and for the heading psi with the heading acceleration u_psi:
///   [psi; psi']_{k+1} = [1 dt; 0 1] [psi; psi']_k + [dt^2/2; dt] u_psi,k.
/// The full state is [x, x', x'', y, y', y'', z, z', z'', psi, psi'] (11), the input
/// [j_x, j_y, j_z, u_psi] (4). Horizon N = 20 steps (2 s), the same as our MPC: the public
/// description of MPC-NE that we could read does not state its horizon.
///
/// Cost, with e_k = x_k - r_k the state error at k = 1..N and du_k = u_k - u_{k-1} (u_{-1} the
/// input applied before t):
///   J = sum_k e_k' Q e_k + sum_k du_k' R du_k + J_L + slack penalties.
/// Q = diag per axis (position, velocity, acceleration) and heading (angle, rate), R diag.
///
/// Constraints: per-axis boxes on velocity and acceleration (soft, one slack per axis and
/// quantity, exact penalty rho_lin s + 1/2 rho_quad s^2 on rows scaled by their bound) and on
/// the jerk and heading acceleration (hard simple bounds), a box on the heading rate (soft).
/// With |a_x|, |a_y| <= a_xy and a_z >= -a_down the thrust tilt is at most
/// atan(sqrt(2) a_xy / (g - a_down)) (37.7 deg for the defaults, under our 45 deg). As the
/// boxes do not couple the axes and J_L involves z alone, the QP separates exactly into four
/// small QPs (x, y, z, heading), each solved by our DualActiveSetSolver (as the MRS MPC
/// tracker, on which MPC-NE builds, solves one QP per axis).
///
/// How J_L enters the QP. For the given deck prediction, c_k = alpha_L (roll_k^2 + pitch_k^2)
/// is a known non-negative number per step, so J_L = sum_k c_k f(z~_k) is a function of the
/// heights z_k alone, but f is not convex. We solve the published nonlinear cost the way a
/// code-generated NMPC (ACADO/acados real-time iteration with a least-squares cost) does:
/// J_L is a sum of squared residuals rho_k = sqrt(c_k f(z~_k)), linearised each solve about
/// the previous plan's heights zbar_k (Gauss-Newton):
///   rho_k(z) ~ rho_k(zbar) + rho_k'(zbar) (z - zbar),
///   rho_k' = -sqrt(c_k) kappa (1 - f) sqrt(f) / 2,  f = 1 / (1 + exp(kappa (z~ - z_c))).
/// The squared model is exactly a time-varying weight on z-tracking toward a target above
/// the plan:
///   w_k (z_k - t_k)^2,   w_k = c_k kappa^2 f (1 - f)^2 / 4,   t_k = zbar_k + 2 / (kappa (1 - f)),
/// whose gradient at zbar equals the true gradient of c_k f (it is exact to first order) and
/// whose curvature is the Gauss-Newton one (>= 0, so the QP stays convex). w_k is large only
/// where the deck is predicted tilted AND the plan is near the deck, which is the published
/// intent. Repeating the linearisation every planning cycle (or sqp_iterations times per
/// cycle) converges to a stationary point of the published cost.
///
/// Nothing allocates in solve(); failures never throw (status + fallback plan).

#include <Eigen/Core>
#include <array>

#include "deckland/mpc/dual_active_set.hpp"
#include "deckland/mpc/qp.hpp"
#include "deckland/mpc/trajectory.hpp"

namespace deckland::baseline {

inline constexpr int kPmHorizon = mpc::kHorizon;     ///< N = 20
inline constexpr double kPmStepS = mpc::kStepS;      ///< 0.1 s
inline constexpr int kAxisVars = kPmHorizon + 2;     ///< jerks + velocity and acceleration slacks
inline constexpr int kAxisRows = 4 * kPmHorizon;     ///< velocity lo/hi, acceleration lo/hi
inline constexpr int kHeadingVars = kPmHorizon + 1;  ///< heading accelerations + rate slack
inline constexpr int kHeadingRows = 2 * kPmHorizon;  ///< heading rate lo/hi
inline constexpr double kGravity = 9.81;             ///< [m/s^2]

using AxisQp = mpc::DenseQp<kAxisVars, kAxisRows>;
using HeadingQp = mpc::DenseQp<kHeadingVars, kHeadingRows>;

/// Diagonal of Q for one translational axis and the R weight of its jerk increments.
struct AxisWeights {
  double position = 0.0;        ///< [1/m^2]
  double velocity = 0.0;        ///< [s^2/m^2]
  double acceleration = 0.0;    ///< [s^4/m^2]
  double jerk_increment = 0.0;  ///< R on du = j_k - j_{k-1} [s^6/m^2]
};

struct PointMassMpcParams {
  /// Weights: design choices (MPC-NE's values are not public). Position tracking dominates,
  /// velocity error is weighed so that the plan matches the deck's heave rate, and the jerk
  /// increments are weighed so that a 1 m step settles (2 %) in about 2 s without overshoot
  /// (measured: 2.0 s, 0 %; tested in point_mass_mpc_test.cpp: < 4 s, < 5 %).
  AxisWeights horizontal{10.0, 2.0, 0.1, 0.02};
  AxisWeights vertical{10.0, 2.0, 0.1, 0.02};
  double heading_weight = 10.0;                 ///< [1/rad^2]
  double heading_rate_weight = 1.0;             ///< [s^2/rad^2]
  double heading_accel_increment_weight = 0.1;  ///< [s^4/rad^2]

  /// Bounds: design choices, kept as wide as our MPC's (DESIGN.md §4: 8 m/s horizontally)
  /// where the point-mass model allows it.
  double max_speed_xy_mps = 8.0;          ///< |vx|, |vy| [m/s], as ours
  double max_climb_mps = 2.0;             ///< vz <= [m/s]
  double max_descent_mps = 1.5;           ///< vz >= -max_descent [m/s]
  double max_accel_xy_mps2 = 4.0;         ///< |ax|, |ay| [m/s^2]
  double max_accel_up_mps2 = 4.0;         ///< az <= (thrust 1.41 g, T/W of the T650 is 2.9)
  double max_accel_down_mps2 = 2.5;       ///< az >= -max (keeps 0.75 g of thrust)
  double max_jerk_xy_mps3 = 20.0;         ///< |jx|, |jy| [m/s^3]
  double max_jerk_z_mps3 = 20.0;          ///< |jz| [m/s^3]
  double max_heading_rate_radps = 1.0;    ///< [rad/s]
  double max_heading_accel_radps2 = 2.0;  ///< [rad/s^2]

  /// Landing cost J_L (see the file comment). Design choices (MPC-NE's values are not public):
  /// f is 1/2 at z_c = 0.6 m of feet height, 0.99 at the deck and 0.008 at 1.2 m: a barrier
  /// 0.25 m wide (1/kappa) that is off in FOLLOW and during most of the descent. alpha_L sets
  /// the tilt above which the UAV waits: at the sigmoid centre the landing term's pull
  /// kappa c / 4 equals the z-tracking pull 2 Q_z (z_c + press) at
  /// sqrt(roll^2 + pitch^2) = sqrt(8 Q_z (z_c + press) / (kappa alpha_L)) = 3.1 deg (Q_z = 10,
  /// 0.3 m press). The combination was chosen on synthetic rolling decks
  /// (mpc_ne_planner_test.cpp) so that the UAV both waits (constant 3.5 deg and 8 deg) and
  /// lands in zero-crossing windows as short as 0.3 s; a softer sigmoid (kappa <= 5) kept the
  /// UAV hovering through such windows, a weaker alpha_L let it land at 3.5 deg.
  double alpha_landing = 3000.0;
  double sigmoid_center_m = 0.6;         ///< z_c [m]
  double sigmoid_steepness_per_m = 8.0;  ///< kappa [1/m]
  /// Gauss-Newton iterations of the z-axis QP per solve (1 = real-time iteration).
  int sqp_iterations = 1;

  /// Exact penalty of the state-bound slacks (rows scaled by their bound, so s = 1 is a 100 %
  /// violation). rho_lin must exceed the bound's multiplier for the bound to hold whenever it
  /// can: 1e5 covers the landing phase's errors (metres; tested with 15 m / 7 m steps).
  double slack_linear = 1.0e5;
  double slack_quadratic = 1.0e6;   ///< rho_quad
  mpc::DualActiveSetSettings qp{};  ///< solver settings (iteration cap 1000)

  /// @throws std::invalid_argument naming the first invalid field.
  void validate() const;
};

/// Point-mass state: the 11 states of the file comment.
struct PointMassState {
  Eigen::Vector3d p_w = Eigen::Vector3d::Zero();  ///< [m]
  Eigen::Vector3d v_w = Eigen::Vector3d::Zero();  ///< [m/s]
  Eigen::Vector3d a_w = Eigen::Vector3d::Zero();  ///< [m/s^2]
  double heading = 0.0;                           ///< [rad]
  double heading_rate = 0.0;                      ///< [rad/s]
  bool finite() const;
};

/// Desired states at t + (k+1) dt, k = 0..N-1, and the landing-cost data.
struct PointMassReference {
  PointMassReference();  ///< everything zero, no landing cost
  std::array<Eigen::Vector3d, kPmHorizon> p_w{};
  std::array<Eigen::Vector3d, kPmHorizon> v_w{};
  std::array<Eigen::Vector3d, kPmHorizon> a_w{};
  std::array<double, kPmHorizon> heading{};
  std::array<double, kPmHorizon> heading_rate{};
  bool landing_cost = false;  ///< J_L on (the landing phase)
  /// CoG height at which the feet touch the predicted deck (deck z + landing-gear height):
  /// z~_k = z_k - touchdown_z_k [m].
  std::array<double, kPmHorizon> touchdown_z{};
  /// Predicted deck roll^2 + pitch^2 [rad^2].
  std::array<double, kPmHorizon> tilt_sq{};
  /// A floor on vz_k besides -max_descent_mps (the deck-relative closing limit of the landing
  /// phase, MpcNePlannerParams::max_closing_mps); kNoVzFloor: none [m/s].
  std::array<double, kPmHorizon> vz_floor{};
};
inline constexpr double kNoVzFloor = -1.0e9;

enum class PointMassStatus {
  kSolved,        ///< all four QPs solved
  kFallback,      ///< a QP failed (see qp_status); that axis follows the previous plan
  kInvalidInput,  ///< NaN/Inf in the state or the reference; no trajectory
};

struct PointMassResult {
  PointMassStatus status = PointMassStatus::kInvalidInput;
  std::array<mpc::QpStatus, 4> qp_status{};             ///< x, y, z, heading
  int iterations = 0;                                   ///< QP iterations, summed
  double max_slack = 0.0;                               ///< > 0: a soft bound was used
  std::array<Eigen::Vector4d, kPmHorizon> input{};      ///< [jx, jy, jz, u_psi]_k
  std::array<PointMassState, kPmHorizon + 1> states{};  ///< x_0..x_N
  std::array<double, kPmHorizon> landing_weight{};      ///< w_k of the last GN model
  std::array<double, kPmHorizon> landing_sigmoid{};     ///< f(z~_k) of the plan
  double landing_cost = 0.0;                            ///< J_L of the plan
  mpc::Trajectory trajectory{};  ///< samples k = 0..N-1 at t + k dt (sample 0 = x_0)
};

class PointMassMpc {
 public:
  /// @throws std::invalid_argument for invalid parameters.
  explicit PointMassMpc(const PointMassMpcParams& params = {});

  /// One MPC cycle from x0 at time t_s. Never throws, never allocates.
  const PointMassResult& solve(double t_s, const PointMassState& x0, const PointMassReference& ref);

  /// The previous plan's state at time t_s (piecewise-constant input between samples),
  /// clamped to the plan. False if there is no plan.
  bool plan_state_at(double t_s, PointMassState& x, Eigen::Vector4d& input) const;

  /// Forgets the previous plan (input history, GN linearisation point, warm starts).
  void reset();

  const PointMassMpcParams& params() const { return params_; }
  const PointMassResult& last() const { return out_; }
  bool has_plan() const { return have_plan_; }
  /// The QPs of the last solve (tests, diagnostics). Axis 0..2 = x, y, z.
  const AxisQp& axis_qp(int axis) const { return axis_qp_[static_cast<std::size_t>(axis)]; }
  const HeadingQp& heading_qp() const { return heading_qp_; }

  /// Exact ZOH matrices of one axis and of the heading over dt.
  static void axis_model(double dt, Eigen::Matrix3d& A, Eigen::Vector3d& B);
  static void heading_model(double dt, Eigen::Matrix2d& A, Eigen::Vector2d& B);
  /// f(z~) of the landing cost.
  double sigmoid(double z_tilde) const;

 private:
  using AxisSolver = mpc::DualActiveSetSolver<kAxisVars, kAxisRows>;
  using HeadingSolver = mpc::DualActiveSetSolver<kHeadingVars, kHeadingRows>;
  using VecN = Eigen::Matrix<double, kPmHorizon, 1>;
  using MatN = Eigen::Matrix<double, kPmHorizon, kPmHorizon>;

  struct AxisCondensed {
    Eigen::Matrix<double, 3 * kPmHorizon, 3> Phi;              ///< x_k = Phi_k x0 + Gam_k u
    Eigen::Matrix<double, 3 * kPmHorizon, kPmHorizon> Gam;     ///< rows 3k..3k+2: state k+1
    MatN H_base;                                               ///< 2 (Gam'Q Gam + r D'D)
    Eigen::Matrix<double, kPmHorizon, 3 * kPmHorizon> GamTQ2;  ///< 2 Gam' Q
  };

  void build_axis(const AxisWeights& w, AxisCondensed& c) const;
  void build_heading();
  void build_rows();
  /// Assembles and solves axis a (0..2). With `landing`, adds the Gauss-Newton model
  /// w_k (z_k - zbar_k)^2 + grad_k (z_k - zbar_k) of J_L (lin_w_, lin_grad_, zbar_).
  bool solve_axis(int a, const Eigen::Vector3d& x0, double u_prev, bool landing);
  bool solve_heading(double psi0, double rate0, double u_prev);
  /// Linearises J_L about zbar_ into lin_w_, lin_grad_; returns J_L(zbar_).
  double linearise_landing(const PointMassReference& ref);
  void fallback_axis(int a, double t_s);
  void roll_out(double t_s, const PointMassState& x0);
  void make_trajectory(double t_s);

  PointMassMpcParams params_;
  Eigen::Matrix3d A_;
  Eigen::Vector3d B_;
  Eigen::Matrix2d Ah_;
  Eigen::Vector2d Bh_;
  AxisCondensed horizontal_, vertical_;
  Eigen::Matrix<double, 2 * kPmHorizon, 2> PhiH_;
  Eigen::Matrix<double, 2 * kPmHorizon, kPmHorizon> GamH_;
  MatN HH_base_;
  Eigen::Matrix<double, kPmHorizon, 2 * kPmHorizon> GamHTQ2_;

  std::array<AxisQp, 3> axis_qp_{};
  HeadingQp heading_qp_{};
  std::array<AxisSolver, 3> axis_solver_;
  HeadingSolver heading_solver_;
  std::array<Eigen::Matrix<double, kAxisVars, 1>, 3> axis_x_{};
  Eigen::Matrix<double, kHeadingVars, 1> heading_x_ =
      Eigen::Matrix<double, kHeadingVars, 1>::Zero();
  // Per-solve workspaces: stacked references (p, v, a interleaved per step), the GN model.
  std::array<Eigen::Matrix<double, 3 * kPmHorizon, 1>, 3> ref_axis_{};
  Eigen::Matrix<double, kPmHorizon, 1> vz_floor_ = Eigen::Matrix<double, kPmHorizon, 1>::Zero();
  Eigen::Matrix<double, 2 * kPmHorizon, 1> ref_heading_ =
      Eigen::Matrix<double, 2 * kPmHorizon, 1>::Zero();
  VecN zbar_ = VecN::Zero(), lin_w_ = VecN::Zero(), lin_grad_ = VecN::Zero();

  PointMassResult out_{};
  // Previous plan.
  bool have_plan_ = false;
  double t_plan_s_ = 0.0;
  std::array<Eigen::Vector4d, kPmHorizon> plan_input_{};
  std::array<PointMassState, kPmHorizon + 1> plan_states_{};
};

}  // namespace deckland::baseline
