/// @file
/// Touchdown timing (touchdown_timing.hpp).
#include "deckland/planner/touchdown_timing.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace deckland::planner {

namespace {

void require(bool ok, const char* field, const char* expected, double got) {
  if (!ok) {
    throw std::invalid_argument(std::string("TouchdownTimingParams.") + field + ": expected " +
                                expected + ", got " + std::to_string(got));
  }
}

const TouchdownTimingParams& validated(const TouchdownTimingParams& p) {
  p.validate();
  return p;
}

}  // namespace

void TouchdownTimingParams::validate() const {
  require(std::isfinite(max_wait_s) && max_wait_s >= 0.0, "max_wait_s", "a time >= 0", max_wait_s);
  require(std::isfinite(hold_feet_height_m) && hold_feet_height_m > 0.0, "hold_feet_height_m",
          "a height > 0", hold_feet_height_m);
  require(std::isfinite(wait_cost_per_s) && wait_cost_per_s >= 0.0, "wait_cost_per_s",
          "a cost >= 0", wait_cost_per_s);
  require(std::isfinite(tilt_weight) && tilt_weight >= 0.0, "tilt_weight", "a weight >= 0",
          tilt_weight);
}

TouchdownTimer::TouchdownTimer(const TouchdownTimingParams& params) : params_(validated(params)) {}

void TouchdownTimer::reset() {
  released_ = false;
  waited_s_ = 0.0;
  t_first_touchdown_s_ = std::numeric_limits<double>::quiet_NaN();
}

double TouchdownTimer::wait_left_s() const {
  return std::max(0.0, params_.max_wait_s - waited_s_);
}

TimingDecision TouchdownTimer::update(double t_s, double t_go_s, const DeckMotionWindow& deck,
                                      bool at_hold) {
  TimingDecision d;
  if (released_ || !params_.enabled) {
    released_ = true;
    return d;
  }
  const std::size_t n = deck.pad.size();
  if (!std::isfinite(t_s) || !std::isfinite(t_go_s) || n == 0 || !std::isfinite(deck.t0_s) ||
      !(deck.step_s > 0.0)) {
    released_ = true;
    return d;
  }
  // The wait so far: how much later than at this Descent's first decision the guide's
  // touchdown now falls (the hold shifts it; the guide alone keeps it in place).
  if (!std::isfinite(t_first_touchdown_s_)) t_first_touchdown_s_ = t_s + t_go_s;
  waited_s_ = std::max(waited_s_, t_s + t_go_s - t_first_touchdown_s_);
  if (wait_left_s() <= 0.0) {
    released_ = true;
    return d;
  }
  // The deck's tilt rate and heave velocity over the window, and their RMS.
  auto tilt_rate = [&](std::size_t k) { return deck.pad[k].euler_rate.head<2>().norm(); };
  auto heave_rate = [&](std::size_t k) { return deck.pad[k].v_w.z(); };
  // The tilt about the window's mean (the deck's trim is no motion).
  Eigen::Vector2d mean_tilt = Eigen::Vector2d::Zero();
  for (std::size_t k = 0; k < n; ++k) mean_tilt += deck.pad[k].euler.head<2>();
  mean_tilt /= static_cast<double>(n);
  auto tilt = [&](std::size_t k) { return (deck.pad[k].euler.head<2>() - mean_tilt).norm(); };
  double ss_w = 0.0, ss_v = 0.0, ss_a = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    ss_w += tilt_rate(k) * tilt_rate(k);
    ss_v += heave_rate(k) * heave_rate(k);
    ss_a += tilt(k) * tilt(k);
  }
  const double rms_w = std::sqrt(ss_w / static_cast<double>(n));
  const double rms_v = std::sqrt(ss_v / static_cast<double>(n));
  const double rms_a = std::sqrt(ss_a / static_cast<double>(n));
  if (!std::isfinite(rms_w) || !std::isfinite(rms_v) || !std::isfinite(rms_a)) {
    released_ = true;
    return d;
  }
  auto cost_at = [&](double tau, double delay) {
    const double u =
        std::clamp((tau - deck.t0_s) / deck.step_s - 1.0, 0.0, static_cast<double>(n - 1));
    const auto i = std::min(static_cast<std::size_t>(u), n - 1);
    const std::size_t j = std::min(i + 1, n - 1);
    const double s = u - static_cast<double>(i);
    const double w = (1 - s) * tilt_rate(i) + s * tilt_rate(j);
    const double v = (1 - s) * heave_rate(i) + s * heave_rate(j);
    const double a = (1 - s) * tilt(i) + s * tilt(j);
    const double cw = rms_w > 1e-9 ? w / rms_w : 0.0;
    const double cv = rms_v > 1e-9 ? v / rms_v : 0.0;
    const double ca = rms_a > 1e-9 ? a / rms_a : 0.0;
    return cw * cw + cv * cv + params_.tilt_weight * ca * ca + params_.wait_cost_per_s * delay;
  };
  const double t_now_td = t_s + t_go_s;
  const double t_last_sample = deck.t0_s + static_cast<double>(n) * deck.step_s;
  const double max_delay = std::min(wait_left_s(), t_last_sample - t_now_td);
  d.cost_now = cost_at(t_now_td, 0.0);
  d.cost_best = d.cost_now;
  d.t_touchdown_s = t_now_td;
  for (double delay = deck.step_s; delay <= max_delay + 1e-9; delay += deck.step_s) {
    const double c = cost_at(t_now_td + delay, delay);
    if (c < d.cost_best) {
      d.cost_best = c;
      d.delay_s = delay;
      d.t_touchdown_s = t_now_td + delay;
    }
  }
  // The first candidate is the best (within the prediction's grid): go now, for good once
  // the hold would act (far above it a hold changes nothing, and the decision is remade
  // with a nearer prediction every cycle).
  if (d.delay_s < 0.5 * deck.step_s) {
    released_ = at_hold;
    return d;
  }
  d.hold = true;
  return d;
}

}  // namespace deckland::planner
