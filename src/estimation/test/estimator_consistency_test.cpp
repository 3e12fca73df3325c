// Consistency of the filter on a case whose truth is its own linear model (eq. 1-3): the
// truth is sampled from the discrete model with its process noise, the measurements from
// the measurement models with their noise, and the average NEES over Monte Carlo runs must
// lie in the two-sided 95% chi-square interval (Bar-Shalom, Li, Kirubarajan, "Estimation
// with Applications to Tracking and Navigation", §5.4.2).

#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include <algorithm>
#include <vector>

#include "deckland/estimation/chi_square.hpp"
#include "test_support.hpp"

namespace deckland::estimation {
namespace {

using test::Noise;

UsvEstimatorParams linear_case_params() {
  UsvEstimatorParams p;
  p.dt_s = 0.02;
  p.identify_frequencies = false;
  p.initial_frequencies = WaveFrequencies{{1.0, 1.3, 1.6}};
  p.r_b_pad = Eigen::Vector3d(0.3, -0.2, 1.0);
  return p;
}

struct Pending {
  double t_arrival;
  std::variant<sensing::UsvGnssMeasurement, sensing::UsvImuMeasurement,
               sensing::AprilTagMeasurement, sensing::UvdarMeasurement>
      m;
};

// One run: returns the NEES at every 0.5 s (from 0.5 s on).
std::vector<double> run_once(std::uint64_t seed, double duration, bool latency) {
  const UsvEstimatorParams params = linear_case_params();
  UsvEstimator est(params);
  Noise noise(seed);
  const StateMatrix P0 = est.initial_covariance();
  StateVector x_mean = StateVector::Zero();
  x_mean(sidx::kX) = 10.0;
  x_mean(sidx::kY) = -5.0;
  x_mean(sidx::kYaw) = 0.7;
  StateVector x_true = x_mean + noise.sample<kNs>(P0);
  est.initialize(0.0, x_mean, P0);
  const test::ModelSampler sampler(est.discrete_model());

  const Eigen::Matrix3d cov_gnss = test::diag3(1.0, 1.0, 2.0);
  const Eigen::Matrix3d cov_att = test::diag3(0.01, 0.01, 0.03);
  const Eigen::Matrix3d cov_rate = test::diag3(0.005, 0.005, 0.005);
  Eigen::Matrix<double, 6, 6> cov_tag = Eigen::Matrix<double, 6, 6>::Zero();
  cov_tag.topLeftCorner<3, 3>() = test::diag3(0.05, 0.05, 0.08);
  cov_tag.bottomRightCorner<3, 3>() = test::diag3(0.02, 0.02, 0.02);
  const Eigen::Matrix3d cov_uv = test::diag3(0.3, 0.3, 0.3);
  const double lat_imu = latency ? 0.1 : 0.0, lat_gnss = latency ? 0.2 : 0.0,
               lat_tag = latency ? 0.06 : 0.0, lat_uv = latency ? 0.1 : 0.0;

  std::vector<Pending> pending;
  std::vector<double> nees;
  const int steps = static_cast<int>(duration / params.dt_s + 0.5);
  for (int k = 1; k <= steps; ++k) {
    sampler.step(x_true, noise);
    const double t = k * params.dt_s;
    const math::EulerState cog = cog_of(x_true);
    const Eigen::Vector3d omega_b = math::body_rate_from_euler_rate(cog.euler, cog.euler_rate) +
                                    x_true.segment<3>(sidx::kGyroBias);
    const Eigen::Vector3d p_pad = cog.p_w + math::rotation_from_euler(cog.euler) * params.r_b_pad;
    // The AHRS heading carries its bias (a turn about W's z adds to the ZYX yaw).
    const Eigen::Vector3d euler_ahrs =
        cog.euler + Eigen::Vector3d(0.0, 0.0, x_true(sidx::kHeadingBias));
    pending.push_back(
        {t + lat_imu, test::make_imu(t, lat_imu, euler_ahrs, omega_b, cov_att, cov_rate, noise)});
    if (k % 10 == 0) {
      pending.push_back(
          {t + lat_gnss, test::make_gnss(t, lat_gnss, cog.p_w, x_true.segment<3>(sidx::kGnssBias),
                                         cov_gnss, noise)});
    }
    if (k % 5 == 0) {
      pending.push_back(
          {t + lat_tag, test::make_tag(t, lat_tag, p_pad, cog.euler, cov_tag, noise)});
    }
    if (k % 10 == 5) {
      pending.push_back(
          {t + lat_uv, test::make_uvdar(t, lat_uv, p_pad, cog.euler.z(), cov_uv, 0.01, noise)});
    }
    // Deliver what has arrived, then advance at 10 Hz (an application loop).
    auto it = std::stable_partition(pending.begin(), pending.end(),
                                    [&](const Pending& q) { return q.t_arrival > t + 1e-9; });
    for (auto j = it; j != pending.end(); ++j) {
      std::visit([&](const auto& m) { EXPECT_EQ(est.add(m), AddResult::kQueued); }, j->m);
    }
    pending.erase(it, pending.end());
    if (k % 5 == 0) {
      est.advance_to(t);
      EXPECT_NEAR(est.time(), t, 1e-9);
      if (k % 25 == 0) {
        StateVector e = x_true - est.x();
        e(sidx::kYaw) = math::wrap_angle(e(sidx::kYaw));
        const Eigen::LLT<StateMatrix> llt(est.P());
        EXPECT_EQ(llt.info(), Eigen::Success);
        nees.push_back(e.dot(llt.solve(e)));
      }
    }
  }
  return nees;
}

void check_consistency(bool latency) {
  // 48 runs: with 24 the checkpoint fraction of one seed set varied from 75 % to 100 %
  // between seed sets (the checkpoints of one run are correlated).
  const int runs = 48;
  const double duration = 20.0;
  std::vector<std::vector<double>> all;
  for (int r = 0; r < runs; ++r) all.push_back(run_once(1000 + r, duration, latency));
  const std::size_t nt = all[0].size();
  const double dof = static_cast<double>(runs) * kNs;
  const double lo = chi_square_quantile(0.025, dof) / runs;
  const double hi = chi_square_quantile(0.975, dof) / runs;
  int inside = 0;
  double mean_over_time = 0.0;
  for (std::size_t i = 0; i < nt; ++i) {
    double anees = 0.0;
    for (const auto& run : all) anees += run[i] / runs;
    inside += (anees >= lo && anees <= hi) ? 1 : 0;
    mean_over_time += anees / static_cast<double>(nt);
  }
  double final_anees = 0.0;
  for (const auto& run : all) final_anees += run.back() / runs;
  std::printf(
      "ANEES (n = %d): final %.2f, mean over time %.2f, 95%% interval [%.2f, %.2f], "
      "%d of %zu checkpoints inside\n",
      kNs, final_anees, mean_over_time, lo, hi, inside, nt);
  // The Monte Carlo average NEES, averaged again over the checkpoints, lies in the two-sided
  // 95% interval of the single-time average (averaging over correlated checkpoints only
  // shrinks its spread, so this interval is conservative; it is still +-8% of n, and a
  // filter whose covariance is 10% too small or too large leaves it).
  EXPECT_GE(mean_over_time, lo);
  EXPECT_LE(mean_over_time, hi);
  EXPECT_GE(inside, static_cast<int>(0.8 * static_cast<double>(nt)));
}

TEST(EstimatorConsistency, NeesWithinChiSquareBoundsOnTimeMeasurements) {
  check_consistency(false);
}

TEST(EstimatorConsistency, NeesWithinChiSquareBoundsWithLatencies) {
  check_consistency(true);
}

}  // namespace
}  // namespace deckland::estimation
