/// @file
/// The world's measurements into the USV estimator (or MPC-NE's tag filter), the range
/// finder's deck returns, and the estimator's prediction as the planner's DeckPrediction.
#include "world_impl.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "deckland/math/rotation.hpp"
#include "deckland/mpc/landing_mpc.hpp"
#include "world_setup.hpp"

namespace deckland::sim {

void World::Impl::feed_estimator(double t_now) {
  if (ne) {  // MPC-NE: AprilTag only; the link and UVDAR messages are dropped.
    while (gnss_q.pop(t_now).has_value()) {
    }
    while (imu_q.pop(t_now).has_value()) {
    }
    while (uvdar_q.pop(t_now).has_value()) {
    }
    while (const auto m = tag_q.pop(t_now)) {
      if (ne->add(*m)) {
        t_last_visual = m->t_arrival;
        ++result.counters.apriltag_valid;
      }
    }
    return;
  }
  while (const auto m = gnss_q.pop(t_now)) {
    t_last_link = m->t_arrival;
    count_add(est.add(*m));
  }
  while (const auto m = imu_q.pop(t_now)) {
    t_last_link = m->t_arrival;
    count_add(est.add(*m));
  }
  // A visual measurement the estimator queued is the newest visual contact.
  const auto feed_visual = [&](auto& queue, long& valid_count) {
    while (const auto m = queue.pop(t_now)) {
      const estimation::AddResult r = est.add(*m);
      count_add(r);
      if (r == estimation::AddResult::kQueued) {
        t_last_visual = m->t_arrival;
        ++valid_count;
      }
    }
  };
  feed_visual(tag_q, result.counters.apriltag_valid);
  feed_visual(uvdar_q, result.counters.uvdar_valid);
  if (sc.estimator_uses_range_finder && range_sample.valid && range_sample.t_s > t_last_range_fed) {
    t_last_range_fed = range_sample.t_s;
    feed_deck_range();
  }
  est.advance_to(t_now);
}

void World::Impl::feed_deck_range() {
  if (!have_odom || !deck_pred.valid) return;
  const Eigen::Vector3d p_c = odom.p_w_c + odom.R_w_c * sc.range_finder.position_c;
  const Eigen::Vector3d hit =
      p_c + odom.R_w_c * Eigen::Vector3d(0.0, 0.0, -range_sample.distance_m);
  const math::EulerState pad = deck_pred.at(range_sample.t_s);
  const Eigen::Vector3d r_p = math::rotation_from_euler(pad.euler).transpose() * (hit - pad.p_w);
  if (!inside_pad(r_p, 0.2)) return;
  sensing::DeckRangeMeasurement m;
  m.t_meas = range_sample.t_s;
  m.t_arrival = range_sample.t_s;
  m.valid = true;
  m.p_w_hit = hit;
  // Range noise plus 2 cm for the beam's footprint on a deck that is not a perfect plane.
  m.var_z_m2 = sc.range_finder.noise_std_m * sc.range_finder.noise_std_m + 0.02 * 0.02;
  count_add(est.add(m));
}

void World::Impl::update_prediction(double t_now) {
  if (ne) {  // MPC-NE's own prediction
    ne->predict(t_now, deck_pred);
    return;
  }
  deck_pred.valid = false;
  if (!predictor.predict(est, t_now, pad_pred) || !pad_pred.valid) return;
  deck_pred.t0_s = pad_pred.t0;
  deck_pred.pad[0] = pad_pred.now;
  deck_pred.position_cov_trace_m2[0] = pad_pred.now_cov.topLeftCorner<3, 3>().trace();
  for (int i = 0; i < estimation::kPredictionSteps; ++i) {
    const auto u = static_cast<std::size_t>(i);
    deck_pred.pad[u + 1] = pad_pred.samples[u];
    deck_pred.position_cov_trace_m2[u + 1] = pad_pred.cov[u].topLeftCorner<3, 3>().trace();
  }
  deck_pred.valid = true;
}

double World::Impl::cov_trace_at(double tq) const {
  const double u = std::clamp((tq - deck_pred.t0_s) / mpc::kStepS, 0.0,
                              static_cast<double>(planner::kPredictionSamples - 1));
  const auto i = std::min(static_cast<std::size_t>(u), deck_pred.pad.size() - 2);
  const double s = u - static_cast<double>(i);
  return (1 - s) * deck_pred.position_cov_trace_m2[i] + s * deck_pred.position_cov_trace_m2[i + 1];
}

bool World::Impl::prediction_feasible() const {
  if (!deck_pred.valid) return false;
  std::array<mission::PadPredictionSample, planner::kPredictionSamples> samples{};
  for (std::size_t i = 0; i < samples.size(); ++i) {
    samples[i].p_w_pad = deck_pred.pad[i].p_w;
    samples[i].v_w_pad = deck_pred.pad[i].v_w;
    samples[i].euler_pad = deck_pred.pad[i].euler;
    samples[i].euler_rate_pad = deck_pred.pad[i].euler_rate;
  }
  return mission::evaluate_feasibility(samples, mpc::kStepS, feasibility).feasible();
}

}  // namespace deckland::sim
