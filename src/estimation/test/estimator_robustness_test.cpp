// Robustness of the estimator: a 5 s dropout, NaN/Inf and invalid measurements, outliers,
// gate lock-out recovery, and the latency handling (a late measurement has the same effect
// as the same measurement on time).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "test_support.hpp"

namespace deckland::estimation {
namespace {

using test::Harness;

double pos_trace(const UsvEstimator& e) {
  return e.P()(sidx::kX, sidx::kX) + e.P()(sidx::kY, sidx::kY) + e.P()(sidx::kZ, sidx::kZ);
}

double max_diff(const StateVector& a, const StateVector& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

TEST(EstimatorRobustness, SurvivesFiveSecondDropout) {
  Harness h(test::harness_params(), 7);
  double sq_before = 0.0;
  int n_before = 0;
  while (h.time() < 20.0 - 1e-9) {
    h.step();
    if (h.time() > 15.0 && h.step_count() % 5 == 0) {
      sq_before += std::pow(h.pad_error(), 2);
      ++n_before;
    }
  }
  const double rms_before = std::sqrt(sq_before / n_before);
  const double trace_start = pos_trace(h.est);
  double prev = trace_start;
  int checks = 0;
  while (h.time() < 25.0 - 1e-9) {
    h.step(false);  // no new measurements (those in flight still arrive)
    if (h.step_count() % 25 == 0 && h.time() > 20.5) {
      const double tr = pos_trace(h.est);
      EXPECT_GT(tr, prev) << "covariance must grow during the dropout, t = " << h.time();
      prev = tr;
      ++checks;
      EXPECT_TRUE(h.est.x().allFinite());
      EXPECT_TRUE(h.est.P().allFinite());
    }
  }
  EXPECT_GE(checks, 8);
  const double err_end_dropout = h.pad_error();
  EXPECT_GT(pos_trace(h.est), 10.0 * trace_start);
  double sq_after = 0.0;
  int n_after = 0;
  while (h.time() < 40.0 - 1e-9) {
    h.step();
    if (h.time() > 35.0 && h.step_count() % 5 == 0) {
      sq_after += std::pow(h.pad_error(), 2);
      ++n_after;
    }
  }
  const double rms_after = std::sqrt(sq_after / n_after);
  std::printf(
      "pad error: rms before %.3f m, end of dropout %.3f m, rms after %.3f m; "
      "position trace %.4f -> %.4f m^2\n",
      rms_before, err_end_dropout, rms_after, trace_start, prev);
  EXPECT_GT(err_end_dropout, rms_before);
  EXPECT_LT(rms_after, 2.0 * rms_before);
  EXPECT_LT(pos_trace(h.est), 2.0 * trace_start);
}

TEST(EstimatorRobustness, RejectsNanInfAndInvalidMeasurementsWithoutEffect) {
  Harness a(test::harness_params(), 11);
  Harness b(test::harness_params(), 11);  // twin that never sees the bad measurements
  for (int i = 0; i < 250; ++i) {
    a.step();
    b.step();
  }
  const double t = a.time();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  test::Noise n(1);
  UsvEstimator& e = a.est;

  auto gnss =
      test::make_gnss(t, 0.0, position(a.truth), Eigen::Vector3d::Zero(), test::diag3(1, 1, 2), n);
  auto g1 = gnss;
  g1.p_w_antenna.x() = nan;
  EXPECT_EQ(e.add(g1), AddResult::kNonFinite);
  auto g2 = gnss;
  g2.cov_p_w(1, 1) = inf;
  EXPECT_EQ(e.add(g2), AddResult::kBadCovariance);
  auto g3 = gnss;
  g3.cov_p_w(0, 1) = 0.5;  // not symmetric
  EXPECT_EQ(e.add(g3), AddResult::kBadCovariance);
  auto g4 = gnss;
  g4.cov_p_w = -g4.cov_p_w;  // not positive definite
  EXPECT_EQ(e.add(g4), AddResult::kBadCovariance);
  auto g5 = gnss;
  g5.valid = false;
  EXPECT_EQ(e.add(g5), AddResult::kInvalidFlag);
  auto g6 = gnss;
  g6.t_meas = nan;
  EXPECT_EQ(e.add(g6), AddResult::kNonFinite);
  auto g7 = gnss;
  g7.t_meas = t - 10.0;  // older than the history
  EXPECT_EQ(e.add(g7), AddResult::kTooOld);
  const ChannelCounters& c = e.counters(Channel::kGnssPosition);
  EXPECT_EQ(c.nonfinite, 2u);
  EXPECT_EQ(c.bad_covariance, 3u);
  EXPECT_EQ(c.invalid_flag, 1u);
  EXPECT_EQ(c.too_old, 1u);

  Eigen::Matrix<double, 6, 6> ct = Eigen::Matrix<double, 6, 6>::Identity() * 1e-2;
  auto tag = test::make_tag(t, 0.0, a.pad_true(), euler(a.truth), ct, n);
  tag.R_w_pad(0, 0) = nan;
  EXPECT_EQ(e.add(tag), AddResult::kNonFinite);
  auto uv = test::make_uvdar(t, 0.0, a.pad_true(), 0.0, test::diag3(0.3, 0.3, 0.3), 0.01, n);
  uv.p_w_pad.z() = inf;
  EXPECT_EQ(e.add(uv), AddResult::kNonFinite);
  auto imu = test::make_imu(t, 0.0, euler(a.truth), Eigen::Vector3d::Zero(),
                            test::diag3(0.01, 0.01, 0.01), test::diag3(0.01, 0.01, 0.01), n);
  imu.euler_w_b.setConstant(nan);
  imu.omega_b.setConstant(nan);
  EXPECT_EQ(e.add(imu), AddResult::kNonFinite);
  e.advance_to(nan);  // ignored

  for (int i = 0; i < 250; ++i) {
    a.step();
    b.step();
  }
  EXPECT_TRUE(a.est.x().allFinite());
  EXPECT_LT(max_diff(a.est.x(), b.est.x()), 1e-12);
  EXPECT_LT((a.est.P() - b.est.P()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT(a.pad_error(), 0.3);
}

TEST(EstimatorRobustness, PartlyInvalidImuSampleUsesTheValidPart) {
  Harness a(test::harness_params(), 12);
  for (int i = 0; i < 100; ++i) a.step();
  test::Noise n(2);
  auto imu = test::make_imu(a.time(), 0.0, euler(a.truth), Eigen::Vector3d::Zero(),
                            test::diag3(0.01, 0.01, 0.01), test::diag3(0.01, 0.01, 0.01), n);
  imu.omega_b.y() = std::numeric_limits<double>::quiet_NaN();
  const auto before = a.est.counters(Channel::kImuAttitude).accepted;
  EXPECT_EQ(a.est.add(imu), AddResult::kQueued);
  EXPECT_EQ(a.est.counters(Channel::kImuRate).nonfinite, 1u);
  a.est.advance_to(a.time() + 0.01);
  EXPECT_EQ(a.est.counters(Channel::kImuAttitude).accepted, before + 1);
  EXPECT_TRUE(a.est.x().allFinite());
}

TEST(EstimatorRobustness, RepeatedImuSampleIsRejectedNotUsed) {
  // A hung AHRS driver resends its last sample with new stamps (sim/faults.hpp
  // usv_imu_frozen): the repeat is rejected with its own status and never updates the
  // filter; the next real sample is used again.
  Harness a(test::harness_params(), 14);
  for (int i = 0; i < 100; ++i) a.step();
  test::Noise n(4);
  auto imu = test::make_imu(a.time(), 0.0, euler(a.truth), Eigen::Vector3d::Zero(),
                            test::diag3(0.01, 0.01, 0.01), test::diag3(0.01, 0.01, 0.01), n);
  EXPECT_EQ(a.est.add(imu), AddResult::kQueued);
  const auto accepted = a.est.counters(Channel::kImuAttitude).accepted;
  auto stale = imu;
  stale.t_meas += 0.01;
  stale.t_arrival += 0.01;
  EXPECT_EQ(a.est.add(stale), AddResult::kRepeated);
  EXPECT_EQ(a.est.counters(Channel::kImuAttitude).repeated, 1u);
  EXPECT_EQ(a.est.counters(Channel::kImuRate).repeated, 1u);
  a.est.advance_to(a.time() + 0.02);
  EXPECT_EQ(a.est.counters(Channel::kImuAttitude).accepted, accepted + 1);  // the first only
  auto fresh = stale;
  fresh.t_meas += 0.01;
  fresh.omega_b.x() += 1e-6;  // one value differs: a real sample
  EXPECT_EQ(a.est.add(fresh), AddResult::kQueued);
}

TEST(EstimatorRobustness, OutlierIsGatedAndHasNoEffect) {
  Harness a(test::harness_params(), 13);
  Harness b(test::harness_params(), 13);
  for (int i = 0; i < 300; ++i) {
    a.step();
    b.step();
  }
  test::Noise n(3);
  auto g = test::make_gnss(a.time(), 0.0, position(a.truth) + Eigen::Vector3d(40, 0, 0),
                           Eigen::Vector3d::Zero(), test::diag3(1, 1, 2), n);
  const auto gated = a.est.counters(Channel::kGnssPosition).gated;
  EXPECT_EQ(a.est.add(g), AddResult::kQueued);
  for (int i = 0; i < 50; ++i) {
    a.step();
    b.step();
  }
  EXPECT_EQ(a.est.counters(Channel::kGnssPosition).gated, gated + 1);
  EXPECT_GT(a.est.last_nis(Channel::kGnssPosition), 0.0);
  EXPECT_LT(max_diff(a.est.x(), b.est.x()), 1e-12);
}

TEST(EstimatorRobustness, RecoversFromGateLockOut) {
  // Start 30 m off with a (wrongly) confident covariance: every measurement fails the gate
  // until the lock-out forces one through with an inflated covariance.
  Harness h(test::harness_params(), 17);
  StateVector x0 = h.truth;
  x0(sidx::kX) += 30.0;
  StateMatrix P0 = h.est.initial_covariance();
  P0(sidx::kX, sidx::kX) = 1e-4;
  h.est.initialize(0.0, x0, P0);
  for (int i = 0; i < 500; ++i) h.step();
  EXPECT_GE(
      h.est.counters(Channel::kTagPose).forced + h.est.counters(Channel::kGnssPosition).forced, 1u);
  EXPECT_LT(h.pad_error(), 0.3);
}

TEST(EstimatorLatency, LateMeasurementHasTheEffectOfAnOnTimeOne) {
  const UsvEstimatorParams p = test::harness_params();
  Harness on_time(p, 21);
  Harness late(p, 21);
  Harness without(p, 21);
  for (Harness* h : {&on_time, &late, &without}) h->tag_on = false;  // GNSS + IMU only
  for (int i = 0; i < 250; ++i) {
    on_time.step();
    late.step();
    without.step();
  }
  // One AprilTag fix at t1, delivered at t1 (on time) or 0.3 s later.
  const double t1 = on_time.time();
  test::Noise n(5);
  Eigen::Matrix<double, 6, 6> c = Eigen::Matrix<double, 6, 6>::Zero();
  c.topLeftCorner<3, 3>() = test::diag3(0.05, 0.05, 0.05);
  c.bottomRightCorner<3, 3>() = test::diag3(0.02, 0.02, 0.02);
  const auto tag = test::make_tag(t1, 0.0, on_time.pad_true(), euler(on_time.truth), c, n);
  EXPECT_EQ(on_time.est.add(tag), AddResult::kQueued);
  on_time.est.advance_to(t1);
  const double err_on_time_t1 = on_time.pad_error();
  const double err_without_t1 = without.pad_error();
  for (int i = 0; i < 15; ++i) {
    on_time.step();
    late.step();
    without.step();
  }
  auto tag_late = tag;
  tag_late.t_arrival = t1 + 0.3;
  EXPECT_EQ(late.est.add(tag_late), AddResult::kQueued);
  late.est.advance_to(late.time());
  EXPECT_NEAR(late.est.time(), on_time.est.time(), 1e-12);
  // Same posterior as the on-time run, to rounding.
  EXPECT_LT(max_diff(late.est.x(), on_time.est.x()), 1e-9);
  EXPECT_LT((late.est.P() - on_time.est.P()).cwiseAbs().maxCoeff(), 1e-9);
  // And the fix helped.
  std::printf("pad error at t1: with the fix %.3f m, without %.3f m; 0.3 s later: %.3f vs %.3f m\n",
              err_on_time_t1, err_without_t1, late.pad_error(), without.pad_error());
  EXPECT_LT(err_on_time_t1, 0.5 * err_without_t1);
  EXPECT_LT(pos_trace(late.est), 0.5 * pos_trace(without.est));
}

TEST(EstimatorLatency, DelayedStreamsConvergeToTheOnTimeResult) {
  // All sensors late (IMU 0.1 s, GNSS 0.2 s, tag 0.06 s, UVDAR 0.1 s) vs all on time: once
  // everything has arrived, the posteriors agree.
  const UsvEstimatorParams p = test::harness_params();
  Harness on_time(p, 31, 0.0);
  Harness late(p, 31, 1.0);
  for (int i = 0; i < 500; ++i) {
    on_time.step();
    late.step();
  }
  for (int i = 0; i < 15; ++i) {  // 0.3 s without new measurements: the late ones arrive
    on_time.step(false);
    late.step(false);
  }
  EXPECT_LT(max_diff(late.est.x(), on_time.est.x()), 1e-8);
  EXPECT_LT((late.est.P() - on_time.est.P()).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(EstimatorParams, RejectsInvalidParameters) {
  UsvEstimatorParams p;
  p.dt_s = 0.0;
  EXPECT_THROW(UsvEstimator{p}, std::invalid_argument);
  p = UsvEstimatorParams{};
  p.gate_probability = 1.0;
  EXPECT_THROW(UsvEstimator{p}, std::invalid_argument);
  p = UsvEstimatorParams{};
  p.r_b_pad.x() = std::nan("");
  EXPECT_THROW(UsvEstimator{p}, std::invalid_argument);
  p = UsvEstimatorParams{};
  p.model.roll.omega_n_radps = -1.0;
  EXPECT_THROW(UsvEstimator{p}, std::invalid_argument);
}

TEST(EstimatorInit, AutoInitialisesAtFirstGnssFix) {
  UsvEstimator e;
  test::Noise n(4);
  // A fix before any IMU attitude does not start the filter (its heading would be a guess).
  auto g0 = test::make_gnss(-0.1, 0.0, Eigen::Vector3d(100, 50, 3), Eigen::Vector3d::Zero(),
                            test::diag3(1, 1, 2), n);
  EXPECT_EQ(e.add(g0), AddResult::kNotInitialized);
  EXPECT_FALSE(e.initialized());
  auto imu = test::make_imu(0.0, 0.0, Eigen::Vector3d(0.05, -0.02, 1.0), Eigen::Vector3d::Zero(),
                            test::diag3(0.01, 0.01, 0.01), test::diag3(0.01, 0.01, 0.01), n);
  EXPECT_EQ(e.add(imu), AddResult::kNotInitialized);
  EXPECT_FALSE(e.initialized());
  auto g = test::make_gnss(0.1, 0.0, Eigen::Vector3d(100, 50, 3), Eigen::Vector3d::Zero(),
                           test::diag3(1, 1, 2), n);
  e.add(g);
  ASSERT_TRUE(e.initialized());
  EXPECT_NEAR(e.x()(sidx::kX), g.p_w_antenna.x(), 1e-9);
  EXPECT_NEAR(e.x()(sidx::kYaw), imu.euler_w_b.z(), 1e-9);
  EXPECT_NEAR(e.x()(sidx::kZ), e.params().heave_equilibrium_m, 1e-12);
}

}  // namespace
}  // namespace deckland::estimation

namespace deckland::estimation {
namespace {

/// A range-finder return on the true deck plane, 0.3 m and -0.2 m from the pad centre.
sensing::DeckRangeMeasurement deck_hit(const test::Harness& h, double sigma, test::Noise& n) {
  const Eigen::Matrix3d R = math::rotation_from_euler(euler(h.truth));
  sensing::DeckRangeMeasurement m;
  m.t_meas = m.t_arrival = h.time();
  m.valid = true;
  m.p_w_hit = h.pad_true() + R * Eigen::Vector3d(0.3, -0.2, 0.0);
  m.p_w_hit.z() += sigma * n.normal();
  m.var_z_m2 = sigma * sigma;
  return m;
}

TEST(EstimatorDeckRange, RangeReturnsPinThePadHeightWithoutTheTag) {
  Harness a(test::harness_params(), 21);
  Harness b(test::harness_params(), 21);  // twin without the range finder
  for (int i = 0; i < 250; ++i) {
    a.step();
    b.step();
  }
  a.tag_on = b.tag_on = false;  // the tag is lost (the last metre)
  test::Noise n(5);
  double err_a = 0.0, err_b = 0.0;
  int count = 0;
  for (int i = 1; i <= 150; ++i) {
    a.step();
    b.step();
    if (i % 2 == 0) {
      EXPECT_EQ(a.est.add(deck_hit(a, 0.03, n)), AddResult::kQueued);
    }
    if (i % 5 == 0 && i > 50) {
      auto pad_z_error = [](const Harness& h) {
        const Eigen::Vector3d p_hat =
            position(h.est.x()) + math::rotation_from_euler(euler(h.est.x())) * h.params.r_b_pad;
        return std::abs(p_hat.z() - h.pad_true().z());
      };
      err_a += pad_z_error(a);
      err_b += pad_z_error(b);
      ++count;
    }
  }
  err_a /= count;
  err_b /= count;
  EXPECT_GT(a.est.counters(Channel::kDeckRange).accepted, 50u);
  std::printf("pad height error with range %.4f m, without %.4f m\n", err_a, err_b);
  // Measured 2026-12-22: 0.086 m with the range returns, 0.574 m without. Most of the 0.086
  // is the deck's slope over the hit point's 0.36 m offset times the horizontal error, which
  // grows without the tag as the harness's boat (sampled from the filter's own model) drifts.
  EXPECT_LT(err_a, 0.1);
  EXPECT_LT(err_a, 0.3 * err_b) << "range finder " << err_a << " m, without " << err_b << " m";
}

TEST(EstimatorDeckRange, BadReturnsAreRejectedWithAStatus) {
  Harness a(test::harness_params(), 22);
  for (int i = 0; i < 100; ++i) a.step();
  test::Noise n(6);
  auto m = deck_hit(a, 0.03, n);
  auto m1 = m;
  m1.p_w_hit.z() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(a.est.add(m1), AddResult::kNonFinite);
  auto m2 = m;
  m2.var_z_m2 = 0.0;
  EXPECT_EQ(a.est.add(m2), AddResult::kBadCovariance);
  auto m3 = m;
  m3.valid = false;
  EXPECT_EQ(a.est.add(m3), AddResult::kInvalidFlag);
  // A return from the water 1.3 m below the deck is gated, not fused.
  auto m4 = m;
  m4.p_w_hit.z() -= 1.3;
  const auto gated = a.est.counters(Channel::kDeckRange).gated;
  EXPECT_EQ(a.est.add(m4), AddResult::kQueued);
  for (int i = 0; i < 10; ++i) a.step();
  EXPECT_EQ(a.est.counters(Channel::kDeckRange).gated, gated + 1);
  EXPECT_TRUE(a.est.x().allFinite());
}

}  // namespace
}  // namespace deckland::estimation
