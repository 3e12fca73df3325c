#pragma once
/// @file
/// The USV predictor (paper §5.2, DESIGN.md §8): propagates the estimator's posterior
/// through the model of eq. 1-3 over the MPC horizon (N = 20 steps of 0.1 s) and gives the
/// landing pad's pose, velocity and Euler rates, with their covariance, at every step.
///
/// The pad P is fixed in B at r_b_pad and aligned with B, so
///   p_w_pad = p_w_b + R_w_b r_b_pad,   v_w_pad = v_w_b + R_w_b (omega_b x r_b_pad),
///   euler_pad = euler_b,               euler_rate_pad = euler_rate_b,
/// with omega_b = E(euler) euler_rate (math::body_rate_from_euler_rate). The covariance is
/// J P_k J^T with J = d pad / d x, which is zero outside the 12 CoG states (kCogIndex), so
/// only the CoG block of P_k is needed. With the block-diagonal model,
///   P_k = F^k P_0 F^kT + sum_{m<k} F^m Q F^mT,
/// and its CoG block is S_k P_0 S_k^T + Q_k with S_k the CoG rows of F^k (two rows per DOF
/// block) and Q_k the CoG block of the accumulated noise; both depend on the model only and
/// are computed when it changes. This gives the same covariance as 20 full propagations
/// (to rounding) for about a tenth of the work.

#include <Eigen/Core>
#include <array>
#include <limits>
#include <span>

#include "deckland/estimation/usv_estimator.hpp"
#include "deckland/estimation/usv_model.hpp"
#include "deckland/math/euler_state.hpp"

namespace deckland::estimation {

inline constexpr int kPredictionSteps = 20;      ///< = mpc::kHorizon (paper §5.3)
inline constexpr double kPredictionStepS = 0.1;  ///< = mpc::kStepS [s]

/// The pad's predicted 12-states. samples[i] is at t[i] = t0 + (i + 1) * step.
struct PadPrediction {
  bool valid = false;
  double t0 = std::numeric_limits<double>::quiet_NaN();  ///< time of `now` [s]
  math::EulerState now{};                                ///< pad at t0
  Matrix12 now_cov = Matrix12::Zero();
  std::array<double, kPredictionSteps> t{};
  std::array<math::EulerState, kPredictionSteps> samples{};
  std::array<Matrix12, kPredictionSteps> cov{};  ///< over math::EulerState::to_vector() order
};

/// The pad's 12-state for a filter state.
math::EulerState pad_state(const StateVector& x, const Eigen::Vector3d& r_b_pad);
/// d pad_state / d x over the 12 CoG states, columns in kCogIndex order (the Jacobian is
/// zero in every other state). Positions and velocities enter linearly, so their columns
/// are unit columns; those of the Euler angles and rates are central differences.
Matrix12 pad_jacobian_cog(const StateVector& x, const Eigen::Vector3d& r_b_pad);
/// d pad_state / d x (12 x kNs): pad_jacobian_cog in the CoG columns, zero elsewhere.
Eigen::Matrix<double, 12, kNs> pad_jacobian(const StateVector& x, const Eigen::Vector3d& r_b_pad);

class UsvPredictor {
 public:
  /// @throws std::invalid_argument if step_s is not positive and finite.
  explicit UsvPredictor(double step_s = kPredictionStepS);

  /// Predicts from the estimator's posterior (at est.time()) starting at t_start, which may
  /// lie up to 1 s after est.time() (one fractional step first). Returns false (and
  /// out.valid = false) if the estimator is not initialised or t_start is out of range.
  /// Allocation-free except when the wave frequencies or model changed (re-discretises).
  bool predict(const UsvEstimator& est, double t_start, PadPrediction& out);
  /// The pad's mean motion only (no covariance) at t_start + (k + 1) step, k < out.size(),
  /// for as far ahead as out reaches (touchdown timing, planner/touchdown_timing.hpp: its
  /// candidates lie beyond the 2 s horizon). The same model and start as predict().
  bool predict_motion(const UsvEstimator& est, double t_start, std::span<math::EulerState> out);

  /// The CoG rows (each block's first two states) of F^k, block by block.
  struct CogRows {
    std::array<Eigen::Matrix<double, 2, kHorizontalBlock>, 2> horizontal{};
    std::array<Eigen::Matrix<double, 2, kRestoringBlock>, 3> restoring{};
    Eigen::Matrix<double, 2, kRestBlock> rest{};
  };

 private:
  /// The posterior moved to t_start (false if out of range); the step model up to date.
  bool start_state(const UsvEstimator& est, double t_start, StateVector& x, StateMatrix* P);
  /// Recomputes cog_rows_ and cog_noise_ from step_model_.
  void precompute_cog_propagation();

  double step_s_;
  bool have_model_ = false;
  UsvModelParams cached_params_{};
  WaveFrequencies cached_freq_{};
  DiscreteModel step_model_{};
  std::array<CogRows, kPredictionSteps> cog_rows_{};    ///< S_k, k = 1..N
  std::array<Matrix12, kPredictionSteps> cog_noise_{};  ///< Q_k, kCogIndex order
};

/// The constant-velocity baseline from the pad's current 12-state: positions advance with
/// the velocity, Euler angles with the Euler rates (covariances left at zero).
void constant_velocity_prediction(const math::EulerState& now, double t0, double step_s,
                                  PadPrediction& out);

}  // namespace deckland::estimation
