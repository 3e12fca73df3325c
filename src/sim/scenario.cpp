#include "deckland/sim/scenario.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>

#include "deckland/sea/wave_field.hpp"
#include "deckland/usv/hydrostatics.hpp"

namespace deckland::sim {

std::string_view to_string(Method m) {
  switch (m) {
    case Method::kMpcFaa:
      return "mpc-faa";
    case Method::kMpcNoFaa:
      return "mpc-nofaa";
    case Method::kMpcNe:
      return "mpc-ne";
  }
  return "unknown";
}

std::string_view to_string(StartPhase p) {
  switch (p) {
    case StartPhase::kFull:
      return "full";
    case StartPhase::kFollow:
      return "follow";
  }
  return "unknown";
}

std::string_view to_string(BoatMode m) {
  switch (m) {
    case BoatMode::kDrift:
      return "drift";
    case BoatMode::kStraightLine:
      return "straight_line";
    case BoatMode::kSquarePath:
      return "square_path";
    case BoatMode::kHoldHeading:
      return "hold_heading";
  }
  return "unknown";
}

estimation::UsvEstimatorParams Scenario::paper_estimator_params() {
  estimation::UsvEstimatorParams p;
  const usv::UsvParams boat{};
  p.r_b_pad = boat.pad.position_b;
  p.heave_equilibrium_m = usv::still_water_equilibrium(boat).z_cog_w_m;
  return p;
}

estimation::UsvEstimatorParams Scenario::run_estimator_params() const {
  estimation::UsvEstimatorParams p = estimator;
  if (p.gnss_white_std_h_m <= 0.0) p.gnss_white_std_h_m = usv_gnss.sigma_white_h_m;
  if (p.gnss_white_std_v_m <= 0.0) p.gnss_white_std_v_m = usv_gnss.sigma_white_v_m;
  if (p.imu_heading_white_std_rad <= 0.0) p.imu_heading_white_std_rad = usv_imu.sigma_att_white_rad;
  return p;
}

control::FlightControllerParams Scenario::paper_controller_params() {
  control::FlightControllerParams c = control::FlightControllerParams::from_uav(uav::UavParams{});
  c.se3.kq = Eigen::Vector3d(10.0, 10.0, 10.0);
  return c;
}

namespace {

void require(bool ok, const std::string& field, const std::string& expected, double got) {
  if (!ok) {
    throw std::invalid_argument("Scenario." + field + ": expected " + expected + ", got " +
                                std::to_string(got));
  }
}

bool whole_steps(double rate_hz, double dt_s) {
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz)) return false;
  const double n = 1.0 / (rate_hz * dt_s);
  return n >= 1.0 - 1e-9 && std::abs(n - std::round(n)) < 1e-6;
}

}  // namespace

void Scenario::validate_physics() const {
  // Valid-looking values that no sea can have: a component steeper than the breaking limit
  // of a progressive wave, H / L = 1/7 (Michell 1893; Stokes' limiting wave, 0.142), or a UAV
  // that starts below the highest crest (the sum of the component amplitudes bounds the
  // Gerstner surface's elevation).
  const sea::WaveField field(waves);
  double crest_m = 0.0;
  for (int i = 0; i < field.num_components(); ++i) {
    const sea::WaveComponent& c = field.component(i);
    crest_m += c.amplitude_m;
    if (c.wavenumber_radpm <= 0.0) continue;
    const double length_m = 2.0 * std::numbers::pi / c.wavenumber_radpm;
    const double height_m = 2.0 * c.amplitude_m;
    if (height_m > length_m / 7.0) {
      char msg[320];
      std::snprintf(msg, sizeof msg,
                    "sea.amplitude_m, sea.period_s: expected waves below the breaking limit "
                    "H/L = 1/7 (Michell 1893), got component %d of %.2f s: %.2f m high on a "
                    "%.2f m wavelength (H/L = %.2f; at most %.2f m high)",
                    i + 1, 2.0 * std::numbers::pi / c.omega_radps, height_m, length_m,
                    height_m / length_m, length_m / 7.0);
      throw std::invalid_argument(msg);
    }
  }
  if (start_phase == StartPhase::kFull && !(uav_start.altitude_m > crest_m)) {
    char msg[200];
    std::snprintf(msg, sizeof msg,
                  "uav.start.altitude_m: expected a start above the highest crest of the sea "
                  "(%.2f m, the sum of its component amplitudes), got %.2f m",
                  crest_m, uav_start.altitude_m);
    throw std::invalid_argument(msg);
  }
}

void Scenario::validate() const {
  const double dt = flight.dt_s;
  require(dt > 0.0 && std::isfinite(dt), "flight.dt_s", "a positive step", dt);
  const double usv_steps = usv.dt_s / dt;
  require(std::abs(usv_steps - std::round(usv_steps)) < 1e-6 && usv_steps >= 1.0 - 1e-9, "usv.dt_s",
          "a whole number of UAV physics steps", usv.dt_s);
  require(whole_steps(rates.position_control_hz, dt), "rates.position_control_hz",
          "a rate whose period is a whole number of UAV physics steps", rates.position_control_hz);
  require(whole_steps(rates.rate_control_hz, dt), "rates.rate_control_hz",
          "a rate whose period is a whole number of UAV physics steps", rates.rate_control_hz);
  require(whole_steps(rates.mission_hz, dt), "rates.mission_hz",
          "a rate whose period is a whole number of UAV physics steps", rates.mission_hz);
  require(whole_steps(rates.uav_imu_hz, dt), "rates.uav_imu_hz",
          "a rate whose period is a whole number of UAV physics steps", rates.uav_imu_hz);
  require(whole_steps(rates.range_finder_hz, dt), "rates.range_finder_hz",
          "a rate whose period is a whole number of UAV physics steps", rates.range_finder_hz);
  require(whole_steps(rates.trace_hz, dt), "rates.trace_hz",
          "a rate whose period is a whole number of UAV physics steps", rates.trace_hz);
  require(rates.mission_hz >= planner.follow_rate_hz - 1e-9, "rates.mission_hz",
          "at least planner.follow_rate_hz", rates.mission_hz);
  require(std::isfinite(time_limit_s) && time_limit_s > 0.0, "time_limit_s", "a positive time",
          time_limit_s);
  if (method == Method::kMpcNe && start_phase != StartPhase::kFollow) {
    throw std::invalid_argument(
        "Scenario.start_phase: method mpc-ne needs start_phase follow (MPC-NE sees the boat "
        "only through the AprilTag and cannot approach it, paper 5.6)");
  }
  mpc_ne.deck.validate();
  mpc_ne.planner.validate();
  require(std::isfinite(usv_history_s) && usv_history_s >= 0.0, "usv_history_s", "a time >= 0",
          usv_history_s);
  require(std::isfinite(max_after_contact_s) && max_after_contact_s >= 0.0, "max_after_contact_s",
          "a time >= 0", max_after_contact_s);
  require(std::isfinite(abort_hold_s) && abort_hold_s >= 0.0, "abort_hold_s", "a time >= 0",
          abort_hold_s);
  require(faults.size() <= static_cast<std::size_t>(kMaxFaults), "faults",
          "at most " + std::to_string(kMaxFaults) + " faults", static_cast<double>(faults.size()));
  for (std::size_t i = 0; i < faults.size(); ++i) {
    faults[i].validate("Scenario.faults[" + std::to_string(i) + "]");
  }
  require(std::isfinite(uav_start.distance_m) && uav_start.distance_m >= 0.0,
          "uav_start.distance_m", "a distance >= 0", uav_start.distance_m);
  require(std::isfinite(uav_start.bearing_rad), "uav_start.bearing_rad", "a finite angle",
          uav_start.bearing_rad);
  require(std::isfinite(uav_start.heading_rad), "uav_start.heading_rad", "a finite angle",
          uav_start.heading_rad);
  require(std::isfinite(uav_start.altitude_m) && uav_start.altitude_m > 0.0, "uav_start.altitude_m",
          "a positive altitude", uav_start.altitude_m);
  validate_physics();
  require(boat.start_xy_w.allFinite(), "boat.start_xy_w", "finite coordinates", 0.0);
  require(std::isfinite(boat.start_heading_rad), "boat.start_heading_rad", "a finite angle",
          boat.start_heading_rad);
  require(std::isfinite(boat.start_speed_mps), "boat.start_speed_mps", "a finite speed",
          boat.start_speed_mps);
  require(std::isfinite(boat.speed_mps) && boat.speed_mps >= 0.0, "boat.speed_mps", "a speed >= 0",
          boat.speed_mps);
  require(std::isfinite(boat.line_length_m) && boat.line_length_m > 0.0, "boat.line_length_m",
          "a positive length", boat.line_length_m);
  require(std::isfinite(boat.square_side_m) && boat.square_side_m > 0.0, "boat.square_side_m",
          "a positive length", boat.square_side_m);
  require(std::isfinite(boat.hold_heading_rad), "boat.hold_heading_rad", "a finite angle",
          boat.hold_heading_rad);
  require(std::isfinite(boat.autopilot_period_s) && boat.autopilot_period_s > 0.0,
          "boat.autopilot_period_s", "a positive period", boat.autopilot_period_s);
  require(std::isfinite(plan_init.reset_position_m) && plan_init.reset_position_m >= 0.0,
          "planner.plan_init.reset_position_m", "a distance >= 0", plan_init.reset_position_m);
  require(std::isfinite(plan_init.reset_velocity_mps) && plan_init.reset_velocity_mps >= 0.0,
          "planner.plan_init.reset_velocity_mps", "a speed >= 0", plan_init.reset_velocity_mps);
  require(std::isfinite(plan_init.reset_attitude_rad) && plan_init.reset_attitude_rad >= 0.0,
          "planner.plan_init.reset_attitude_rad", "an angle >= 0", plan_init.reset_attitude_rad);
  require(std::isfinite(success.pad_margin_m) && success.pad_margin_m >= 0.0,
          "success.pad_margin_m", "a margin >= 0", success.pad_margin_m);
  require(std::isfinite(success.max_vertical_impact_mps) && success.max_vertical_impact_mps > 0.0,
          "success.max_vertical_impact_mps", "a positive speed", success.max_vertical_impact_mps);
  require(std::isfinite(success.max_roll_error_deg) && success.max_roll_error_deg > 0.0,
          "success.max_roll_error_deg", "a positive angle", success.max_roll_error_deg);
  require(std::isfinite(success.max_pitch_error_deg) && success.max_pitch_error_deg > 0.0,
          "success.max_pitch_error_deg", "a positive angle", success.max_pitch_error_deg);
  require(std::isfinite(success.max_bounce_m) && success.max_bounce_m > 0.0, "success.max_bounce_m",
          "a positive height", success.max_bounce_m);
  require(std::isfinite(success.settle_hold_s) && success.settle_hold_s > 0.0,
          "success.settle_hold_s", "a positive time", success.settle_hold_s);
}

}  // namespace deckland::sim
