#include "deckland/planner/approach_guide.hpp"

#include <algorithm>
#include <cmath>

namespace deckland::planner {

ApproachGuide approach_guide(double h0_m, double v0_mps, bool in_flare,
                             const mission::LandingProfile& p, double floor_m) {
  ApproachGuide g;
  const double dt = mpc::kStepS;
  const double dv_max = p.guide_accel_mps2 * dt;
  double h = h0_m, v = std::isfinite(v0_mps) ? v0_mps : 0.0;
  for (int k = 0; k < mpc::kHorizon; ++k) {
    const double v_app = !in_flare && h > p.flare_height_m ? p.landing_approach_velocity_mps
                                                           : p.flare_approach_velocity_mps;
    const double v_prev = v;
    v += std::clamp(-v_app - v, -dv_max, dv_max);
    h = std::max(h + 0.5 * (v_prev + v) * dt, floor_m);
    g.feet_height_m[static_cast<std::size_t>(k)] = h;
    g.rate_mps[static_cast<std::size_t>(k)] = h > floor_m ? v : 0.0;
  }
  return g;
}

}  // namespace deckland::planner
