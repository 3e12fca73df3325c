#include "deckland/baseline/mpc_ne_deck_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>

#include "deckland/math/rotation.hpp"

namespace deckland::baseline {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool usable(const sensing::AprilTagMeasurement& tag) {
  return tag.valid && std::isfinite(tag.t_meas) && tag.p_w_pad.allFinite() &&
         tag.euler_w_pad.allFinite();
}

std::array<double, kDeckDofs> signals(const sensing::AprilTagMeasurement& tag) {
  return {tag.p_w_pad.z(), tag.euler_w_pad.x(), tag.euler_w_pad.y()};
}

}  // namespace

void MpcNeDeckParams::validate() const {
  spectrum.validate();
  kf.validate();
  auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      throw std::invalid_argument(std::string("MpcNeDeckParams.") + name +
                                  ": expected a positive number, got " + std::to_string(v));
    }
  };
  positive(fft_period_s, "fft_period_s");
  positive(min_fill_s, "min_fill_s");
  positive(max_interp_gap_s, "max_interp_gap_s");
  if (!(reset_after_s > 0.0)) {
    throw std::invalid_argument("MpcNeDeckParams.reset_after_s: expected > 0 (or infinity), got " +
                                std::to_string(reset_after_s));
  }
  kf_heave.validate();
  pose.validate();
  const double period = 1.0 / spectrum.sample_rate_hz;
  for (const auto& [k, name] : {std::pair{&kf, "kf"}, std::pair{&kf_heave, "kf_heave"}}) {
    if (std::abs(k->step_s - period) > 1e-9 * period) {
      throw std::invalid_argument(std::string("MpcNeDeckParams.") + name +
                                  ".step_s: expected the grid period " + std::to_string(period) +
                                  " s, got " + std::to_string(k->step_s));
    }
  }
  if (min_fill_s * spectrum.sample_rate_hz < 8.0 ||
      min_fill_s > spectrum.buffer_samples() / spectrum.sample_rate_hz) {
    throw std::invalid_argument(
        "MpcNeDeckParams.min_fill_s: expected at least 8 samples and at most the buffer span");
  }
  if (reset_after_s < max_interp_gap_s) {
    throw std::invalid_argument("MpcNeDeckParams.reset_after_s: must be >= max_interp_gap_s");
  }
}

MpcNeDeckEstimator::MpcNeDeckEstimator(const MpcNeDeckParams& params)
    : params_(params),
      analyzer_((params.validate(), params.spectrum)),
      kf_{OscillatorBankKf(params.kf_heave), OscillatorBankKf(params.kf),
          OscillatorBankKf(params.kf)},
      pose_(params.pose),
      last_t_(kNaN) {
  capacity_ = params_.spectrum.buffer_samples();
  period_s_ = 1.0 / params_.spectrum.sample_rate_hz;
  for (auto& r : ring_) r.assign(static_cast<std::size_t>(capacity_), 0.0);
  scratch_.assign(static_cast<std::size_t>(capacity_), 0.0);
}

void MpcNeDeckEstimator::reset() {
  started_ = false;
  head_ = 0;
  count_ = 0;
  next_tick_ = 0;
  fft_count_ = 0;
  last_fft_t_ = 0.0;
  last_t_ = kNaN;
  for (auto& s : sets_) s = ComponentSet{};
  for (auto& kf : kf_) kf.start(kNaN, kNaN);  // not started
  pose_.reset();
}

void MpcNeDeckEstimator::start(const sensing::AprilTagMeasurement& tag) {
  reset();
  started_ = true;
  t_grid0_s_ = tag.t_meas;
  const auto y = signals(tag);
  for (int d = 0; d < kDeckDofs; ++d) {
    kf_[static_cast<std::size_t>(d)].start(tag.t_meas, y[static_cast<std::size_t>(d)]);
  }
  next_fft_t_s_ = t_grid0_s_ + params_.min_fill_s - 0.5 * period_s_;
  pose_.start(tag.t_meas, tag.p_w_pad, tag.euler_w_pad.z());
  tick(tag.t_meas, true, y);
  next_tick_ = 1;
}

void MpcNeDeckEstimator::tick(double t_tick, bool bridged, const std::array<double, kDeckDofs>& y) {
  for (int d = 0; d < kDeckDofs; ++d) {
    OscillatorBankKf& kf = kf_[static_cast<std::size_t>(d)];
    kf.predict_to(t_tick);
    double sample = y[static_cast<std::size_t>(d)];
    if (bridged) {
      kf.update(sample);
    } else {
      sample = kf.output();
    }
    ring_[static_cast<std::size_t>(d)][static_cast<std::size_t>(head_)] = sample;
  }
  head_ = (head_ + 1) % capacity_;
  count_ = std::min(count_ + 1, capacity_);
  if (t_tick >= next_fft_t_s_) {
    run_fft();
    last_fft_t_ = t_tick;
    while (next_fft_t_s_ <= t_tick) next_fft_t_s_ += params_.fft_period_s;
  }
}

void MpcNeDeckEstimator::run_fft() {
  // Oldest sample first: the ring starts at head_ once full, at 0 before.
  const int start = count_ == capacity_ ? head_ : 0;
  const double t_newest = kf_[0].time();
  const double t_first = t_newest - (count_ - 1) * period_s_;
  for (int d = 0; d < kDeckDofs; ++d) {
    const std::vector<double>& ring = ring_[static_cast<std::size_t>(d)];
    for (int i = 0; i < count_; ++i) {
      scratch_[static_cast<std::size_t>(i)] =
          ring[static_cast<std::size_t>((start + i) % capacity_)];
    }
    ComponentSet& set = sets_[static_cast<std::size_t>(d)];
    if (analyzer_.analyze(
            std::span<const double>(scratch_.data(), static_cast<std::size_t>(count_)), t_first,
            set)) {
      kf_[static_cast<std::size_t>(d)].reconfigure(set);
    }
  }
  ++fft_count_;
}

TagUse MpcNeDeckEstimator::add(const sensing::AprilTagMeasurement& tag) {
  if (!usable(tag)) return TagUse::kInvalid;
  TagUse use = TagUse::kUsed;
  if (!started_ || tag.t_meas - last_t_ > params_.reset_after_s) {
    start(tag);
    use = TagUse::kStarted;
  } else {
    if (!(tag.t_meas > last_t_)) return TagUse::kOutOfOrder;
    pose_.update(tag.t_meas, tag.p_w_pad, tag.euler_w_pad.z());
    const auto y1 = signals(tag);
    const bool bridged = tag.t_meas - last_t_ <= params_.max_interp_gap_s;
    for (;;) {
      const double t_tick = t_grid0_s_ + static_cast<double>(next_tick_) * period_s_;
      if (t_tick > tag.t_meas) break;
      std::array<double, kDeckDofs> y{};
      const double w = (t_tick - last_t_) / (tag.t_meas - last_t_);
      for (int d = 0; d < kDeckDofs; ++d) {
        const auto i = static_cast<std::size_t>(d);
        y[i] = (1.0 - w) * last_y_[i] + w * y1[i];
      }
      tick(t_tick, bridged, y);
      ++next_tick_;
    }
  }
  last_t_ = tag.t_meas;
  last_y_ = signals(tag);
  return use;
}

bool MpcNeDeckEstimator::predict(double t0_s, planner::DeckPrediction& out) const {
  out.valid = false;
  out.t0_s = t0_s;
  if (!started_ || !std::isfinite(t0_s)) return false;
  // The pose filter from its time to t0 (a prediction never goes back before the last
  // detection), then sample by sample.
  PoseCvKf::State pose;
  if (!pose_.predict(std::max(t0_s, pose_.time()), pose)) return false;
  double t_pose = std::max(t0_s, pose_.time());
  for (int k = 0; k < planner::kPredictionSamples; ++k) {
    const double t = t0_s + k * mpc::kStepS;
    if (t > t_pose) {
      pose_.propagate_state(t - t_pose, pose);
      t_pose = t;
    }
    std::array<double, kDeckDofs> y{}, rate{}, var{};
    for (int d = 0; d < kDeckDofs; ++d) {
      const auto i = static_cast<std::size_t>(d);
      kf_[i].forecast(t - kf_[i].time(), y[i], rate[i], var[i]);
    }
    math::EulerState& pad = out.pad[static_cast<std::size_t>(k)];
    pad.p_w = Eigen::Vector3d(pose(PoseCvKf::kX), pose(PoseCvKf::kY), y[0]);
    pad.euler = Eigen::Vector3d(y[1], y[2], math::wrap_angle(pose(PoseCvKf::kPsi)));
    pad.v_w = Eigen::Vector3d(pose(PoseCvKf::kVx), pose(PoseCvKf::kVy), rate[0]);
    pad.euler_rate = Eigen::Vector3d(rate[1], rate[2], pose(PoseCvKf::kPsiRate));
    out.position_cov_trace_m2[static_cast<std::size_t>(k)] = pose_.xy_variance(t) + var[0];
  }
  out.valid = true;
  return true;
}

planner::DeckPrediction MpcNeDeckEstimator::predict(double t0_s) const {
  planner::DeckPrediction out;
  predict(t0_s, out);
  return out;
}

}  // namespace deckland::baseline
