/// @file
/// The judge of a landing after its first deck contact (post_contact.hpp).
#include "deckland/sim/post_contact.hpp"

#include "deckland/sim/uav_flight_sim.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace deckland::sim {

void PostContactParams::validate() const {
  auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      throw std::invalid_argument(std::string("PostContactParams.") + name +
                                  ": expected a positive number, got " + std::to_string(v));
    }
  };
  positive(max_bounce_m, "max_bounce_m");
  positive(settle_hold_s, "settle_hold_s");
  positive(tip_over_deg, "tip_over_deg");
  if (tip_over_deg >= 90.0) {
    throw std::invalid_argument("PostContactParams.tip_over_deg: expected below 90 deg, got " +
                                std::to_string(tip_over_deg));
  }
}

double tip_over_angle_deg(double foot_half_span_m, double landing_gear_height_m) {
  return std::atan2(foot_half_span_m, landing_gear_height_m) * 180.0 / std::numbers::pi;
}

PostContactSample make_post_contact_sample(double t_s, const UavBodyState& body,
                                           const std::array<Eigen::Vector3d, 4>& feet_w,
                                           const ContactReport& contact, const DeckPlane& deck,
                                           bool armed, double omega_min_radps, bool hull,
                                           bool water) {
  const Eigen::Vector3d n = deck.R_w_deck.col(2);
  PostContactSample p;
  p.t_s = t_s;
  p.lowest_foot_clearance_m = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& f : feet_w) {
    p.lowest_foot_clearance_m = std::min(p.lowest_foot_clearance_m, n.dot(f - deck.p_w_center));
  }
  for (const FootContact& f : contact.feet) p.feet_on_pad += f.surface == SurfaceKind::kDeck;
  const Eigen::Vector3d r_p = deck.R_w_deck.transpose() * (body.p_w - deck.p_w_center);
  p.centre_p = r_p.head<2>();
  p.centre_over_pad =
      std::abs(r_p.x()) <= deck.half_length_m && std::abs(r_p.y()) <= deck.half_width_m;
  const double c = std::clamp(n.dot(body.R_w_b().col(2)), -1.0, 1.0);
  p.tilt_deg = std::acos(c) * 180.0 / std::numbers::pi;
  p.motors_idle = !armed && body.rotor_omega_radps.maxCoeff() < omega_min_radps;
  p.hull_contact = hull;
  p.water_contact = water;
  return p;
}

PostContactJudge::PostContactJudge(const PostContactParams& params) : params_(params) {
  params_.validate();
}

void PostContactJudge::start(const PostContactSample& first) {
  record_ = PostContactRecord{};
  record_.judged = true;
  complete_ = false;
  t_first_s_ = first.t_s;
  centre0_p_ = first.centre_p;
  t_settle_start_s_ = std::numeric_limits<double>::quiet_NaN();
  add(first);
}

void PostContactJudge::mark(std::uint8_t event, double t_s) {
  if ((record_.events & event) != 0) return;
  record_.events = static_cast<std::uint8_t>(record_.events | event);
  if (record_.first_event == 0) {
    record_.first_event = event;
    record_.first_event_time_s = t_s;
  }
}

bool PostContactJudge::add(const PostContactSample& s) {
  if (complete_ || !record_.judged) return complete_;
  PostContactRecord& r = record_;
  if (std::isfinite(s.lowest_foot_clearance_m)) {
    r.max_bounce_m = std::max(r.max_bounce_m, s.lowest_foot_clearance_m);
  }
  if (std::isfinite(s.tilt_deg)) r.max_tilt_deg = std::max(r.max_tilt_deg, s.tilt_deg);
  if (s.centre_p.allFinite()) r.slide_m = std::max(r.slide_m, (s.centre_p - centre0_p_).norm());

  // Events in a fixed order within a sample (the first one in time wins across samples).
  if (s.hull_contact) mark(kPostHullContact, s.t_s);
  if (s.water_contact) mark(kPostWaterContact, s.t_s);
  if (!(s.tilt_deg <= params_.tip_over_deg)) mark(kPostTippedOver, s.t_s);
  if (!(s.lowest_foot_clearance_m <= params_.max_bounce_m)) mark(kPostBounced, s.t_s);
  if (!s.centre_over_pad) mark(kPostSlidOff, s.t_s);
  if ((r.events & (kPostHullContact | kPostWaterContact | kPostTippedOver)) != 0) {
    complete_ = true;
    return true;
  }

  const bool resting = s.feet_on_pad == 4 && s.motors_idle && s.centre_over_pad;
  if (!resting) {
    t_settle_start_s_ = std::numeric_limits<double>::quiet_NaN();
    return false;
  }
  // A UAV still sliding on the deck has not settled: the window restarts once the centre has
  // moved kSettleDrift_m from where it began.
  if (std::isnan(t_settle_start_s_) || (s.centre_p - settle_centre_p_).norm() > kSettleDrift_m) {
    t_settle_start_s_ = s.t_s;
    settle_centre_p_ = s.centre_p;
  }
  // A small tolerance: the samples come at the physics step, the hold is a multiple of it.
  if (s.t_s - t_settle_start_s_ >= params_.settle_hold_s - 1e-9) {
    r.settled = true;
    r.settle_time_s = t_settle_start_s_ - t_first_s_;
    complete_ = true;
  }
  return complete_;
}

}  // namespace deckland::sim
