// The unconstrained MPC equals the finite-horizon LQR of the same model (a closed-form
// check in the style of Drake's MPC tests): with fixed weights and no active bound, the
// condensed QP of LandingMpc (eq. 19-21) and the backward Riccati recursion on the
// delta-u augmented model (eq. 19-20) must give the same du_0..du_{N-1}.
//
// The cost of condensed_model.hpp, in deviation from a hover point r (an equilibrium of
// the hover linearisation, so e_k = r - x_k is the state of the regulator):
//   J = 1/2 sum_{k=1}^{N-1} e_k' Q e_k + 1/2 e_N' P e_N + 1/2 sum_{k=0}^{N-1} du_k' R du_k.
// Riccati on z = [x - r; u_prev - u_h], z+ = Aa z + Ba du, with S_N = blkdiag(P, 0):
//   K_k = (R + Ba' S_{k+1} Ba)^-1 Ba' S_{k+1} Aa,   du_k = -K_k z_k,
//   S_k = blkdiag(Q, 0) + K_k' R K_k + (Aa - Ba K_k)' S_{k+1} (Aa - Ba K_k)   (k = N-1 .. 1),
// the Joseph form, which keeps S symmetric (the shorter Q + Aa' S (Aa - Ba K) drifts away
// from symmetry over the horizon, and the LLT of R + Ba' S Ba reads one triangle only).
#include <gtest/gtest.h>

#include <array>

#include "deckland/mpc/condensed_model.hpp"
#include "deckland/mpc/landing_mpc.hpp"
#include "deckland/uav/uav_params.hpp"

namespace deckland::mpc {
namespace {

namespace idx = math::idx;

using MatrixZZ = Eigen::Matrix<double, kNz, kNz>;
using MatrixZU = Eigen::Matrix<double, kNz, 4>;

/// Weights without FAA terms: Q does not depend on the distance to the deck.
WeightSet fixed_weights() {
  WeightSet w;
  const std::array<double, math::kNx> q{40, 40, 60, 5, 5, 2, 20, 20, 30, 1, 1, 1};
  for (int j = 0; j < math::kNx; ++j) w.q[static_cast<std::size_t>(j)] = WeightTerm{q[j], 0.0, 0.0};
  return w;
}

/// The LQR's du_0..du_{N-1} from z_0 (the closed loop of the time-varying gains).
std::array<Eigen::Vector4d, kHorizon> lqr_inputs(const AugmentedModel& m, const math::Vector12& q,
                                                 const math::Vector12& p, double r,
                                                 const VectorZ& z0) {
  MatrixZZ Qz = MatrixZZ::Zero();
  Qz.topLeftCorner<12, 12>() = q.asDiagonal();
  MatrixZZ S = MatrixZZ::Zero();
  S.topLeftCorner<12, 12>() = p.asDiagonal();
  const Eigen::Matrix4d R = r * Eigen::Matrix4d::Identity();
  std::array<Eigen::Matrix<double, 4, kNz>, kHorizon> K{};
  for (int k = kHorizon - 1; k >= 0; --k) {
    const MatrixZZ S_next = S;
    const Eigen::Matrix4d H = R + m.B.transpose() * S_next * m.B;
    const Eigen::Matrix<double, 4, kNz> BtSA = m.B.transpose() * S_next * m.A;
    K[static_cast<std::size_t>(k)] = H.llt().solve(BtSA);
    const MatrixZZ closed = m.A - m.B * K[static_cast<std::size_t>(k)];
    S = Qz + K[static_cast<std::size_t>(k)].transpose() * R * K[static_cast<std::size_t>(k)] +
        closed.transpose() * S_next * closed;
  }
  std::array<Eigen::Vector4d, kHorizon> du{};
  VectorZ z = z0;
  for (int k = 0; k < kHorizon; ++k) {
    du[static_cast<std::size_t>(k)] = -K[static_cast<std::size_t>(k)] * z;
    z = m.A * z + m.B * du[static_cast<std::size_t>(k)];
  }
  return du;
}

struct Case {
  math::Vector12 x0;
  math::Vector12 terminal;
};

class LqrEquivalence : public ::testing::TestWithParam<int> {};

TEST_P(LqrEquivalence, UnconstrainedMpcEqualsFiniteHorizonLqr) {
  const uav::UavParams uav;
  MpcParams params;
  if (GetParam() == 1) params.terminal_weight = math::Vector12::Constant(25.0);
  LandingMpc mpc(params, uav);
  const WeightSet w = fixed_weights();

  // A hover point 12 m up, and a UAV a little off it: small enough that no bound is
  // active (tilt, speeds, rotor limits, slew), large enough that every state moves.
  math::Vector12 r = math::Vector12::Zero();
  r(idx::kX) = 3.0;
  r(idx::kY) = -2.0;
  r(idx::kZ) = 12.0;
  math::Vector12 x0 = r;
  x0(idx::kX) += 0.12;
  x0(idx::kY) -= 0.08;
  x0(idx::kZ) += 0.05;
  x0(idx::kVx) = 0.05;
  x0(idx::kVz) = -0.04;
  x0(idx::kRoll) = 0.01;
  x0(idx::kPitch) = -0.015;
  x0(idx::kRollRate) = 0.02;
  Eigen::Vector4d u_prev = Eigen::Vector4d::Constant(mpc.u_hover());
  u_prev(0) += 0.002;
  std::array<math::Vector12, kHorizon> ref{};
  ref.fill(r);

  const MpcResult res = mpc.solve(0.0, x0, u_prev, ref, w, 10.0, false);
  ASSERT_EQ(res.status, MpcStatus::kSolved);
  ASSERT_LE(res.max_slack, 1e-9) << "a state bound is active: not the unconstrained case";

  VectorZ z0 = VectorZ::Zero();
  z0.head<12>() = x0 - r;  // yaw 0: the solve's frame Y is W shifted by x0's position
  z0.tail<4>() = u_prev.array() - mpc.u_hover();
  const std::array<Eigen::Vector4d, kHorizon> du_lqr =
      lqr_inputs(mpc.condensed().model(), w.at(10.0), params.terminal_weight, params.r_du, z0);

  double largest = 0.0;
  for (int k = 0; k < kHorizon; ++k) {
    const auto i = static_cast<std::size_t>(k);
    largest = std::max(largest, du_lqr[i].cwiseAbs().maxCoeff());
    ASSERT_LT(du_lqr[i].cwiseAbs().maxCoeff(), params.du_max) << "slew bound active at " << k;
    for (int j = 0; j < 4; ++j) {
      EXPECT_NEAR(res.du[i](j), du_lqr[i](j), 1e-7 + 1e-5 * std::abs(du_lqr[i](j)))
          << "stage " << k << " rotor " << j;
    }
  }
  EXPECT_GT(largest, 1e-4) << "the case must actually move the inputs";

  // The plan is the LQR's closed-loop state sequence too (roll-out of eq. 19).
  VectorZ z = z0;
  const AugmentedModel& m = mpc.condensed().model();
  for (int k = 1; k < res.trajectory.size; ++k) {
    z = m.A * z + m.B * du_lqr[static_cast<std::size_t>(k - 1)];
    const auto& s = res.trajectory.samples[static_cast<std::size_t>(k)];
    EXPECT_NEAR(s.p_w.x(), r(idx::kX) + z(idx::kX), 1e-6) << "sample " << k;
    EXPECT_NEAR(s.p_w.z(), r(idx::kZ) + z(idx::kZ), 1e-6) << "sample " << k;
    EXPECT_NEAR(s.euler.y(), z(idx::kPitch), 1e-7) << "sample " << k;
  }
}

// 0: Table 4's zero terminal weight; 1: a terminal weight P on e_N.
INSTANTIATE_TEST_SUITE_P(TerminalWeight, LqrEquivalence, ::testing::Values(0, 1));

}  // namespace
}  // namespace deckland::mpc
