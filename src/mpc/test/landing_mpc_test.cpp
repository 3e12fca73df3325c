#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include "deckland/math/discretize.hpp"
#include "deckland/math/rotation.hpp"
#include "deckland/mpc/landing_mpc.hpp"
#include "mpc_test_util.hpp"

namespace deckland::mpc {
namespace {

namespace idx = math::idx;
using Refs = std::array<math::Vector12, kHorizon>;

Refs constant_reference(const math::Vector12& r) {
  Refs refs;
  refs.fill(r);
  return refs;
}

double uniform(std::mt19937& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

TEST(LandingMpc, ConstructorRejectsInvalidParameters) {
  MpcParams p;
  p.r_du = 0.0;
  EXPECT_THROW(LandingMpc(p, uav::UavParams{}), std::invalid_argument);
  p = MpcParams{};
  p.realtime_iterations = 0;
  EXPECT_THROW(LandingMpc(p, uav::UavParams{}), std::invalid_argument);
  p = MpcParams{};
  p.max_capped_in_row = -1;
  EXPECT_THROW(LandingMpc(p, uav::UavParams{}), std::invalid_argument);
  uav::UavParams u;
  u.mass_kg = 0.0;
  EXPECT_THROW(LandingMpc(MpcParams{}, u), std::invalid_argument);
}

TEST(LandingMpc, UnconstrainedOptimumEqualsKktSolve) {
  const MpcParams params;
  LandingMpc mpc(params, uav::UavParams{});
  math::Vector12 x0 = math::Vector12::Zero();
  x0(idx::kVx) = 0.02;
  math::Vector12 r = math::Vector12::Zero();
  r.head<3>() << 0.05, -0.03, 0.04;
  const Refs refs = constant_reference(r);
  const Eigen::Vector4d u_prev = Eigen::Vector4d::Constant(mpc.u_hover());
  const WeightSet w = WeightSet::flare_table4();
  const double d = 0.3;
  const MpcResult res = mpc.solve(0.0, x0, u_prev, refs, w, d, true);
  ASSERT_EQ(res.status, MpcStatus::kSolved);
  EXPECT_LT(res.max_slack, 1e-12);

  VectorZ z0 = VectorZ::Zero();
  z0.head<12>() = x0;
  VectorY ref;
  for (int k = 0; k < kHorizon; ++k) ref.segment<12>(12 * k) = r;
  const VectorDu du_kkt = test::kkt_optimum(mpc.condensed().model(), z0, ref, w.at(d),
                                            params.terminal_weight, params.r_du);
  // The optimum is interior: no input bound is active, so it is the KKT point.
  ASSERT_LT(du_kkt.lpNorm<Eigen::Infinity>(), 0.5 * params.du_max);
  for (int k = 0; k < kHorizon; ++k) {
    EXPECT_LT((res.du[static_cast<std::size_t>(k)] - du_kkt.segment<4>(4 * k)).norm(),
              1e-7 * du_kkt.norm())
        << "stage " << k;
  }
  EXPECT_NEAR(res.trajectory.samples[0].t, 0.0, 0.0);
  EXPECT_NEAR(res.trajectory.samples[kHorizon - 1].t, (kHorizon - 1) * kStepS, 1e-12);
}

TEST(LandingMpc, TrajectoriesSatisfyTheBoundsOnRandomProblems) {
  // Cold starts (reset) far from the reference: many active bounds, a few hundred
  // iterations each.
  MpcParams params;
  params.max_iterations = 5000;
  params.realtime_iterations = params.max_iterations;
  LandingMpc mpc(params, uav::UavParams{});
  const StateBounds& b = params.bounds;
  const double tol = 1e-6;
  std::mt19937 rng(2024);
  int softened = 0;
  for (int trial = 0; trial < 60; ++trial) {
    mpc.reset();
    math::Vector12 x0;
    x0 << uniform(rng, -5, 5), uniform(rng, -5, 5), uniform(rng, 2, 10), uniform(rng, -0.35, 0.35),
        uniform(rng, -0.35, 0.35), uniform(rng, -3.1, 3.1), uniform(rng, -4, 4),
        uniform(rng, -4, 4), uniform(rng, -2, 2), uniform(rng, -1, 1), uniform(rng, -1, 1),
        uniform(rng, -1, 1);
    Refs refs;
    math::Vector12 r;
    r << x0(0) + uniform(rng, -6, 6), x0(1) + uniform(rng, -6, 6), x0(2) + uniform(rng, -4, 4),
        uniform(rng, -0.3, 0.3), uniform(rng, -0.3, 0.3), uniform(rng, -3.1, 3.1),
        uniform(rng, -3, 3), uniform(rng, -3, 3), uniform(rng, -1.5, 1.5), uniform(rng, -0.5, 0.5),
        uniform(rng, -0.5, 0.5), uniform(rng, -0.5, 0.5);
    for (int k = 0; k < kHorizon; ++k) {
      refs[static_cast<std::size_t>(k)] = r;
      refs[static_cast<std::size_t>(k)](idx::kX) += 0.1 * k * r(idx::kVx);
    }
    const Eigen::Vector4d u_prev =
        Eigen::Vector4d::Constant(mpc.u_hover()) + 0.1 * Eigen::Vector4d::Random();
    const MpcResult res = mpc.solve(1.0, x0, u_prev, refs, WeightSet::flare_table4(),
                                    uniform(rng, 0.0, 2.0), trial % 2 == 0);
    ASSERT_EQ(res.status, MpcStatus::kSolved)
        << "trial " << trial << " " << to_string(res.qp_status);
    softened += res.max_slack > 1e-9 ? 1 : 0;
    Eigen::Vector4d u = u_prev;
    for (int k = 0; k < kHorizon; ++k) {
      const TrajectorySample& s = res.trajectory.samples[static_cast<std::size_t>(k)];
      EXPECT_LE(std::abs(s.euler.x()), b.max_tilt_rad + tol) << trial << " " << k;
      EXPECT_LE(std::abs(s.euler.y()), b.max_tilt_rad + tol) << trial << " " << k;
      EXPECT_LE(std::abs(s.v_w.x()), b.max_horizontal_speed_mps + tol);
      EXPECT_LE(std::abs(s.v_w.y()), b.max_horizontal_speed_mps + tol);
      EXPECT_LE(std::abs(s.v_w.z()), b.max_vertical_speed_mps + tol);
      EXPECT_LE(s.euler_rate.cwiseAbs().maxCoeff(), b.max_euler_rate_radps + tol);
      const Eigen::Vector4d du = res.du[static_cast<std::size_t>(k)];
      EXPECT_LE(du.cwiseAbs().maxCoeff(), params.du_max + 1e-9);
      u += du;
      EXPECT_GE(u.minCoeff(), mpc.u_min() - 1e-9);
      EXPECT_LE(u.maxCoeff(), 1.0 + 1e-9);
    }
    EXPECT_LT((res.u_first - u_prev - res.du[0]).norm(), 1e-12);
  }
  // These initial states are within the bounds and can be kept there.
  EXPECT_EQ(softened, 0);
}

TEST(LandingMpc, InitialStateOutsideTheBoundsIsSoftenedNotInfeasible) {
  const MpcParams params;
  LandingMpc mpc(params, uav::UavParams{});
  math::Vector12 x0 = math::Vector12::Zero();
  x0(idx::kZ) = 5.0;
  x0(idx::kVz) = -6.0;       // beyond |vz| <= 4
  x0(idx::kRollRate) = 3.0;  // beyond 2 rad/s
  const Refs refs = constant_reference(math::Vector12::Zero());
  const MpcResult res = mpc.solve(0.0, x0, Eigen::Vector4d::Constant(mpc.u_hover()), refs,
                                  WeightSet::descent_table4(), 5.0, false);
  ASSERT_EQ(res.status, MpcStatus::kSolved) << to_string(res.qp_status);
  EXPECT_GT(res.max_slack, 0.0);
  // The plan brings the vertical speed back towards the bound.
  EXPECT_LT(std::abs(res.trajectory.samples[kHorizon - 1].v_w.z()), 6.0);
}

TEST(LandingMpc, SolverTroubleGivesStatusAndFallback) {
  const Refs far =
      constant_reference((math::Vector12() << 4, -3, 9, 0, 0, 0.5, 0, 0, 0, 0, 0, 0).finished());
  math::Vector12 x0 = math::Vector12::Zero();
  x0(idx::kZ) = 5.0;
  {
    // Iteration cap: no previous plan, so the fallback holds u_prev.
    MpcParams p;
    p.max_iterations = 1;
    LandingMpc mpc(p, uav::UavParams{});
    const Eigen::Vector4d u_prev = Eigen::Vector4d::Constant(mpc.u_hover());
    const MpcResult res = mpc.solve(0.0, x0, u_prev, far, WeightSet::flare_table4(), 0.0, true);
    EXPECT_EQ(res.status, MpcStatus::kFallback);
    EXPECT_EQ(res.qp_status, QpStatus::kIterationLimit);
    ASSERT_EQ(res.trajectory.size, kHorizon);
    EXPECT_LT((res.u_first - u_prev).norm(), 1e-15);
    for (const auto& s : res.trajectory.samples) EXPECT_TRUE(s.p_w.allFinite());
  }
  {
    // A good solve, then a QP with an overflowing Hessian: the previous plan, shifted.
    LandingMpc mpc(test::uncapped_params(), uav::UavParams{});
    const Eigen::Vector4d u_prev = Eigen::Vector4d::Constant(mpc.u_hover());
    const MpcResult good = mpc.solve(0.0, x0, u_prev, far, WeightSet::flare_table4(), 1.0, true);
    ASSERT_EQ(good.status, MpcStatus::kSolved);
    WeightSet broken = WeightSet::flare_table4();
    broken.q[0].base = 1e308;
    const MpcResult res = mpc.solve(0.1, x0, good.u_first, far, broken, 1.0, true);
    EXPECT_EQ(res.status, MpcStatus::kFallback);
    EXPECT_NE(res.qp_status, QpStatus::kSolved);
    ASSERT_EQ(res.trajectory.size, kHorizon);
    for (int k = 0; k + 1 < kHorizon; ++k) {
      EXPECT_LT(
          (res.du[static_cast<std::size_t>(k)] - good.du[static_cast<std::size_t>(k + 1)]).norm(),
          1e-12);
    }
    EXPECT_EQ(res.du[kHorizon - 1].norm(), 0.0);
    // And it recovers on the next good problem.
    EXPECT_EQ(mpc.solve(0.2, x0, res.u_first, far, WeightSet::flare_table4(), 1.0, true).status,
              MpcStatus::kSolved);
  }
  {
    // NaN inputs: explicit status, no trajectory, no throw.
    LandingMpc mpc(test::uncapped_params(), uav::UavParams{});
    const Eigen::Vector4d u_prev = Eigen::Vector4d::Constant(mpc.u_hover());
    const double nan = std::numeric_limits<double>::quiet_NaN();
    math::Vector12 bad = x0;
    bad(idx::kVy) = nan;
    MpcResult res = mpc.solve(0.0, bad, u_prev, far, WeightSet::flare_table4(), 1.0, true);
    EXPECT_EQ(res.status, MpcStatus::kInvalidInput);
    EXPECT_FALSE(res.trajectory.valid());
    EXPECT_LT((res.u_first - u_prev).norm(), 1e-15);
    Refs bad_refs = far;
    bad_refs[7](idx::kPitch) = nan;
    res = mpc.solve(0.0, x0, u_prev, bad_refs, WeightSet::flare_table4(), 1.0, true);
    EXPECT_EQ(res.status, MpcStatus::kInvalidInput);
    res = mpc.solve(0.0, x0, u_prev, far, WeightSet::flare_table4(), nan, true);
    EXPECT_EQ(res.status, MpcStatus::kInvalidInput);
  }
}

math::Vector12 rotate_state(const math::Vector12& x, double yaw) {
  const Eigen::Matrix3d R = math::rot_z(yaw);
  math::Vector12 y = x;
  y.segment<3>(idx::kX) = R * x.segment<3>(idx::kX);
  y.segment<3>(idx::kVx) = R * x.segment<3>(idx::kVx);
  y(idx::kYaw) += yaw;
  return y;
}

TEST(LandingMpc, YawFrameIsConsistent) {
  LandingMpc a(test::uncapped_params(), uav::UavParams{});
  LandingMpc b(test::uncapped_params(), uav::UavParams{});
  math::Vector12 x0;
  x0 << 1.0, 2.0, 6.0, 0.05, -0.04, 0.0, 0.8, -0.5, -0.3, 0.1, 0.05, -0.1;
  Refs refs;
  for (int k = 0; k < kHorizon; ++k) {
    math::Vector12 r = math::Vector12::Zero();
    r.head<3>() << 2.0 + 0.1 * k, 1.5, 5.0 - 0.05 * k;
    r.segment<3>(idx::kRoll) << 0.1, -0.05, 0.3;
    r.segment<3>(idx::kVx) << 1.0, 0.0, -0.5;
    refs[static_cast<std::size_t>(k)] = r;
  }
  const double yaw = 1.0;
  Refs refs_b;
  for (int k = 0; k < kHorizon; ++k) {
    refs_b[static_cast<std::size_t>(k)] = rotate_state(refs[static_cast<std::size_t>(k)], yaw);
  }
  const Eigen::Vector4d u_prev = Eigen::Vector4d::Constant(a.u_hover());
  const WeightSet w = WeightSet::flare_table4();
  const MpcResult ra = a.solve(0.0, x0, u_prev, refs, w, 0.4, false);
  const MpcResult rb = b.solve(0.0, rotate_state(x0, yaw), u_prev, refs_b, w, 0.4, false);
  ASSERT_EQ(ra.status, MpcStatus::kSolved);
  ASSERT_EQ(rb.status, MpcStatus::kSolved);
  const Eigen::Matrix3d R = math::rot_z(yaw);
  for (int k = 0; k < kHorizon; ++k) {
    const auto& sa = ra.trajectory.samples[static_cast<std::size_t>(k)];
    const auto& sb = rb.trajectory.samples[static_cast<std::size_t>(k)];
    EXPECT_LT((R * sa.p_w - sb.p_w).norm(), 1e-7) << k;
    EXPECT_LT((R * sa.v_w - sb.v_w).norm(), 1e-7) << k;
    EXPECT_LT((R * sa.a_w - sb.a_w).norm(), 1e-6) << k;
    EXPECT_LT((sa.euler + Eigen::Vector3d(0, 0, yaw) - sb.euler).norm(), 1e-8) << k;
    EXPECT_LT((sa.euler_rate - sb.euler_rate).norm(), 1e-8) << k;
    EXPECT_NEAR(sa.heading + yaw, sb.heading, 1e-8);
    EXPECT_LT((ra.du[static_cast<std::size_t>(k)] - rb.du[static_cast<std::size_t>(k)]).norm(),
              1e-8);
  }
}

TEST(LandingMpc, YawReferenceAcrossPiIsReachedTheShortWay) {
  LandingMpc mpc(test::uncapped_params(), uav::UavParams{});
  math::Vector12 x0 = math::Vector12::Zero();
  x0(idx::kZ) = 5.0;
  x0(idx::kYaw) = 3.0;
  math::Vector12 r = x0;
  r(idx::kYaw) = -3.0;  // 3.283 unwrapped: +0.283 rad away
  const MpcResult res = mpc.solve(0.0, x0, Eigen::Vector4d::Constant(mpc.u_hover()),
                                  constant_reference(r), WeightSet::flare_table4(), 2.0, true);
  ASSERT_EQ(res.status, MpcStatus::kSolved);
  const double h_end = res.trajectory.samples[kHorizon - 1].heading;
  EXPECT_GT(h_end, 3.05);
  EXPECT_LT(h_end, 3.0 + 0.2832 + 0.05);
}

TEST(LandingMpc, ClosedLoopOnItsOwnModelConvergesAndWarmStartHelps) {
  auto run = [](bool warm, int& iterations) {
    LandingMpc mpc(test::uncapped_params(), uav::UavParams{});
    const auto& m = mpc.model();
    math::Vector12 x = math::Vector12::Zero();
    x(idx::kZ) = 5.0;
    math::Vector12 r = math::Vector12::Zero();
    r.head<3>() << 3.0, -2.0, 4.0;
    r(idx::kYaw) = 0.5;
    const Refs refs = constant_reference(r);
    Eigen::Vector4d u = Eigen::Vector4d::Constant(mpc.u_hover());
    // Table 4's vz weight (3000 against 40 on z) makes height changes slow unless the
    // reference carries a vz; this test uses a plain set-point weighting instead.
    WeightSet w = WeightSet::descent_table4();
    w.q[idx::kVz].base = 1.0;
    iterations = 0;
    for (int c = 0; c < 80; ++c) {
      if (!warm) mpc.reset();
      const MpcResult res = mpc.solve(0.1 * c, x, u, refs, w, 4.0, true);
      EXPECT_EQ(res.status, MpcStatus::kSolved);
      iterations += res.iterations;
      u = res.u_first;
      // The plant is the MPC's own model in the yaw frame of x.
      const double psi = x(idx::kYaw);
      const Eigen::Matrix3d Rz = math::rot_z(psi);
      math::Vector12 xy = x;
      xy.segment<3>(idx::kX).setZero();
      xy(idx::kYaw) = 0.0;
      xy.segment<3>(idx::kVx) = Rz.transpose() * x.segment<3>(idx::kVx);
      const math::Vector12 xn = m.Ad * xy + m.Bd * (u.array() - mpc.u_hover()).matrix();
      math::Vector12 next = xn;
      next.segment<3>(idx::kX) = x.segment<3>(idx::kX) + Rz * xn.segment<3>(idx::kX);
      next.segment<3>(idx::kVx) = Rz * xn.segment<3>(idx::kVx);
      next(idx::kYaw) = psi + xn(idx::kYaw);
      x = next;
    }
    return (x - r).norm();
  };
  int it_warm = 0, it_cold = 0;
  EXPECT_LT(run(true, it_warm), 0.02);
  EXPECT_LT(run(false, it_cold), 0.02);
  EXPECT_LE(it_warm, it_cold);
}

TEST(LandingMpc, WarmStartMovesByTheStagesThatPassed) {
  // A far set point with many active bounds, re-solved unchanged 0.02 s later (the 50 Hz
  // FOLLOW rate: no stage has passed). Unshifted, the kept set is this problem's own
  // optimal set; shifted by a stage every call, as before, the re-solve started 0.8 stage
  // off.
  LandingMpc mpc(test::uncapped_params(), uav::UavParams{});
  math::Vector12 x = math::Vector12::Zero();
  x(idx::kZ) = 5.0;
  math::Vector12 r = math::Vector12::Zero();
  r.head<3>() << 30.0, -20.0, 12.0;
  const Refs refs = constant_reference(r);
  const Eigen::Vector4d u = Eigen::Vector4d::Constant(mpc.u_hover());
  const WeightSet w = WeightSet::descent_table4();
  const MpcResult cold = mpc.solve(0.0, x, u, refs, w, 4.0, true);
  ASSERT_EQ(cold.status, MpcStatus::kSolved);
  const MpcResult same_stage = mpc.solve(0.02, x, u, refs, w, 4.0, true);
  ASSERT_EQ(same_stage.status, MpcStatus::kSolved);
  std::printf("iterations: cold %d, re-solve after 0.02 s %d\n", cold.iterations,
              same_stage.iterations);
  EXPECT_GT(cold.iterations, 20);
  EXPECT_LE(same_stage.iterations, 2);
  EXPECT_NEAR(same_stage.objective, cold.objective, 1e-6 * std::abs(cold.objective));
}

TEST(LandingMpc, ACappedColdStartGoesOnAndFallsBackAtMostTheAllowedCyclesInARow) {
  // The real-time cap (MpcParams::realtime_iterations): a cold start that needs more stops
  // at the cap with the fallback plan, the next solve goes on from where it stopped, and
  // after max_capped_in_row capped solves one runs to max_iterations, so the fallback is
  // flown for a bounded number of cycles however hard the problem is.
  math::Vector12 x = math::Vector12::Zero();
  x(idx::kZ) = 5.0;
  math::Vector12 r = math::Vector12::Zero();
  r.head<3>() << 30.0, -20.0, 12.0;
  const Refs refs = constant_reference(r);
  const WeightSet w = WeightSet::descent_table4();
  MpcParams uncapped;
  uncapped.realtime_iterations = uncapped.max_iterations;
  LandingMpc reference(uncapped, uav::UavParams{});
  const Eigen::Vector4d u = Eigen::Vector4d::Constant(reference.u_hover());
  const MpcResult full = reference.solve(0.0, x, u, refs, w, 4.0, true);
  ASSERT_EQ(full.status, MpcStatus::kSolved);
  ASSERT_GT(full.iterations, 30);

  MpcParams p;
  p.realtime_iterations = full.iterations / 4;
  p.max_capped_in_row = 2;
  LandingMpc mpc(p, uav::UavParams{});
  std::vector<MpcResult> runs;
  for (int i = 0; i < 3; ++i) runs.push_back(mpc.solve(0.1 * i, x, u, refs, w, 4.0, true));
  std::printf("iterations: uncapped %d; capped at %d: %d, %d, then %d\n", full.iterations,
              p.realtime_iterations, runs[0].iterations, runs[1].iterations, runs[2].iterations);
  EXPECT_EQ(runs[0].status, MpcStatus::kFallback);
  EXPECT_EQ(runs[1].status, MpcStatus::kFallback);
  EXPECT_LE(runs[0].iterations, p.realtime_iterations);
  EXPECT_LE(runs[1].iterations, p.realtime_iterations);
  ASSERT_EQ(runs[2].status, MpcStatus::kSolved);  // the third may not stop at the cap
  // A cold start without a previous plan falls back to hover: u stays u_prev.
  for (const Eigen::Vector4d& du : runs[0].du) EXPECT_LT(du.cwiseAbs().maxCoeff(), 1e-12);
  // The capped solves made progress: the third needs fewer than a cold start would.
  EXPECT_LT(runs[2].iterations, full.iterations);
}

TEST(LandingMpc, TheFallbackMovesThePreviousPlanByTheStagesThatPassed) {
  // A solved plan, then fallbacks 0.02 s later (no stage passed: the same inputs) and 0.3 s
  // later (three stages: u'_k = u_(k+3)).
  math::Vector12 x = math::Vector12::Zero();
  x(idx::kZ) = 5.0;
  math::Vector12 r = math::Vector12::Zero();
  r.head<3>() << 3.0, -2.0, 6.0;
  const Refs refs = constant_reference(r);
  const WeightSet w = WeightSet::descent_table4();
  for (const double dt : {0.02, 0.3}) {
    // Every other solve runs to max_iterations: a cap of one iteration, one capped in a row.
    MpcParams p;
    p.realtime_iterations = 1;
    p.max_capped_in_row = 1;
    LandingMpc mpc(p, uav::UavParams{});
    const Eigen::Vector4d u0 = Eigen::Vector4d::Constant(mpc.u_hover());
    ASSERT_EQ(mpc.solve(-0.1, x, u0, refs, w, 4.0, true).status, MpcStatus::kFallback);
    const MpcResult solved = mpc.solve(0.0, x, u0, refs, w, 4.0, true);
    ASSERT_EQ(solved.status, MpcStatus::kSolved);
    std::array<Eigen::Vector4d, kHorizon> u_plan{};
    Eigen::Vector4d u = u0;
    for (int k = 0; k < kHorizon; ++k) {
      u += solved.du[static_cast<std::size_t>(k)];
      u_plan[static_cast<std::size_t>(k)] = u;
    }
    // A far set point needs more than the one iteration the next solve may take.
    math::Vector12 r2 = r;
    r2.head<3>() << -30.0, 25.0, 14.0;
    const MpcResult fb = mpc.solve(dt, x, u_plan[0], constant_reference(r2), w, 4.0, true);
    ASSERT_EQ(fb.status, MpcStatus::kFallback);
    const int s = static_cast<int>(std::lround(dt / kStepS));
    Eigen::Vector4d uf = u_plan[0];
    for (int k = 0; k + s < kHorizon; ++k) {
      uf += fb.du[static_cast<std::size_t>(k)];
      EXPECT_LT((uf - u_plan[static_cast<std::size_t>(k + s)]).cwiseAbs().maxCoeff(), 1e-12)
          << "dt " << dt << " stage " << k;
    }
  }
}

TEST(LandingMpc, AKnownDisturbanceIsRejectedWithoutOffset) {
  // The plant is the MPC's own model plus a constant external acceleration d (a wind's drag
  // on the UAV); the MPC told d (set_disturbance, offset-free MPC) holds the set-point,
  // the one not told settles away from it. The plan stays kinematic: at the set-point its
  // a_w is zero (the rotors' share, a_w - d, cancels d; the host's SE(3) subtracts d).
  const Eigen::Vector3d d_w(1.5, -0.8, 0.3);
  auto run = [&](bool told, Eigen::Vector3d& a_rotor) {
    LandingMpc mpc(test::uncapped_params(), uav::UavParams{});
    const auto& m = mpc.model();
    Eigen::Matrix<double, math::kNx, 3> Ec = Eigen::Matrix<double, math::kNx, 3>::Zero();
    Ec.block<3, 3>(idx::kVx, 0).setIdentity();
    Eigen::Matrix<double, math::kNx, math::kNx> Ad;
    Eigen::Matrix<double, math::kNx, 3> Ed;
    math::discretize_zoh<math::kNx, 3>(mpc.linearisation().Ac, Ec, kStepS, Ad, Ed);
    if (told) mpc.set_disturbance(d_w);
    math::Vector12 x = math::Vector12::Zero();
    x(idx::kZ) = 5.0;
    x(idx::kYaw) = 0.7;  // the disturbance is in W, the model in the yaw frame
    math::Vector12 r = x;
    const Refs refs = constant_reference(r);
    Eigen::Vector4d u = Eigen::Vector4d::Constant(mpc.u_hover());
    WeightSet w = WeightSet::descent_table4();
    w.q[idx::kVz].base = 1.0;
    for (int c = 0; c < 150; ++c) {
      const MpcResult res = mpc.solve(0.1 * c, x, u, refs, w, 4.0, true);
      EXPECT_EQ(res.status, MpcStatus::kSolved);
      u = res.u_first;
      a_rotor = res.trajectory.samples[0].a_w;
      const Eigen::Matrix3d Rz = math::rot_z(x(idx::kYaw));
      math::Vector12 xy = x;
      xy.segment<3>(idx::kX).setZero();
      xy(idx::kYaw) = 0.0;
      xy.segment<3>(idx::kVx) = Rz.transpose() * x.segment<3>(idx::kVx);
      const math::Vector12 xn =
          m.Ad * xy + m.Bd * (u.array() - mpc.u_hover()).matrix() + Ed * (Rz.transpose() * d_w);
      math::Vector12 next = xn;
      next.segment<3>(idx::kX) = x.segment<3>(idx::kX) + Rz * xn.segment<3>(idx::kX);
      next.segment<3>(idx::kVx) = Rz * xn.segment<3>(idx::kVx);
      next(idx::kYaw) = x(idx::kYaw) + xn(idx::kYaw);
      x = next;
    }
    return (x.segment<3>(idx::kX) - r.segment<3>(idx::kX)).norm();
  };
  Eigen::Vector3d a_told, a_blind;
  const double err_told = run(true, a_told);
  const double err_blind = run(false, a_blind);
  EXPECT_LT(err_told, 0.02);
  EXPECT_GT(err_blind, 0.1);
  EXPECT_LT(a_told.norm(), 0.05) << a_told.transpose();
}

}  // namespace
}  // namespace deckland::mpc
