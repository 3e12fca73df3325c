#include "deckland/onboard/cycle_timing.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <limits>

namespace deckland::onboard {

int DurationHistogram::bin_of(double us) {
  if (!(us > kLowestUs)) return 0;
  const double b = std::floor(std::log(us / kLowestUs) / std::log(kGrowth));
  return static_cast<int>(std::min(b, static_cast<double>(kBins - 1)));
}

double DurationHistogram::upper_edge_us(int i) {
  return kLowestUs * std::pow(kGrowth, i + 1);
}

void DurationHistogram::add(double us) {
  if (!std::isfinite(us) || us < 0.0) {
    ++ignored_;
    return;
  }
  ++bins_[static_cast<std::size_t>(bin_of(us))];
  ++count_;
  sum_us_ += us;
  max_us_ = std::max(max_us_, us);
}

void DurationHistogram::merge(const DurationHistogram& other) {
  for (std::size_t i = 0; i < bins_.size(); ++i) bins_[i] += other.bins_[i];
  count_ += other.count_;
  ignored_ += other.ignored_;
  sum_us_ += other.sum_us_;
  max_us_ = std::max(max_us_, other.max_us_);
}

void DurationHistogram::set_bin(int bin, std::uint64_t count) {
  auto& b = bins_.at(static_cast<std::size_t>(bin));
  count_ = count_ - b + count;
  b = count;
}

void DurationHistogram::set_totals(double sum_us, double max_us) {
  sum_us_ = sum_us;
  max_us_ = max_us;
}

double DurationHistogram::mean_us() const {
  return count_ == 0 ? std::numeric_limits<double>::quiet_NaN()
                     : sum_us_ / static_cast<double>(count_);
}

double DurationHistogram::quantile_us(double q) const {
  if (count_ == 0 || !(q >= 0.0 && q <= 1.0)) return std::numeric_limits<double>::quiet_NaN();
  // The rank of the q-quantile among the samples (1-based, nearest-rank definition).
  const auto rank = std::max<std::uint64_t>(
      1, static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(count_))));
  std::uint64_t seen = 0;
  for (int i = 0; i < kBins; ++i) {
    seen += bins_[static_cast<std::size_t>(i)];
    if (seen >= rank) return std::min(upper_edge_us(i), max_us_);
  }
  return max_us_;
}

int timed_phase_index(mission::Phase p) {
  for (std::size_t i = 0; i < kTimedPhases.size(); ++i) {
    if (kTimedPhases[i] == p) return static_cast<int>(i);
  }
  return -1;
}

void CycleTimings::record(mission::Phase phase, double solve_us, double cycle_duration_us,
                          double cycle_cpu_us_value) {
  cycle_us.add(cycle_duration_us);
  if (cycle_cpu_us_value >= 0.0) cycle_cpu_us.add(cycle_cpu_us_value);
  const int i = timed_phase_index(phase);
  if (i >= 0 && std::isfinite(solve_us))
    planner_solve_us[static_cast<std::size_t>(i)].add(solve_us);
}

double thread_cpu_us() {
  timespec ts{};
  if (clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts) != 0) return -1.0;
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
}

void CycleTimings::merge(const CycleTimings& other) {
  for (std::size_t i = 0; i < planner_solve_us.size(); ++i) {
    planner_solve_us[i].merge(other.planner_solve_us[i]);
  }
  cycle_us.merge(other.cycle_us);
  cycle_cpu_us.merge(other.cycle_cpu_us);
}

}  // namespace deckland::onboard
