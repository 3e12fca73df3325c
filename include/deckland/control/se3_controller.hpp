#pragma once
/// @file
/// SE(3) geometric position/attitude controller (Lee, Leok, McClamroch, "Geometric
/// tracking control of a quadrotor UAV on SE(3)", CDC 2010), in the form used by
/// the MRS UAV system's Se3Controller (DESIGN.md §9).
///
/// Position loop (gains are accelerations per metre, i.e. already divided by the mass):
///   a_fb = -Kp e_p - Kv e_v - Ki \int e_p,   e_p = p - p_d, e_v = v - v_d
///   f_d  = m (a_fb + a_d + g e3)                               (Lee eq. 11)
/// The vertical part of f_d is at least min_vertical_thrust_ratio m g, the tilt of f_d
/// from e3 is limited to max_tilt_rad by shrinking its horizontal part (the vertical
/// part has priority), and the collective thrust
///   T = f_d . (R e3)                                             (Lee eq. 13)
/// is clamped to [thrust_min_n, thrust_max_n].
/// Desired attitude R_d = [b1d b2d b3d] with b3d = f_d/|f_d| and b1d in the
/// vertical plane of the heading, so that the ZYX yaw of R_d equals the heading.
/// Attitude loop (body rates, MRS style):
///   e_R = 1/2 vee(R_d^T R - R^T R_d)                             (Lee eq. 10)
///   omega_cmd = -Kq e_R + R^T R_d omega_d
/// with the feed-forward omega_d from the reference jerk and heading rate.

#include <Eigen/Core>

#include "deckland/control/control_types.hpp"

namespace deckland::control {

struct Se3ControllerParams {
  double mass_kg = 3.5;        ///< mass used by the controller, DESIGN.md §3 [kg]
  double gravity_mps2 = 9.81;  ///< [m/s^2]
  /// Position gains [1/s^2] (x, y, z); MRS "soft" gains, DESIGN.md §9.
  Eigen::Vector3d kp{6.0, 6.0, 15.0};
  /// Velocity gains [1/s] (x, y, z); MRS "soft" gains, DESIGN.md §9.
  Eigen::Vector3d kv{3.0, 3.0, 8.0};
  /// Integral gains on the position error [1/s^3]; removes the steady-state error
  /// from model mismatch and wind. 0 disables. Chosen well inside the Routh bound
  /// ki < kp kv of each axis (18 horizontal, 120 vertical).
  Eigen::Vector3d ki{0.5, 0.5, 1.5};
  /// Bound on |Ki \int e_p| per axis [m/s^2] (anti-windup).
  Eigen::Vector3d integral_limit_mps2{2.0, 2.0, 3.0};
  /// Attitude gains [1/s] (roll, pitch, yaw); MRS "soft" kq = 5, DESIGN.md §9.
  Eigen::Vector3d kq{5.0, 5.0, 5.0};
  double max_tilt_rad = 0.7853981633974483;  ///< tilt limit of f_d (45 deg, the MPC's bound)
  /// Collective thrust limits [N]. Defaults: 4 k_T w^2 at the T650 rotor limits
  /// (91.6 and 610.7 rad/s, DESIGN.md §3) with 10 % of the top kept for attitude.
  double thrust_min_n = 2.245;
  double thrust_max_n = 89.8;
  /// Smallest vertical part of f_d as a fraction of the weight m g: the controller never
  /// asks for more than (1 - ratio) g of downward acceleration, so the collective stays
  /// where the rotors can still make roll and pitch torques and b3d stays well defined
  /// (and so does the jerk feed-forward, which divides by the thrust). Without it a plan
  /// that brakes a 2 m/s climb asked for -7.5 m/s^2, the tilt ran away past 90 deg and the
  /// UAV fell into the sea (drift-moderate campaign run 47). 0.3 is PX4's MPC_THR_MIN
  /// default (12 % of full thrust) for this UAV: 0.12 x 89.8 N = 0.31 m g.
  double min_vertical_thrust_ratio = 0.3;
  bool use_rate_feedforward = true;  ///< add omega_d from the jerk and heading rate
  /// Bound on the magnitude of the commanded body rates [rad/s].
  double max_body_rate_radps = 6.0;
};

/// Status bits of one Se3Controller::update.
struct Se3Status {
  bool tilt_limited = false;      ///< f_d was tilted beyond max_tilt_rad
  bool thrust_saturated = false;  ///< T was clamped
  bool rate_limited = false;      ///< omega_cmd was clamped
  bool invalid_input = false;     ///< a NaN in the state or reference: hover-thrust, level output
};

struct Se3Output {
  double thrust_n = 0.0;                                  ///< collective thrust along body z [N]
  Eigen::Vector3d omega_cmd_b = Eigen::Vector3d::Zero();  ///< body-rate command [rad/s]
  Eigen::Matrix3d R_w_d = Eigen::Matrix3d::Identity();    ///< desired attitude
  Eigen::Vector3d f_d_w = Eigen::Vector3d::Zero();  ///< desired force after the tilt limit [N]
  Eigen::Vector3d e_R = Eigen::Vector3d::Zero();    ///< attitude error (Lee eq. 10)
  Se3Status status{};
};

class Se3Controller {
 public:
  /// @throws std::invalid_argument for non-positive mass, gravity or thrust range,
  /// negative gains, or a tilt limit outside (0, pi/2).
  explicit Se3Controller(const Se3ControllerParams& params = {});

  /// One control step; dt_s [s] integrates the position error (0 skips it).
  Se3Output update(const UavState& state, const Reference& ref, double dt_s);

  void reset_integral() { integral_w_.setZero(); }
  const Eigen::Vector3d& integral_accel_w() const { return integral_w_; }
  /// The external acceleration the planner expects on the UAV [m/s^2] (the offset-free
  /// MPC's disturbance, onboard::CycleOutput::disturbance_accel_w): the thrust makes the
  /// reference's acceleration minus it, f = m (a_fb + a_ref - d + g e3). Zero until set.
  void set_disturbance(const Eigen::Vector3d& accel_w) {
    disturbance_w_ = accel_w.allFinite() ? accel_w : Eigen::Vector3d::Zero();
  }
  const Se3ControllerParams& params() const { return params_; }

 private:
  Se3ControllerParams params_;
  Eigen::Vector3d integral_w_ = Eigen::Vector3d::Zero();  ///< Ki \int e_p [m/s^2]
  Eigen::Vector3d disturbance_w_ = Eigen::Vector3d::Zero();
};

/// The desired attitude whose body z is b3d (unit, b3d.z > 0) and whose ZYX yaw
/// is heading_rad.
Eigen::Matrix3d attitude_from_thrust_and_heading(const Eigen::Vector3d& b3d, double heading_rad);

}  // namespace deckland::control
