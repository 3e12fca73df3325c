// The timing histograms: quantiles within a bin of the exact order statistic, exact count,
// mean and max, merging equal to adding, invalid durations counted apart.

#include "deckland/onboard/cycle_timing.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace deckland::onboard {
namespace {

TEST(DurationHistogram, QuantilesAreWithinOneBinOfTheOrderStatistic) {
  std::mt19937_64 rng(7);
  std::lognormal_distribution<double> d(std::log(80.0), 0.6);  // solve-time-like [us]
  DurationHistogram h;
  std::vector<double> v;
  for (int i = 0; i < 20000; ++i) {
    const double us = d(rng);
    v.push_back(us);
    h.add(us);
  }
  std::sort(v.begin(), v.end());
  ASSERT_EQ(h.count(), v.size());
  EXPECT_DOUBLE_EQ(h.max_us(), v.back());
  for (double q : {0.01, 0.5, 0.9, 0.99, 0.999}) {
    const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
    const double exact = v[rank - 1];
    const double est = h.quantile_us(q);
    EXPECT_GE(est, exact) << q;
    EXPECT_LE(est, exact * DurationHistogram::kGrowth * (1 + 1e-12)) << q;
  }
  EXPECT_DOUBLE_EQ(h.quantile_us(1.0), v.back());
  double sum = 0.0;
  for (double x : v) sum += x;
  EXPECT_NEAR(h.mean_us(), sum / static_cast<double>(v.size()), 1e-9 * sum);
}

TEST(DurationHistogram, MergeEqualsAddingAndInvalidDurationsAreCountedApart) {
  DurationHistogram a, b, all;
  for (int i = 1; i <= 300; ++i) {
    const double us = 3.0 * i;
    (i % 3 == 0 ? a : b).add(us);
    all.add(us);
  }
  a.add(std::nan(""));
  b.add(-1.0);
  b.add(1e12);  // above the last edge: the last bin, and the max
  all.add(1e12);
  a.merge(b);
  EXPECT_EQ(a.count(), all.count());
  EXPECT_EQ(a.ignored_count(), 2u);
  for (int i = 0; i < DurationHistogram::kBins; ++i) ASSERT_EQ(a.bin(i), all.bin(i)) << i;
  EXPECT_EQ(a.max_us(), 1e12);
  EXPECT_EQ(a.quantile_us(0.5), all.quantile_us(0.5));
  EXPECT_TRUE(std::isnan(DurationHistogram{}.quantile_us(0.5)));
  EXPECT_TRUE(std::isnan(all.quantile_us(1.5)));
  EXPECT_EQ(DurationHistogram::bin_of(0.0), 0);
  EXPECT_EQ(DurationHistogram::bin_of(1e12), DurationHistogram::kBins - 1);
}

TEST(DurationHistogram, SetBinRebuildsTheSameHistogram) {
  DurationHistogram h;
  for (int i = 0; i < 50; ++i) h.add(10.0 + i);
  DurationHistogram copy;
  for (int i = 0; i < DurationHistogram::kBins; ++i) {
    if (h.bin(i) > 0) copy.set_bin(i, h.bin(i));
  }
  copy.set_totals(h.sum_us(), h.max_us());
  EXPECT_EQ(copy.count(), h.count());
  EXPECT_DOUBLE_EQ(copy.mean_us(), h.mean_us());
  EXPECT_EQ(copy.quantile_us(0.99), h.quantile_us(0.99));
}

TEST(CycleTimings, SolvesAreRecordedUnderTheirPhase) {
  CycleTimings t;
  t.record(mission::Phase::kNavigation, 100.0, 150.0);
  t.record(mission::Phase::kFollow, std::nan(""), 40.0);  // a cycle without a plan
  t.record(mission::Phase::kLanding, 80.0, 120.0);
  t.record(mission::Phase::kNone, 5.0, 10.0);  // before the mission: the cycle only
  EXPECT_EQ(t.cycle_us.count(), 4u);
  EXPECT_EQ(t.planner_solve_us[0].count(), 1u);
  EXPECT_EQ(t.planner_solve_us[1].count(), 0u);
  EXPECT_EQ(t.planner_solve_us[2].count(), 1u);
  EXPECT_EQ(t.planner_solve_us[2].max_us(), 80.0);
  CycleTimings u;
  u.merge(t);
  u.merge(t);
  EXPECT_EQ(u.cycle_us.count(), 8u);
  EXPECT_EQ(u.cycle_us.max_us(), 150.0);
  EXPECT_EQ(timed_phase_index(mission::Phase::kNone), -1);
}

}  // namespace
}  // namespace deckland::onboard
