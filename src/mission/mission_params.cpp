#include <cmath>
#include <stdexcept>
#include <string>

#include "deckland/mission/mission_params.hpp"

namespace deckland::mission {

namespace {

void require(bool ok, const char* field, const std::string& what, double got) {
  if (!ok) {
    throw std::invalid_argument(std::string("MissionParams.") + field + ": expected " + what +
                                ", got " + std::to_string(got));
  }
}

void positive(double v, const char* field) {
  require(std::isfinite(v) && v > 0.0, field, "a finite value > 0", v);
}

void non_negative(double v, const char* field) {
  require(std::isfinite(v) && v >= 0.0, field, "a finite value >= 0", v);
}

void at_least(double v, double lo, const char* field, const char* lo_name) {
  require(std::isfinite(v) && v >= lo, field,
          std::string(">= ") + lo_name + " (" + std::to_string(lo) + ")", v);
}

}  // namespace

void MissionParams::validate(const LandingProfile& profile) const {
  profile.validate();
  const double approach_altitude_m = profile.approach_altitude_m;
  const double tracking_altitude_m = profile.tracking_altitude_m;
  const double flare_height_m = profile.flare_height_m;
  positive(link_timeout_s, "link_timeout_s");
  positive(altitude_tolerance_m, "altitude_tolerance_m");
  at_least(altitude_exit_tolerance_m, altitude_tolerance_m, "altitude_exit_tolerance_m",
           "altitude_tolerance_m");
  positive(visual_acquire_timeout_s, "visual_acquire_timeout_s");
  at_least(follow_visual_timeout_s, visual_acquire_timeout_s, "follow_visual_timeout_s",
           "visual_acquire_timeout_s");
  positive(usv_search_radius_m, "usv_search_radius_m");
  positive(usv_search_timeout_s, "usv_search_timeout_s");
  positive(stable_radius_m, "stable_radius_m");
  at_least(stable_exit_radius_m, stable_radius_m, "stable_exit_radius_m", "stable_radius_m");
  positive(stable_height_tolerance_m, "stable_height_tolerance_m");
  at_least(stable_height_exit_tolerance_m, stable_height_tolerance_m,
           "stable_height_exit_tolerance_m", "stable_height_tolerance_m");
  positive(stable_speed_mps, "stable_speed_mps");
  at_least(stable_exit_speed_mps, stable_speed_mps, "stable_exit_speed_mps", "stable_speed_mps");
  non_negative(stable_hold_s, "stable_hold_s");
  non_negative(stable_exit_debounce_s, "stable_exit_debounce_s");
  positive(landing_radius_m, "landing_radius_m");
  require(landing_radius_m <= stable_radius_m, "landing_radius_m",
          "<= stable_radius_m (" + std::to_string(stable_radius_m) + ")", landing_radius_m);
  at_least(landing_exit_radius_m, landing_radius_m, "landing_exit_radius_m", "landing_radius_m");
  positive(covariance_trace_max_m2, "covariance_trace_max_m2");
  at_least(covariance_trace_exit_m2, covariance_trace_max_m2, "covariance_trace_exit_m2",
           "covariance_trace_max_m2");
  non_negative(landing_hold_s, "landing_hold_s");
  non_negative(landing_fail_debounce_s, "landing_fail_debounce_s");
  positive(descent_measurement_timeout_s, "descent_measurement_timeout_s");
  require(std::isfinite(flare_exit_height_m) && flare_exit_height_m > flare_height_m,
          "flare_exit_height_m", "> flare_height_m (" + std::to_string(flare_height_m) + ")",
          flare_exit_height_m);
  require(tracking_altitude_m > flare_exit_height_m, "tracking_altitude_m",
          "> flare_exit_height_m (" + std::to_string(flare_exit_height_m) + ")",
          tracking_altitude_m);
  positive(flare_miss_radius_m, "flare_miss_radius_m");
  positive(flare_miss_height_m, "flare_miss_height_m");
  positive(flare_measurement_timeout_s, "flare_measurement_timeout_s");
  require(std::isfinite(min_altitude_m), "min_altitude_m", "a finite value", min_altitude_m);
  positive(climb_margin_m, "climb_margin_m");
  require(
      approach_altitude_m > min_altitude_m + climb_margin_m, "approach_altitude_m",
      "> min_altitude_m + climb_margin_m (" + std::to_string(min_altitude_m + climb_margin_m) + ")",
      approach_altitude_m);
  positive(over_pad_radius_m, "over_pad_radius_m");
  require(max_aborted_landings >= 0, "max_aborted_landings", ">= 0",
          static_cast<double>(max_aborted_landings));
  require(!std::isnan(mission_timeout_s) && mission_timeout_s > 0.0, "mission_timeout_s",
          "> 0 (infinity disables it)", mission_timeout_s);
}

}  // namespace deckland::mission
