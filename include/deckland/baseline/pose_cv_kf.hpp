#pragma once
/// @file
/// The pad pose filter of the MPC-NE baseline, as its authors' code builds it (GitHub
/// parakhm95/usv_estiplan: src/usv_linear_input_model.cpp, src/usv_state_prediction.cpp,
/// config/kalman_pose.yaml; issue 14): a constant-velocity Kalman filter on the pad's x, y, z
/// and heading, fed by the AprilTag detections, that predicts over the MPC horizon and keeps
/// predicting through a loss of the tag (the original dead-reckons at 100 Hz with no timeout).
///
/// State x = [x, y, z, psi, vx, vy, vz, psi'] in W; measurement [x, y, z, psi] (H = [I 0]).
/// One step of length h (h <= step_s, the original's fixed 0.01 s):
///   x+ = F(h) x + h u(x),  F = [I, h I; 0, I],
///   u: a drag on the body-lateral velocity only, v_b = R(psi)' [vx, vy], u_v = R(psi)
///      (0, -water_drag v_b,y) (surge undamped, as calculateInput()),
///   P+ = F P F' + (F Qc F' + Qc) h / 2,  Qc = diag(q_xy, q_xy, q_z, q_heading, q_v_xy, q_v_xy,
///        q_v_z, q_heading_rate)
/// (the original's discretisation). A detection at t_meas is applied after propagating to
/// t_meas in such steps; predictions propagate the state from there (covariance in one step
/// of the whole gap, as the original's last_predicted_pose).
///
/// Deliberate differences from the original, each a bug there: Qc is symmetric (the original
/// sets only Qc(4, 7) = q_heading_rate_with_velocity = -0.3, making Q asymmetric; we leave the
/// cross term out), the first detection also sets the filter time (the original keeps the
/// node's start time, so its first update propagates over the whole wait), the gap is stepped
/// exactly (the original truncates it to whole 0.01 s steps) and the heading is unwrapped
/// against the state by the nearest 2 pi (the original's solveHeading can jump by 2 pi).
///
/// The filter's z is not the pad's heave: the deck estimator takes heave from its oscillator
/// filter (mpc_ne_deck_estimator.hpp). No allocation; nothing throws after construction.

#include <Eigen/Core>

namespace deckland::baseline {

struct PoseCvKfParams {
  // config/kalman_pose.yaml
  double r_xy = 0.1;            ///< `r_xy` [m^2]
  double r_z = 0.1;             ///< `r_z` [m^2]
  double r_heading = 0.05;      ///< `r_heading` [rad^2]
  double q_xy = 0.2;            ///< `q_xy` [m^2/s]
  double q_z = 0.01;            ///< `q_z` [m^2/s]
  double q_heading = 0.1;       ///< `q_heading` [rad^2/s]
  double q_v_xy = 0.5;          ///< `q_v_xy` [m^2/s^3]
  double q_v_z = 0.01;          ///< `q_v_z` [m^2/s^3]
  double q_heading_rate = 0.2;  ///< `q_heading_rate` [rad^2/s^3]
  /// Body-lateral velocity damping [1/s]. The original's `water_drag: 1.0` damps the sway
  /// velocity over ground, right for a boat under way in still water and wrong for one that
  /// drifts with a current (the comparison's boat, at any angle to its heading): measured on
  /// tags of a pad drifting at 0.3 m/s 0.6 rad off its heading, 1.0 biases the velocity by
  /// 0.07 m/s rms against 0.005 with 0 (pose_cv_kf_test.cpp). The term is kept, at 0.
  double water_drag = 0.0;
  double step_s = 0.01;  ///< `input_time_delta_` (usv_linear_input_model.hpp) [s]
  double p0 = 1.0;       ///< P0 = p0 I (the constructor's identity)

  /// @throws std::invalid_argument naming the first invalid field.
  void validate() const;
};

class PoseCvKf {
 public:
  static constexpr int kN = 8;
  using State = Eigen::Matrix<double, kN, 1>;
  using Cov = Eigen::Matrix<double, kN, kN>;
  enum Index : int { kX = 0, kY, kZ, kPsi, kVx, kVy, kVz, kPsiRate };

  /// @throws std::invalid_argument for invalid params.
  explicit PoseCvKf(const PoseCvKfParams& params = {});

  /// The first detection: position and heading, zero velocity, P = p0 I.
  void start(double t_s, const Eigen::Vector3d& p_w, double heading_rad);
  void reset() { started_ = false; }
  bool started() const { return started_; }

  /// A detection at t_s >= time(): propagate, then update. False (no change) if not started,
  /// out of order, or NaN.
  bool update(double t_s, const Eigen::Vector3d& p_w, double heading_rad);

  /// The state propagated from the filter time to t_s >= time() (state only). The heading is
  /// not wrapped. False if not started or t_s is NaN or earlier than time().
  bool predict(double t_s, State& out) const;
  /// Propagates `x` in place over dt >= 0 (in steps <= step_s).
  void propagate_state(double dt, State& x) const;
  /// Position variance trace (x, y) at t_s >= time(), one step of the whole gap [m^2].
  double xy_variance(double t_s) const;

  double time() const { return t_s_; }
  const State& state() const { return x_; }
  const Cov& covariance() const { return P_; }
  const PoseCvKfParams& params() const { return params_; }

 private:
  void step_state(double h, State& x) const;
  void step_covariance(double h, Cov& P) const;

  PoseCvKfParams params_;
  Cov Qc_ = Cov::Zero();
  bool started_ = false;
  double t_s_ = 0.0;
  State x_ = State::Zero();
  Cov P_ = Cov::Zero();
};

}  // namespace deckland::baseline
