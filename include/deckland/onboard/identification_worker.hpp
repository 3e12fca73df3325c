#pragma once
/// @file
/// The wave identification on a worker thread (issue 15 item 5).
///
/// The USV estimator's wave identification (estimation/wave_frequency_identifier.hpp) is a
/// search over frequencies and, on a bending track, directions: ~80 ms on the 2-core EPYC
/// of README "Real-time", every 10 s. Inline it stalled the on-board cycle four times over
/// its 20 ms budget. Here, at each cycle boundary (service()):
///  1. a finished identification whose delay has passed is adopted by the estimator
///     (UsvEstimator::adopt_identification: the oscillators move to the new frequencies
///     between two cycles, never inside one);
///  2. when one is due, the estimator copies its samples into the job
///     (UsvEstimator::snapshot_identification, ~0.1 ms, no allocation) and the worker
///     thread runs it.
///
/// Adoption time. A real host adopts a result at the first cycle at or after
/// snapshot + delay_s at which the worker has finished: it never waits. The simulator
/// (deterministic = true) adopts it exactly at the first cycle at or after snapshot +
/// delay_s, waiting for the worker there if it is late, so that a run's results do not
/// depend on how the threads were scheduled. That wait is the simulator's, not the UAV's:
/// on board, the worker has delay_s of real time; in a campaign the simulated seconds pass
/// in milliseconds. service() returns it so that the pilot's cycle time leaves it out.
///
/// The worker thread runs at SCHED_IDLE where the OS has it (Linux): it takes only CPU that
/// nothing else wants, so it never delays the cycle. (A flight computer would run the cycle
/// at a real-time priority and this at a normal one; SCHED_IDLE is the unprivileged
/// equivalent.) With threaded = false the job runs in the calling thread at its adoption
/// time (hosts without threads; its time then counts in that cycle).

#include <condition_variable>
#include <memory>
#include <mutex>
#include <thread>

#include "deckland/estimation/usv_estimator.hpp"
#include "deckland/estimation/wave_identification_job.hpp"

namespace deckland::onboard {

struct IdentificationWorkerParams {
  /// The delay from the snapshot to the adoption [s]: 0.5 s is ~6x the directional search's
  /// 80 ms on one core here, and 5 % of the 10 s identification period.
  double delay_s = 0.5;
  /// Adopt exactly at snapshot + delay_s, waiting for the worker if needed (the simulator).
  bool deterministic = false;
  bool threaded = true;  ///< run the job on a worker thread (false: in the calling thread)

  /// @throws std::invalid_argument naming the first invalid field.
  void validate() const;
};

class IdentificationWorker {
 public:
  /// @throws std::invalid_argument for invalid parameters; std::system_error if the thread
  ///         cannot be started.
  IdentificationWorker(const IdentificationWorkerParams& params,
                       const estimation::WaveIdentifierParams& identifier);
  ~IdentificationWorker();
  IdentificationWorker(const IdentificationWorker&) = delete;
  IdentificationWorker& operator=(const IdentificationWorker&) = delete;

  /// At a cycle boundary at time t_s: adopts a finished, due result into `est`, then starts
  /// the identification `est` has due. Returns the wall-clock time spent waiting for the
  /// worker (deterministic mode only) [us]. Does not allocate.
  double service(estimation::UsvEstimator& est, double t_s);

  bool busy() const { return busy_; }  ///< a job is out (running or waiting for adoption)
  long started() const { return started_; }
  long adopted() const { return adopted_; }
  const IdentificationWorkerParams& params() const { return params_; }

 private:
  void loop();
  /// True once the job is done; in deterministic mode waits for it.
  bool finished(bool wait);

  IdentificationWorkerParams params_;
  std::unique_ptr<estimation::WaveIdentificationJob> job_;
  bool busy_ = false;
  double t_adopt_ = 0.0;
  long started_ = 0;
  long adopted_ = 0;

  std::mutex mutex_;
  std::condition_variable cv_;
  bool has_work_ = false;  ///< guarded by mutex_
  bool done_ = false;      ///< guarded by mutex_
  bool stop_ = false;      ///< guarded by mutex_
  std::thread thread_;     ///< last: started after everything it reads
};

}  // namespace deckland::onboard
