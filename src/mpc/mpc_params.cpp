#include <cmath>
#include <stdexcept>
#include <string>

#include "deckland/mpc/mpc_params.hpp"

namespace deckland::mpc {

namespace {
void require(bool ok, const std::string& what) {
  if (!ok) {
    throw std::invalid_argument("MpcParams: " + what);
  }
}
bool positive(double v) {
  return v > 0.0 && std::isfinite(v);
}
}  // namespace

void MpcParams::validate() const {
  require(positive(bounds.max_tilt_rad) && bounds.max_tilt_rad < 1.5,
          "bounds.max_tilt_rad must be in (0, 1.5)");
  require(positive(bounds.max_horizontal_speed_mps), "bounds.max_horizontal_speed_mps must be > 0");
  require(positive(bounds.max_vertical_speed_mps), "bounds.max_vertical_speed_mps must be > 0");
  require(positive(bounds.max_euler_rate_radps), "bounds.max_euler_rate_radps must be > 0");
  require(positive(r_du), "r_du must be > 0 (R positive definite)");
  require(terminal_weight.allFinite() && (terminal_weight.array() >= 0.0).all(),
          "terminal_weight must be >= 0 and finite");
  require(positive(du_max), "du_max must be > 0");
  require(std::isfinite(min_altitude_m), "min_altitude_m must be finite");
  require(std::isfinite(water_level_z_m), "water_level_z_m must be finite");
  require(positive(slack_weight_linear), "slack_weight_linear must be > 0");
  require(positive(slack_weight_quadratic), "slack_weight_quadratic must be > 0");
  require(max_iterations > 0, "max_iterations must be > 0");
  require(realtime_iterations > 0, "realtime_iterations must be > 0");
  require(max_capped_in_row >= 0, "max_capped_in_row must be >= 0");
}

}  // namespace deckland::mpc
