#pragma once
/// @file
/// The paper's boat (§5.1) as a 6-DOF rigid body floating on the Gerstner wave field
/// (eq. 27-28), in Fossen's form with the water current (Fossen 2011, §10.3):
///
///   M_RB nu_dot + C_RB(nu) nu + M_A nu_r_dot + C_A(nu_r) nu_r + D(nu_rw) nu_rw
///       = tau_buoyancy + tau_gravity + tau_thrusters
///
/// - nu = [v_b; omega_b] (body frame B, FLU at the CoG, DESIGN.md §2), nu_r = nu - [R^T v_c; 0]
///   relative to the current v_c, nu_rw relative to current + mean wave particle velocity.
/// - M_RB = diag(m, m, m, Ixx, Iyy, Izz); C_RB(nu) nu = [m omega x v; omega x (I omega)].
/// - M_A = diag(added_mass); C_A(nu_r) nu_r = [omega x (A1 v_r); omega x (A2 omega) + v_r x (A1
/// v_r)]
///   (Fossen's skew-symmetric added-mass Coriolis-centripetal matrix, incl. the Munk moment).
/// - D: linear + quadratic per DOF, -(d_l + d_q |nu_rw,i|) nu_rw,i (VRX's form).
/// - Buoyancy: at each of the N sample points on each pontoon axis, rho g l_i A(h_i), with
///   h_i = zeta(x_i, y_i, t) - z_axis,i + R the local immersion of the section (hydrostatics.hpp)
///   and l_i = L / N, along +z_W or the local surface normal (UsvParams::buoyancy_direction),
///   applied at the point: this gives the heave force and the roll and pitch moments.
/// - Gravity m g at the CoG. Thrusters: F_j along +x_B at their positions, first-order lag.
/// The rotational kinematics use the unit quaternion q_w_b (q_dot = q (x) [0, omega_b] / 2),
/// re-normalised after every step. Fixed-step RK4; a step allocates nothing.
///
/// Wave sampling: per step the field is queried once per point at t + h/2 and t + h (the
/// t + h samples are reused as the next step's t samples), at the points' positions
/// predicted from the start-of-step velocity; each RK4 stage corrects the elevation to the
/// stage's actual point position with the sampled gradient (error O(|dp|^2 k^2 A), below
/// 1e-6 m at 100 Hz).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

#include "deckland/math/euler_state.hpp"
#include "deckland/sea/wave_field.hpp"
#include "deckland/usv/usv_params.hpp"

namespace deckland::usv {

/// Rigid-body state of the boat.
struct UsvState {
  Eigen::Vector3d p_w = Eigen::Vector3d::Zero();              ///< CoG in W [m]
  Eigen::Quaterniond q_w_b = Eigen::Quaterniond::Identity();  ///< attitude, B -> W
  Eigen::Vector3d v_b = Eigen::Vector3d::Zero();              ///< CoG velocity in B [m/s]
  Eigen::Vector3d omega_b = Eigen::Vector3d::Zero();          ///< angular velocity in B [rad/s]
  /// Actual thrust of [left, right] thrusters (the lagged response) [N].
  Eigen::Vector2d thrust_n = Eigen::Vector2d::Zero();

  Eigen::Matrix3d R_w_b() const { return q_w_b.toRotationMatrix(); }
  Eigen::Vector3d v_w() const { return q_w_b * v_b; }
};

/// Thrust commands of the [left, right] thrusters [N], clamped to [-max_reverse, max_forward].
/// A NaN command counts as 0 (thruster off).
struct ThrustCommand {
  double left_n = 0.0;
  double right_n = 0.0;
};

/// Water current in W: v_c(t) = velocity_w + oscillation_w sin(2 pi t / period_s), horizontal.
struct WaterCurrent {
  Eigen::Vector2d velocity_w = Eigen::Vector2d::Zero();  ///< mean current [m/s]
  Eigen::Vector2d oscillation_w =
      Eigen::Vector2d::Zero();  ///< amplitude of the slow variation [m/s]
  double period_s = 600.0;      ///< period of the slow variation [s] (> 0)

  Eigen::Vector2d at(double t) const;
  Eigen::Vector2d rate(double t) const;  ///< d v_c / dt [m/s^2]
};

/// The pad frame P (fixed in B at the pad centre on the deck, axes parallel to B).
struct PadState {
  Eigen::Vector3d p_w_pad = Eigen::Vector3d::Zero();      ///< pad centre in W [m]
  Eigen::Matrix3d R_w_pad = Eigen::Matrix3d::Identity();  ///< = R_w_b
  Eigen::Vector3d v_w_pad = Eigen::Vector3d::Zero();      ///< velocity of the pad centre in W [m/s]
  Eigen::Vector3d omega_b = Eigen::Vector3d::Zero();  ///< angular velocity in B (= in P) [rad/s]
  Eigen::Vector3d omega_w = Eigen::Vector3d::Zero();  ///< angular velocity in W [rad/s]
  /// The paper's 12-state form: [p_w_pad, ZYX Euler angles of R_w_pad, v_w_pad, Euler rates].
  math::EulerState euler_state;
};

/// The deck plane through the pad: a point, its upward normal and the pad corners in W.
struct DeckPlane {
  Eigen::Vector3d p_w_pad = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal_w = Eigen::Vector3d::UnitZ();
  /// Corners in the order front-left, rear-left, rear-right, front-right (+-L/2, +-W/2 in P).
  std::array<Eigen::Vector3d, 4> corners_w{};

  /// Height of the deck plane above the horizontal point (x, y) [m]; NaN if the plane is
  /// vertical.
  double height_at(const Eigen::Vector2d& p_xy) const;
};

/// What an ideal IMU fixed on the boat measures, in B.
struct ImuSample {
  /// Specific force f = a - g (a: inertial acceleration of the IMU point), in B [m/s^2];
  /// (0, 0, +9.81) for a boat at rest.
  Eigen::Vector3d specific_force_b = Eigen::Vector3d::Zero();
  Eigen::Vector3d omega_b = Eigen::Vector3d::Zero();          ///< angular rate [rad/s]
  Eigen::Vector3d angular_accel_b = Eigen::Vector3d::Zero();  ///< [rad/s^2]
};

/// Generalised forces on the boat at one instant, about the CoG, in B (for diagnostics).
struct UsvWrench {
  Vector6 buoyancy = Vector6::Zero();
  Vector6 gravity = Vector6::Zero();
  Vector6 damping = Vector6::Zero();
  Vector6 thrust = Vector6::Zero();
  Vector6 coriolis = Vector6::Zero();  ///< -(C_RB nu + C_A nu_r) - M_A d/dt(current term)
  double submerged_volume_m3 = 0.0;
};

enum class StepStatus {
  kOk,
  kInvalidCommand,    ///< a NaN command was replaced by 0; the step was taken
  kWaveNotConverged,  ///< a wave-field inversion did not converge; the step was taken
  kDiverged,          ///< the new state was not finite; the state was left unchanged
};

/// The simulated boat. Holds a reference to the wave field, which must outlive it.
class Usv {
 public:
  /// @throws std::invalid_argument if params are invalid or the current period is not
  ///         positive and finite.
  Usv(const UsvParams& params, const sea::WaveField& waves, const WaterCurrent& current = {});

  /// Sets the state and the time; thrust lags start from state.thrust_n.
  /// @throws std::invalid_argument if the state or the time is not finite.
  void reset(const UsvState& state, double t_s);

  /// Advances one fixed step params().dt_s with the thrust commands held over the step.
  StepStatus step(const ThrustCommand& command);

  const UsvState& state() const { return state_; }
  double time() const { return t_s_; }
  const UsvParams& params() const { return params_; }
  const WaterCurrent& current() const { return current_; }
  const sea::WaveField& waves() const { return *waves_; }

  /// The pad frame's pose, velocity and Euler-angle form.
  PadState pad_state() const;
  /// The deck plane and the pad corners in W.
  DeckPlane deck_plane() const;
  /// Ideal IMU at the point r_b (in B) at the current state (one extra force evaluation).
  ImuSample imu(const Eigen::Vector3d& r_b = Eigen::Vector3d::Zero()) const;
  /// The forces at the current state and time.
  UsvWrench wrench() const;

  /// Mechanical energy with respect to still water and no current [J]:
  /// 1/2 nu^T (M_RB + M_A) nu + m g z + sum_i rho g l_i P(h_i) (hydrostatics.hpp), with
  /// zeta = 0. Without damping and forcing this is conserved by the dynamics.
  double still_water_energy() const;

  /// A boat at rest at the still-water equilibrium (hydrostatics.hpp) at (x, y), heading yaw.
  static UsvState rest_state(const UsvParams& params, const Eigen::Vector2d& p_xy_w,
                             double yaw_rad);

  /// Total buoyancy sample points (both pontoons).
  int num_points() const { return num_points_; }
  /// Sample point i on a pontoon axis, in B.
  const Eigen::Vector3d& point_b(int i) const { return points_b_[static_cast<std::size_t>(i)]; }

 private:
  static constexpr int kMaxPoints = kNumPontoons * kMaxPointsPerPontoon;
  static constexpr int kNs = 15;  ///< p(3) q(4: x y z w) v(3) omega(3) thrust(2)
  using StateVector = Eigen::Matrix<double, kNs, 1>;

  /// Wave samples at the points at one time level.
  struct WaveLevel {
    double t_s = 0.0;
    bool valid = false;
    bool converged = true;
    std::array<Eigen::Vector2d, kMaxPoints> p_xy{};        ///< where it was sampled
    std::array<sea::SurfaceSample, kMaxPoints> surface{};  ///< elevation, normal, velocity
    std::array<Eigen::Vector2d, kMaxPoints> gradient{};    ///< d zeta / d(x, y)
    Eigen::Vector3d mean_velocity_w = Eigen::Vector3d::Zero();
  };

  void sample_level(const StateVector& x, double dt_ahead, double t, WaveLevel& level) const;
  /// Forces and state derivative at x, time t, with the wave samples of level.
  void evaluate(const StateVector& x, double t, const WaveLevel& level, const Eigen::Vector2d& cmd,
                StateVector* xdot, UsvWrench* wrench, Vector6* nu_dot) const;
  static StateVector pack(const UsvState& s);
  static UsvState unpack(const StateVector& x);

  UsvParams params_;
  const sea::WaveField* waves_;
  WaterCurrent current_;
  Vector6 mass_diag_ = Vector6::Zero();  ///< M_RB + M_A (diagonal)
  int num_points_ = 0;
  double segment_length_m_ = 0.0;
  std::array<Eigen::Vector3d, kMaxPoints> points_b_{};

  UsvState state_;
  double t0_s_ = 0.0;
  long step_count_ = 0;
  double t_s_ = 0.0;
  std::array<WaveLevel, 3> levels_{};
  std::array<std::size_t, 3> level_index_{0, 1, 2};  ///< levels_ at t, t + h/2, t + h
};

}  // namespace deckland::usv
