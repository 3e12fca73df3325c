#pragma once
/// @file
/// One wave identification away from the estimator's cycle (issue 15 item 5).
///
/// The directional search of WaveFrequencyIdentifier costs ~80 ms on a square path, four
/// times the on-board cycle's 20 ms budget. The estimator therefore only takes a snapshot
/// when an identification is due (UsvEstimator::snapshot_identification: the identifier's
/// samples of the last window, copied without allocating), somebody runs the job
/// (onboard::IdentificationWorker, on a worker thread), and the estimator adopts the result
/// at a cycle boundary (UsvEstimator::adopt_identification). The job holds its own copy of
/// everything it reads and writes, so run() may execute on any thread while the estimator
/// goes on.

#include "deckland/estimation/wave_frequency_identifier.hpp"

namespace deckland::estimation {

class WaveIdentificationJob {
 public:
  /// @throws std::invalid_argument for invalid identifier parameters.
  explicit WaveIdentificationJob(const WaveIdentifierParams& params) : identifier_(params) {}

  /// Copies the samples of `live` that the search can use (those of its longest window
  /// before t_end) and remembers t_end, the newest sample's time, and t_due, the time the
  /// identification was due at [s]. Does not allocate.
  void prepare(const WaveFrequencyIdentifier& live, double t_end, double t_due);
  /// The identification over the copied samples. Touches only this object.
  void run() { result_ = identifier_.identify(t_end_); }

  double t_due_s() const { return t_due_; }
  double t_end_s() const { return t_end_; }
  const WaveIdResult& result() const { return result_; }

 private:
  WaveFrequencyIdentifier identifier_;
  double t_end_ = 0.0;
  double t_due_ = 0.0;
  WaveIdResult result_{};
};

}  // namespace deckland::estimation
