/// @file
/// The wave identification on a worker thread (identification_worker.hpp).
#include "deckland/onboard/identification_worker.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#if defined(__linux__)
#include <pthread.h>
#include <sched.h>
#endif

namespace deckland::onboard {

void IdentificationWorkerParams::validate() const {
  if (!(std::isfinite(delay_s) && delay_s >= 0.0)) {
    throw std::invalid_argument("IdentificationWorkerParams.delay_s: expected a time >= 0, got " +
                                std::to_string(delay_s));
  }
}

namespace {
const IdentificationWorkerParams& validated(const IdentificationWorkerParams& p) {
  p.validate();
  return p;
}
}  // namespace

IdentificationWorker::IdentificationWorker(const IdentificationWorkerParams& params,
                                           const estimation::WaveIdentifierParams& identifier)
    : params_(validated(params)),
      job_(std::make_unique<estimation::WaveIdentificationJob>(identifier)) {
  if (!params_.threaded) return;
  thread_ = std::thread([this] { loop(); });
#if defined(__linux__)
  // Best effort: without it the worker runs at the normal priority (still off the cycle).
  sched_param sp{};
  sp.sched_priority = 0;
  (void)pthread_setschedparam(thread_.native_handle(), SCHED_IDLE, &sp);
#endif
}

IdentificationWorker::~IdentificationWorker() {
  if (!thread_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  thread_.join();
}

void IdentificationWorker::loop() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    cv_.wait(lock, [this] { return stop_ || has_work_; });
    if (stop_) return;
    has_work_ = false;
    lock.unlock();
    job_->run();  // the job is the worker's alone until done_ is set
    lock.lock();
    done_ = true;
    cv_.notify_all();
  }
}

bool IdentificationWorker::finished(bool wait) {
  if (!params_.threaded) {
    job_->run();
    return true;
  }
  std::unique_lock<std::mutex> lock(mutex_);
  if (wait) cv_.wait(lock, [this] { return done_; });
  return done_;
}

double IdentificationWorker::service(estimation::UsvEstimator& est, double t_s) {
  double waited_us = 0.0;
  if (busy_ && t_s >= t_adopt_) {
    const auto t0 = std::chrono::steady_clock::now();
    const bool done = finished(params_.deterministic);
    if (params_.deterministic && params_.threaded) {
      waited_us =
          std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    }
    if (done) {
      est.adopt_identification(job_->result());
      busy_ = false;
      ++adopted_;
    }
  }
  if (!busy_ && est.identification_due(t_s)) {
    est.snapshot_identification(t_s, *job_);
    busy_ = true;
    t_adopt_ = t_s + params_.delay_s;
    ++started_;
    if (params_.threaded) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        done_ = false;
        has_work_ = true;
      }
      cv_.notify_all();
    }
  }
  return waited_us;
}

}  // namespace deckland::onboard
