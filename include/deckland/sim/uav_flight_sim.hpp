#pragma once
/// @file
/// Nonlinear multirotor flight simulator (DESIGN.md §3, §11): the rigid body of
/// eq. 6-10 of the paper written with a unit quaternion instead of Euler angles,
/// first-order motors with rpm limits, quadratic air drag, wind, and the four
/// landing feet against the caller's deck and water (uav_contact.hpp).
///
/// State x = [p_w, v_w, q_w_b, omega_b, w_rotor] (17 numbers), integrated with
/// RK4 at dt (1 kHz by default) and the quaternion renormalised after each step:
///   p' = v
///   v' = -g e3 + (R (0, 0, sum k_T w_i^2) + F_drag + F_contact) / m,
///        F_drag = -c_d |v - v_wind| (v - v_wind)
///   q' = 1/2 q (x) (0, omega)
///   J omega' = tau_rotors + tau_contact - omega x J omega
///   w_i' = (w_cmd_i - w_i) / tau_m,  w_cmd_i clamped to [w_min, w_max] (0 when disarmed)
/// Rotor torques follow uav_params.hpp (eq. 16): rotor i at (+-d, +-d, 0) in C and
/// yaw reaction s_i c_m F_i with s = [-1, +1, -1, +1]. Rotor gyroscopic and
/// blade-flapping effects are neglected.
/// Contact forces are evaluated at every RK4 stage against the surfaces passed to
/// step(); the surfaces are taken as fixed during one step (their velocity is
/// used in the contact law).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>

#include "deckland/sim/uav_contact.hpp"
#include "deckland/sim/uav_wind.hpp"
#include "deckland/uav/uav_params.hpp"

namespace deckland::sim {

/// Ground-truth state of the simulated UAV.
struct UavBodyState {
  Eigen::Vector3d p_w = Eigen::Vector3d::Zero();                ///< CoG in W [m]
  Eigen::Vector3d v_w = Eigen::Vector3d::Zero();                ///< CoG velocity in W [m/s]
  Eigen::Quaterniond q_w_b = Eigen::Quaterniond::Identity();    ///< body C to W
  Eigen::Vector3d omega_b = Eigen::Vector3d::Zero();            ///< body rates in C [rad/s]
  Eigen::Vector4d rotor_omega_radps = Eigen::Vector4d::Zero();  ///< rotor speeds [rad/s]

  Eigen::Matrix3d R_w_b() const { return q_w_b.toRotationMatrix(); }
};

/// Rotor speed command for one step.
struct RotorCommand {
  Eigen::Vector4d omega_radps = Eigen::Vector4d::Zero();  ///< [rad/s], clamped to the rotor limits
  bool armed = true;  ///< false: the motors spin down to 0 (below omega_min)
};

struct FlightSimParams {
  uav::UavParams uav{};     ///< vehicle (T650 defaults)
  double dt_s = 0.001;      ///< physics step, 1 kHz (DESIGN.md §11) [s]
  ContactParams contact{};  ///< deck and water materials
  WindParams wind{};        ///< off by default
};

enum class FlightStepStatus {
  kOk,
  kInvalidCommand,  ///< NaN in the command: the previous command was used
  kDiverged,        ///< the state became non-finite: the step was discarded
};

/// Contact summary after a step.
struct ContactReport {
  std::array<FootContact, 4> feet{};
  int feet_in_contact = 0;
  Eigen::Vector3d force_w = Eigen::Vector3d::Zero();   ///< total contact force [N]
  Eigen::Vector3d torque_b = Eigen::Vector3d::Zero();  ///< total contact torque about the CoG [N m]
  double first_contact_time_s = -1.0;                  ///< < 0 until the first foot contact
  int first_contact_foot = -1;                         ///< 0..3
  SurfaceKind first_contact_surface = SurfaceKind::kNone;
  UavBodyState state_at_first_contact{};     ///< ground truth at that step
  SurfaceSample surface_at_first_contact{};  ///< the touched surface at that foot
};

class UavFlightSim {
 public:
  static constexpr int kNs = 17;  ///< integrated state size
  using StateVector = Eigen::Matrix<double, kNs, 1>;

  /// @throws std::invalid_argument for a non-positive dt, mass, inertia, k_T or
  /// motor time constant, or invalid contact/wind parameters.
  explicit UavFlightSim(const FlightSimParams& params = {}, std::uint64_t seed = 0);

  /// Sets the state and time, clears the contact history and restarts the wind.
  void reset(const UavBodyState& state, double t_s = 0.0);
  /// A state hovering at p_w with heading yaw_rad, rotors at hover speed.
  UavBodyState hover_state(const Eigen::Vector3d& p_w, double yaw_rad = 0.0) const;

  /// Advances one physics step dt_s.
  FlightStepStatus step(const RotorCommand& command, const ContactSurfaces& surfaces);

  double time_s() const { return t_s_; }
  const UavBodyState& state() const { return state_; }
  const ContactReport& contact() const { return contact_; }
  /// True specific force (non-gravitational acceleration) in C at the end of the
  /// last step [m/s^2]: zero in free fall, (0, 0, g) in hover.
  const Eigen::Vector3d& specific_force_b() const { return specific_force_b_; }
  /// The scenario's wind plus the extra wind of set_disturbance() [m/s].
  Eigen::Vector3d wind_w() const { return wind_.velocity_w() + extra_wind_w_; }
  /// Injected faults (faults.hpp): an extra wind in W [m/s], added to the scenario's, and each
  /// rotor's thrust factor (a damaged propeller: its thrust and its drag torque scale
  /// together) [-]. Both hold until changed; the defaults are zero and ones.
  void set_disturbance(const Eigen::Vector3d& extra_wind_w, const Eigen::Vector4d& thrust_scale) {
    extra_wind_w_ = extra_wind_w;
    thrust_scale_ = thrust_scale;
  }
  /// Landing feet in W at the current state.
  std::array<Eigen::Vector3d, 4> foot_positions_w() const;
  /// Kinetic + gravitational + contact-spring energy [J] (rotor energy excluded).
  double mechanical_energy_j(const ContactSurfaces& surfaces) const;
  const FlightSimParams& params() const { return params_; }
  double hover_omega_radps() const { return hover_omega_; }

 private:
  struct Eval {
    StateVector dx;
    Eigen::Vector3d specific_force_b;
    ContactReport* report;  ///< filled when non-null
  };
  void derivative(const StateVector& x, const ContactSurfaces& surfaces, Eval& out) const;
  static StateVector pack(const UavBodyState& s);
  static UavBodyState unpack(const StateVector& x);

  FlightSimParams params_;
  std::array<Eigen::Vector3d, 4> feet_c_{};
  double hover_omega_ = 0.0;
  UavWind wind_;
  Eigen::Vector3d extra_wind_w_ = Eigen::Vector3d::Zero();
  Eigen::Vector4d thrust_scale_ = Eigen::Vector4d::Ones();
  std::uint64_t seed_ = 0;
  double t_s_ = 0.0;
  UavBodyState state_{};
  Eigen::Vector4d target_radps_ = Eigen::Vector4d::Zero();
  RotorCommand last_command_{};
  ContactReport contact_{};
  Eigen::Vector3d specific_force_b_ = Eigen::Vector3d::Zero();
};

}  // namespace deckland::sim
