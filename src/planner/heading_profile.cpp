#include "deckland/planner/heading_profile.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "deckland/math/rotation.hpp"

namespace deckland::planner {

namespace {

/// One piece of constant acceleration of the turn.
struct Piece {
  double duration;
  double accel;
};

}  // namespace

HeadingTurn turn_toward(double yaw0, double rate0, double target, const TurnLimits& limits,
                        double t, double target_rate) {
  const double w = limits.max_rate_radps;
  const double a = limits.max_accel_radps2;
  // In the frame that turns with the target (at target_rate): the target is fixed there, at
  // its heading at time 0, and the UAV starts at rate0 - target_rate.
  const double err = math::wrap_angle(target - target_rate * t - yaw0);
  rate0 -= target_rate;
  // Along the turn's direction: distance d >= 0 to go, speed u (negative: the wrong way).
  const double dir = err != 0.0 ? std::copysign(1.0, err) : (rate0 < 0.0 ? -1.0 : 1.0);
  const double d = std::abs(err);
  const double u0 = std::clamp(dir * rate0, -w, w);
  double u = u0;
  std::array<Piece, 4> pieces{};
  int n = 0;
  double to_go = d;
  if (u < 0.0) {  // turning away: brake to rest first, which adds to the distance to go
    pieces[static_cast<std::size_t>(n++)] = {-u / a, a};
    to_go += u * u / (2.0 * a);
    u = 0.0;
  }
  const bool overshoots = u * u / (2.0 * a) >= to_go;
  if (overshoots) {  // too fast to stop on the target: brake to rest past it
    pieces[static_cast<std::size_t>(n++)] = {u / a, -a};
  } else {
    const double peak = std::min(w, std::sqrt(a * to_go + 0.5 * u * u));
    const double s_accel = (peak * peak - u * u) / (2.0 * a);
    const double s_brake = peak * peak / (2.0 * a);
    pieces[static_cast<std::size_t>(n++)] = {(peak - u) / a, a};
    pieces[static_cast<std::size_t>(n++)] = {
        peak > 0.0 ? std::max(0.0, to_go - s_accel - s_brake) / peak : 0.0, 0.0};
    pieces[static_cast<std::size_t>(n++)] = {peak / a, -a};
  }
  // Integrate the pieces up to t, from s = 0 at speed u0.
  double s = 0.0;
  double v = u0;
  double left = std::max(0.0, t);
  for (int i = 0; i < n && left > 0.0; ++i) {
    const Piece& p = pieces[static_cast<std::size_t>(i)];
    const double h = std::min(left, p.duration);
    s += v * h + 0.5 * p.accel * h * h;
    v += p.accel * h;
    left -= h;
  }
  if (left > 0.0) {  // after the last piece: at rest, on the target unless it overshot
    if (!overshoots) s = d;
    v = 0.0;
  }
  return {yaw0 + target_rate * t + dir * s, target_rate + dir * v};
}

}  // namespace deckland::planner
