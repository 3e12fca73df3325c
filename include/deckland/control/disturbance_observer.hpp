#pragma once
/// @file
/// The external acceleration on the UAV (wind, a weak rotor, a mass or thrust-constant
/// error), estimated on board from the odometry's velocity and attitude and the commanded
/// collective thrust: the disturbance estimate of offset-free MPC (Pannocchia & Rawlings,
/// AIChE J. 2003; Maeder, Borrelli & Morari, Automatica 2009), here as a Luenberger observer
/// of the translational dynamics
///   v' = R e3 T / m - g e3 + d,   d' = 0
/// with the odometry's v as the output:
///   v_hat' = R e3 T / m - g e3 + d_hat + l1 (v - v_hat),   d_hat' = l2 (v - v_hat),
/// l1 = 2 w_o, l2 = w_o^2 (both error poles at -w_o). d is everything the thrust and gravity
/// do not explain: the air drag (of the wind and of the UAV's own motion), a thrust or mass
/// error, a weak rotor. The planner adds d_hat to its prediction
/// (mpc::LandingMpc::set_disturbance) and leaves it out of the acceleration it hands to the
/// tracker, so the tracker's thrust plus the disturbance make the planned motion.
///
/// Why the drag is not modelled apart: a drag on the ground speed (the only speed the UAV
/// measures) is wrong by the wind, and its error grows with the ground speed in the wind's
/// direction: d_hat then pushes the plan downwind, faster, and the error grows again
/// (measured: in an 8 m/s wind the UAV left at 30 m/s). Left in d, the drag of the UAV's own
/// motion is what the planner must not hold constant over its horizon while the UAV
/// accelerates or brakes, which is why the pilot feeds d_hat to the planner only when the
/// UAV moves with the boat (FOLLOW and LANDING, onboard::Pilot).
///
/// Updated per odometry sample (forward Euler over the sample interval). No allocation.

#include <Eigen/Core>

#include <limits>

namespace deckland::control {

struct DisturbanceObserverParams {
  /// Feed the estimate to the planner in FOLLOW and LANDING (off: the hover model of the
  /// paper, §4.1).
  bool enabled = true;
  /// Error-pole magnitude w_o [rad/s]. 1 rad/s: a 1 s time constant follows the 5-20 s
  /// wind gusts (WindParams' Dryden scales) while averaging the odometry's velocity noise
  /// (0.02-0.05 m/s at 100 Hz) to a few hundredths of a m/s^2; the position loop (kp 6)
  /// is several times faster, so the two do not fight.
  double bandwidth_radps = 1.0;
  /// Bound on each axis of d_hat [m/s^2]. 6 m/s^2 is the drag of a 14.5 m/s wind on the
  /// T650 (0.1 N/(m/s)^2 x 14.5^2 / 3.5 kg), a 31 deg lean: beyond what a landing should
  /// meet, and a cap on what a sensor glitch can do to the plan.
  double max_accel_mps2 = 6.0;
  /// A gap in the odometry or the thrust longer than this restarts the velocity state
  /// (keeping d_hat) [s].
  double max_gap_s = 0.1;

  /// @throws std::invalid_argument naming the first invalid field.
  void validate() const;
};

class DisturbanceObserver {
 public:
  /// @throws std::invalid_argument for invalid parameters, a non-positive mass or gravity.
  DisturbanceObserver(const DisturbanceObserverParams& params, double mass_kg, double gravity_mps2);

  /// One odometry sample at t: velocity and attitude in W, and the collective thrust
  /// commanded over the last interval [N]. Non-finite inputs are ignored (returns false).
  bool update(double t_s, const Eigen::Vector3d& v_w, const Eigen::Matrix3d& R_w_c,
              double thrust_n);
  /// Holds d_hat (e.g. once the feet touch the deck, whose contact force is not wind).
  void freeze() { frozen_ = true; }
  /// Forgets everything (d_hat = 0).
  void reset();

  /// d_hat [m/s^2] in W (zero until the first interval).
  const Eigen::Vector3d& accel_w() const { return d_hat_; }
  const DisturbanceObserverParams& params() const { return params_; }

 private:
  DisturbanceObserverParams params_;
  double mass_kg_, gravity_mps2_;
  Eigen::Vector3d v_hat_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d d_hat_ = Eigen::Vector3d::Zero();
  double t_last_ = std::numeric_limits<double>::quiet_NaN();
  Eigen::Vector3d a_thrust_prev_ = Eigen::Vector3d::Zero();
  bool frozen_ = false;
};

}  // namespace deckland::control
