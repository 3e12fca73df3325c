#pragma once
/// Test helpers: an independent (simultaneous, non-condensed) statement of the MPC
/// problem of condensed_model.hpp and its KKT solve.

#include <Eigen/Dense>
#include <array>

#include "deckland/mpc/condensed_model.hpp"
#include "deckland/mpc/mpc_params.hpp"

namespace deckland::mpc::test {

/// The MPC without its real-time cap (MpcParams::realtime_iterations): every solve runs to
/// max_iterations, for tests of the optimum rather than of the on-board time bound.
inline MpcParams uncapped_params() {
  MpcParams p;
  p.realtime_iterations = p.max_iterations;
  return p;
}

/// Brute-force roll-out of the augmented model: y_1..y_N.
inline VectorY roll_out_augmented(const AugmentedModel& m, const VectorZ& z0, const VectorDu& du) {
  VectorY y;
  VectorZ z = z0;
  for (int k = 0; k < kHorizon; ++k) {
    z = m.A * z + m.B * du.segment<4>(4 * k);
    y.segment<12>(12 * k) = z.head<12>();
  }
  return y;
}

/// J of eq. 18 by roll-out: 1/2 sum_{k<N} e'Qe + 1/2 e_N'Pe_N + 1/2 r sum du'du.
inline double cost_by_roll_out(const AugmentedModel& m, const VectorZ& z0, const VectorDu& du,
                               const VectorY& ref, const math::Vector12& q, const math::Vector12& p,
                               double r) {
  const VectorY y = roll_out_augmented(m, z0, du);
  double J = 0.5 * r * du.squaredNorm();
  for (int k = 0; k < kHorizon; ++k) {
    const math::Vector12 e = ref.segment<12>(12 * k) - y.segment<12>(12 * k);
    const math::Vector12& w = (k + 1 < kHorizon) ? q : p;
    J += 0.5 * e.dot(w.cwiseProduct(e));
  }
  return J;
}

/// Unconstrained optimum from the KKT system of the simultaneous formulation:
/// variables [du_0..du_{N-1}, z_1..z_N], equalities z_{k+1} = A z_k + B du_k.
inline VectorDu kkt_optimum(const AugmentedModel& m, const VectorZ& z0, const VectorY& ref,
                            const math::Vector12& q, const math::Vector12& p, double r) {
  constexpr int nu = 4, nz = kNz, N = kHorizon;
  const int nw = N * nu + N * nz, ne = N * nz;
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(nw + ne, nw + ne);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(nw + ne);
  for (int i = 0; i < N * nu; ++i) K(i, i) = r;
  for (int k = 0; k < N; ++k) {
    const int zi = N * nu + k * nz;  // z_{k+1}
    const math::Vector12& w = (k + 1 < N) ? q : p;
    for (int j = 0; j < 12; ++j) {
      K(zi + j, zi + j) = w(j);
      rhs(zi + j) = w(j) * ref(12 * k + j);
    }
    // Equality row block k: z_{k+1} - A z_k - B du_k = 0 (z_0 known).
    const int ei = nw + k * nz;
    K.block(ei, zi, nz, nz) = Eigen::MatrixXd::Identity(nz, nz);
    K.block(ei, k * nu, nz, nu) = -m.B;
    if (k == 0) {
      rhs.segment(ei, nz) = m.A * z0;
    } else {
      K.block(ei, N * nu + (k - 1) * nz, nz, nz) = -m.A;
    }
  }
  // Symmetric KKT: [[W, E'], [E, 0]].
  K.topRightCorner(nw, ne) = K.bottomLeftCorner(ne, nw).transpose();
  const Eigen::VectorXd sol = K.partialPivLu().solve(rhs);
  return sol.head(N * nu);
}

}  // namespace deckland::mpc::test
