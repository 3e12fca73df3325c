// Compiled with EIGEN_RUNTIME_NO_MALLOC together with the baseline sources (CMakeLists.txt),
// so that Eigen's malloc guard is active inside the planner and the estimator; operator new
// is also counted, for allocations outside Eigen (std::vector growth and the like).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <new>
#include <numbers>

#include "deckland/baseline/mpc_ne_deck_estimator.hpp"
#include "deckland/baseline/mpc_ne_planner.hpp"

namespace {
std::atomic<long> g_news{0};
}  // namespace

void* operator new(std::size_t n) {
  g_news.fetch_add(1);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}

namespace deckland::baseline {
namespace {

constexpr double kPi = std::numbers::pi;

sensing::AprilTagMeasurement tag_at(double t) {
  sensing::AprilTagMeasurement m;
  m.t_meas = t;
  m.t_arrival = t + 0.05;
  m.valid = true;
  m.status = sensing::MeasurementStatus::kOk;
  m.p_w_pad = Eigen::Vector3d(1.0, 2.0, 0.3 * std::sin(2.0 * kPi * 0.2 * t));
  m.euler_w_pad = Eigen::Vector3d(0.1 * std::sin(2.0 * kPi * 0.2 * t + 0.3),
                                  0.05 * std::sin(2.0 * kPi * 0.31 * t), 0.4);
  m.cov_w = sensing::Matrix6d::Identity() * 1e-4;
  return m;
}

// The whole MPC-NE loop (tags in, FFTs, predictions, planning in FOLLOW and LANDING, the
// fallback and invalid paths) allocates nothing after construction.
TEST(BaselineAllocation, EstimatorAndPlannerAllocateNothing) {
  auto estimator = std::make_unique<MpcNeDeckEstimator>();
  auto planner = std::make_unique<MpcNePlanner>();
  auto deck = std::make_unique<planner::DeckPrediction>();
  planner::UavPlanState uav;
  uav.x.p_w = Eigen::Vector3d(1.0, 2.0, 7.0);
  int planned = 0, ffts_before = 0;
  const long news_before = g_news.load();
  Eigen::internal::set_is_malloc_allowed(false);
  for (int i = 0; i < 45 * 15; ++i) {  // 45 s of 15 Hz tags
    const double t = i / 15.0;
    estimator->add(tag_at(t));
    if (i % 3 != 0) continue;  // plan at 5 Hz here (the rate does not matter)
    uav.t_s = t + 0.05;
    estimator->predict(uav.t_s, *deck);
    const mission::State state =
        t < 30.0 ? mission::State::kTrackingStable : mission::State::kDescent;
    const MpcNePlanOutput& out = planner->update(uav, state, *deck);
    if (out.status == planner::PlanStatus::kPlanned) {
      ++planned;
      PointMassState x;
      Eigen::Vector4d u;
      planner->mpc().plan_state_at(uav.t_s + 0.2, x, u);
      uav.x.p_w = x.p_w;
      uav.x.v_w = x.v_w;
    }
  }
  ffts_before = estimator->fft_count();
  // Invalid inputs.
  planner::UavPlanState bad = uav;
  bad.x.p_w.x() = std::nan("");
  planner->update(bad, mission::State::kDescent, *deck);
  sensing::AprilTagMeasurement nan_tag = tag_at(100.0);
  nan_tag.p_w_pad.z() = std::nan("");
  estimator->add(nan_tag);
  planner->update(uav, mission::State::kDescent, planner::DeckPrediction{});
  Eigen::internal::set_is_malloc_allowed(true);
  const long news = g_news.load() - news_before;
  EXPECT_EQ(news, 0);
  EXPECT_GT(planned, 100);
  EXPECT_EQ(ffts_before, 8);  // 5, 10, ..., 40 s
}

TEST(BaselineAllocation, PointMassFallbackAllocatesNothing) {
  PointMassMpcParams p;
  p.qp.max_iterations = 0;
  auto mpc = std::make_unique<PointMassMpc>(p);
  PointMassReference ref;
  for (int k = 0; k < kPmHorizon; ++k) {
    ref.p_w[static_cast<std::size_t>(k)] = Eigen::Vector3d(50.0, 0.0, 5.0);
  }
  PointMassState x;
  x.p_w = Eigen::Vector3d(0.0, 0.0, 5.0);
  const long news_before = g_news.load();
  Eigen::internal::set_is_malloc_allowed(false);
  const PointMassStatus s = mpc->solve(0.0, x, ref).status;
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(s, PointMassStatus::kFallback);
  EXPECT_EQ(g_news.load() - news_before, 0);
}

}  // namespace
}  // namespace deckland::baseline
