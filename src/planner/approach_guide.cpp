#include "deckland/planner/approach_guide.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace deckland::planner {

namespace {

/// The guide's speed toward the deck at feet height h: v_la above the flare height, v_fa
/// below it and in the Flare [m/s].
double approach_speed(double h, bool in_flare, const mission::LandingProfile& p) {
  return !in_flare && h > p.flare_height_m ? p.landing_approach_velocity_mps
                                           : p.flare_approach_velocity_mps;
}

/// The rate after one step: toward -v_app, changing by at most dv_max [m/s].
double next_rate(double v, double v_app, double dv_max) {
  return v + std::clamp(-v_app - v, -dv_max, dv_max);
}

}  // namespace

ApproachGuide approach_guide(double h0_m, double v0_mps, bool in_flare,
                             const mission::LandingProfile& p, double floor_m, double hold_m) {
  ApproachGuide g;
  const double dt = mpc::kStepS;
  const double dv_max = p.guide_accel_mps2 * dt;
  double h = h0_m, v = std::isfinite(v0_mps) ? v0_mps : 0.0;
  for (int k = 0; k < mpc::kHorizon; ++k) {
    double v_app = approach_speed(h, in_flare, p);
    const double stop = std::min(hold_m, h);  // where a hold stops it
    const bool holding = std::isfinite(hold_m);
    if (holding) {
      // The fastest descent s this step that still stops at the hold at the guide
      // acceleration a: after the step (trapezoidal, as below) the distance left, d - (s_prev
      // + s) dt / 2, must hold s^2 / 2a, the exact stopping distance of steps of a dt.
      const double a = p.guide_accel_mps2;
      const double rem = (h - stop) - 0.5 * std::max(-v, 0.0) * dt;
      const double s_max =
          rem > 0.0 ? 0.5 * (-a * dt + std::sqrt(a * a * dt * dt + 8.0 * a * rem)) : 0.0;
      v_app = std::min(v_app, s_max);
    }
    const double v_prev = v;
    v = next_rate(v, v_app, dv_max);
    h = std::max(h + 0.5 * (v_prev + v) * dt, floor_m);
    const bool at_hold = holding && h <= stop;
    if (at_hold) {
      h = stop;
      v = std::max(v, 0.0);
    }
    g.feet_height_m[static_cast<std::size_t>(k)] = h;
    g.rate_mps[static_cast<std::size_t>(k)] = h > floor_m && !at_hold ? v : 0.0;
  }
  return g;
}

double approach_guide_time_to_touchdown(double h0_m, double v0_mps, bool in_flare,
                                        const mission::LandingProfile& p) {
  // approach_guide()'s rule, without a hold or floor, on a 0.01 s grid.
  constexpr double dt = 0.01, limit_s = 60.0;
  if (!std::isfinite(h0_m)) return std::numeric_limits<double>::infinity();
  if (h0_m <= 0.0) return 0.0;
  const double dv_max = p.guide_accel_mps2 * dt;
  double h = h0_m, v = std::isfinite(v0_mps) ? v0_mps : 0.0;
  for (double t = dt; t <= limit_s; t += dt) {
    const double v_prev = v;
    v = next_rate(v, approach_speed(h, in_flare, p), dv_max);
    const double h_next = h + 0.5 * (v_prev + v) * dt;
    if (h_next <= 0.0) return t - dt + dt * h / (h - h_next);
    h = h_next;
  }
  return std::numeric_limits<double>::infinity();
}

}  // namespace deckland::planner
