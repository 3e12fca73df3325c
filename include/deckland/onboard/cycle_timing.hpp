#pragma once
/// @file
/// What the on-board stack's real-time budget looks like (issue #15, "real-time margin"):
/// the wall-clock time of every planner solve, per mission phase, and of every whole
/// on-board cycle (onboard::Pilot::cycle: the estimator's updates, the prediction, the
/// state machine and the planner), in histograms that cost nothing to fill, hold any
/// number of samples in a fixed size and merge across runs and shards.

#include <array>
#include <cstdint>

#include "deckland/mission/state.hpp"

namespace deckland::onboard {

/// Durations [us] on log-spaced bins 2.5 % wide from 0.1 us to 10 s, with the exact count,
/// sum and maximum. A quantile is the upper edge of the bin that holds it (capped at the
/// maximum), so it is at most 2.5 % above the exact order statistic. Allocation-free.
class DurationHistogram {
 public:
  static constexpr double kLowestUs = 0.1;  ///< lower edge of bin 0 [us]
  static constexpr double kGrowth = 1.025;  ///< ratio of consecutive bin edges
  static constexpr int kBins = 747;         ///< up to 0.1 * 1.025^747 us = 10.1 s

  /// Adds one duration; NaN, infinite or negative values are not counted (ignored_count).
  void add(double us);
  void merge(const DurationHistogram& other);
  /// Sets one bin's count (deserialisation; the sum and max are set with set_totals).
  void set_bin(int bin, std::uint64_t count);
  void set_totals(double sum_us, double max_us);

  std::uint64_t count() const { return count_; }
  std::uint64_t ignored_count() const { return ignored_; }
  double max_us() const { return max_us_; }
  double sum_us() const { return sum_us_; }
  double mean_us() const;
  /// q in [0, 1]; NaN when empty.
  double quantile_us(double q) const;
  std::uint64_t bin(int i) const { return bins_[static_cast<std::size_t>(i)]; }
  /// The bin a duration falls in (values below kLowestUs in bin 0, above the last edge in
  /// the last bin).
  static int bin_of(double us);
  /// Upper edge of bin i [us].
  static double upper_edge_us(int i);

 private:
  std::array<std::uint64_t, kBins> bins_{};
  std::uint64_t count_ = 0;
  std::uint64_t ignored_ = 0;
  double sum_us_ = 0.0;
  double max_us_ = 0.0;
};

/// The mission phases whose planner solves are timed apart (the QPs differ: point
/// references in NAVIGATION, the deck-following horizon in FOLLOW and LANDING).
inline constexpr std::array<mission::Phase, 3> kTimedPhases{
    mission::Phase::kNavigation, mission::Phase::kFollow, mission::Phase::kLanding};

/// The planner's solve times per phase and the whole on-board cycle's times [us].
struct CycleTimings {
  std::array<DurationHistogram, kTimedPhases.size()> planner_solve_us{};  ///< kTimedPhases order
  DurationHistogram cycle_us{};
  /// The same cycles' CPU time in the calling thread (CLOCK_THREAD_CPUTIME_ID): on a shared
  /// machine a wall-clock maximum can be another process's time slice, which this leaves
  /// out (a cycle whose wall time far exceeds its CPU time was preempted).
  DurationHistogram cycle_cpu_us{};

  /// Records one cycle: its duration (wall and thread CPU) and, when it planned (solve_us
  /// finite), the solve under the phase the cycle ended in (kNone: not counted by phase).
  void record(mission::Phase phase, double solve_us, double cycle_duration_us,
              double cycle_cpu_us_value = -1.0);
  void merge(const CycleTimings& other);
};

/// The index of a phase in kTimedPhases, -1 for kNone.
int timed_phase_index(mission::Phase p);

/// The calling thread's CPU time (CLOCK_THREAD_CPUTIME_ID) [us]; negative where the clock is
/// missing.
double thread_cpu_us();

}  // namespace deckland::onboard
