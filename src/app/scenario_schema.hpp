#pragma once
/// @file
/// The scenario files' schema, written once: every key with its type, range, unit and default
/// (the module structs' fields), as templates over a visitor V that either reads a YAML map
/// into the structs (scenario_loader.cpp's Reader) or writes them into the run.json echo (its
/// Writer). A visitor has map(key) and finish() for a nested block, kReading, and one method
/// per kind of value (number, integer, boolean, text, degrees, choice, vec, bias); a reader
/// leaves a field as it is when its key is absent.

#include <cmath>
#include <initializer_list>
#include <numbers>
#include <string>
#include <utility>

#include "deckland/app/landing_profile_keys.hpp"
#include "deckland/app/yaml_config.hpp"
#include "deckland/sea/sea_state.hpp"
#include "deckland/sim/scenario.hpp"

namespace deckland::app::schema {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kBig = 1e9;  ///< "unbounded" upper limit of a range

template <class E>
using Options = std::initializer_list<std::pair<const char*, E>>;

template <class V>
void visit_latency(V& v, const char* key, sensing::LatencyParams& p) {
  auto m = v.map(key);
  m.number("min_s", p.min_s, 0.0, 10.0);
  m.number("mean_s", p.mean_s, 0.0, 10.0);
  m.number("std_s", p.std_s, 0.0, 10.0);
  m.finish();
}

template <class V>
void visit_loss(V& v, const char* key, sensing::BurstLossParams& p) {
  auto m = v.map(key);
  m.number("p_loss_good", p.p_loss_good, 0.0, 1.0);
  m.number("p_loss_bad", p.p_loss_bad, 0.0, 1.0);
  m.number("mean_good_s", p.mean_good_s, 1e-3, kBig);
  m.number("mean_bad_s", p.mean_bad_s, 0.0, kBig);
  m.finish();
}

template <class V>
void visit_sea(V& v, sea::WaveParams& p) {
  auto m = v.map("sea");
  if constexpr (V::kReading) {
    // A Table 2 preset sets amplitude and period; explicit keys then override them.
    std::string preset;
    m.yaml().choice("preset", preset,
                    {"calm", "smooth", "slight", "moderate", "rough", "very_rough"});
    if (!preset.empty()) {
      const sea::WaveParams w = sea::sea_state_preset(*sea::sea_state_from_string(preset));
      p.amplitude_m = w.amplitude_m;
      p.period_s = w.period_s;
    }
  }
  m.choice("model", p.model,
           Options<sea::SpectrumModel>{{"cwr", sea::SpectrumModel::kCwr},
                                       {"pms", sea::SpectrumModel::kPms}});
  m.number("amplitude_m", p.amplitude_m, 0.0, 4.0);
  m.number("period_s", p.period_s, 0.5, 30.0);
  m.integer("components", p.components, 1, sea::kMaxWaveComponents);
  m.number("scale", p.scale, 0.01, 10.0);
  m.degrees("direction_deg", p.direction_rad, -360.0, 360.0);
  m.degrees("angle_deg", p.angle_rad, 0.0, 90.0);
  m.number("steepness", p.steepness, 0.0, 1.0);
  m.number("gain", p.gain, 0.0, 100.0);
  m.number("ramp_s", p.ramp_s, 0.0, 600.0);
  m.finish();
}

template <class V>
void visit_usv(V& v, sim::BoatMission& b) {
  auto m = v.map("usv");
  m.choice("mode", b.mode,
           Options<sim::BoatMode>{{"drift", sim::BoatMode::kDrift},
                                  {"straight", sim::BoatMode::kStraightLine},
                                  {"square", sim::BoatMode::kSquarePath},
                                  {"heading", sim::BoatMode::kHoldHeading}});
  m.number("speed_mps", b.speed_mps, 0.0, 10.0);
  m.degrees("heading_deg", b.hold_heading_rad, -360.0, 360.0);
  m.number("line_length_m", b.line_length_m, 1.0, 1e5);
  m.number("square_side_m", b.square_side_m, 5.0, 1e4);
  m.boolean("square_loop", b.square_loop);
  m.vec("current_mps", b.current.velocity_w, -3.0, 3.0);
  m.vec("current_oscillation_mps", b.current.oscillation_w, -3.0, 3.0);
  m.number("current_period_s", b.current.period_s, 1.0, 1e6);
  auto s = m.map("start");
  s.number("x_m", b.start_xy_w.x(), -1e5, 1e5);
  s.number("y_m", b.start_xy_w.y(), -1e5, 1e5);
  s.degrees("heading_deg", b.start_heading_rad, -360.0, 360.0);
  s.number("speed_mps", b.start_speed_mps, 0.0, 10.0);
  s.finish();
  m.finish();
}

template <class V>
void visit_uav(V& v, sim::Scenario& sc) {
  auto m = v.map("uav");
  m.number("mass_kg", sc.uav.mass_kg, 0.3, 30.0);
  m.number("drag_quadratic", sc.uav.drag_quadratic, 0.0, 10.0);
  auto s = m.map("start");
  s.number("distance_m", sc.uav_start.distance_m, 0.0, 2000.0);
  s.degrees("bearing_deg", sc.uav_start.bearing_rad, -360.0, 360.0);
  s.number("altitude_m", sc.uav_start.altitude_m, 0.5, 100.0);
  s.degrees("heading_deg", sc.uav_start.heading_rad, -360.0, 360.0);
  s.finish();
  auto w = m.map("wind");
  sim::WindParams& wp = sc.flight.wind;
  w.boolean("enabled", wp.enabled);
  w.vec("mean_mps", wp.mean_w, -40.0, 40.0);
  w.vec("gust_std_mps", wp.gust_std_mps, 0.0, 20.0);
  w.vec("gust_time_constant_s", wp.gust_time_constant_s, 0.01, 1e4);
  w.boolean("start_stationary", wp.start_stationary);
  w.finish();
  m.finish();
}

template <class V>
void visit_sensors(V& v, sim::Scenario& sc) {
  auto m = v.map("sensors");
  {
    auto g = m.map("gnss");
    sensing::UsvGnssParams& p = sc.usv_gnss;
    g.number("rate_hz", p.rate_hz, 0.1, 100.0);
    g.number("sigma_white_h_m", p.sigma_white_h_m, 0.0, 100.0);
    g.bias("bias_h", p.bias_h, "sigma_m", 1.0, 100.0);
    g.number("sigma_white_v_m", p.sigma_white_v_m, 0.0, 100.0);
    g.bias("bias_v", p.bias_v, "sigma_m", 1.0, 100.0);
    g.boolean("output_velocity", p.output_velocity);
    g.number("sigma_vel_h_mps", p.sigma_vel_h_mps, 0.0, 10.0);
    g.number("sigma_vel_v_mps", p.sigma_vel_v_mps, 0.0, 10.0);
    g.vec("antenna_b_m", p.r_b_antenna, -10.0, 10.0);
    visit_latency(g, "latency", p.latency);
    visit_loss(g, "dropout", p.dropout);
    g.finish();
  }
  {
    auto i = m.map("imu");
    sensing::UsvImuParams& p = sc.usv_imu;
    i.number("rate_hz", p.rate_hz, 0.1, 1000.0);
    i.degrees("sigma_att_white_deg", p.sigma_att_white_rad, 0.0, 30.0);
    i.bias("att_tilt_bias", p.att_tilt_bias, "sigma_deg", kDeg, 30.0);
    i.bias("att_yaw_bias", p.att_yaw_bias, "sigma_deg", kDeg, 90.0);
    i.number("gyro_noise_density", p.gyro_noise_density, 0.0, 1.0);
    i.boolean("output_specific_force", p.output_specific_force);
    i.number("accel_noise_density", p.accel_noise_density, 0.0, 10.0);
    visit_latency(i, "latency", p.latency);
    visit_loss(i, "dropout", p.dropout);
    i.finish();
  }
  {
    auto l = m.map("link");
    visit_latency(l, "latency", sc.link.latency);
    visit_loss(l, "loss", sc.link.loss);
    l.finish();
  }
  {
    auto a = m.map("apriltag");
    sensing::AprilTagParams& p = sc.apriltag;
    a.number("rate_hz", p.rate_hz, 0.1, 200.0);
    a.number("tag_size_m", p.tag_size_m, 0.01, 10.0);
    a.number("min_range_m", p.min_range_m, 0.0, 100.0);
    a.number("max_range_m", p.max_range_m, 0.0, 1000.0);
    a.number("min_tag_px", p.min_tag_px, 0.0, 2000.0);
    a.number("sigma_px", p.sigma_px, 0.0, 100.0);
    a.degrees("max_view_angle_deg", p.max_view_angle_rad, 0.0, 90.0);
    a.degrees("sigma_extrinsic_deg", p.sigma_extrinsic_rad, 0.0, 30.0);
    a.number("sigma_scale", p.sigma_scale, 0.0, 1.0);
    a.number("outlier_probability", p.outlier_probability, 0.0, 1.0);
    a.number("outlier_scale", p.outlier_scale, 1.0, 1000.0);
    visit_latency(a, "latency", p.latency);
    visit_loss(a, "dropout", p.dropout);
    a.finish();
  }
  {
    auto u = m.map("uvdar");
    sensing::UvdarParams& p = sc.uvdar;
    u.number("rate_hz", p.rate_hz, 0.1, 200.0);
    u.number("min_range_m", p.min_range_m, 0.0, 100.0);
    u.number("max_range_m", p.max_range_m, 0.0, 1000.0);
    u.degrees("half_fov_deg", p.half_fov_rad, 1.0, 90.0);
    u.number("led_baseline_m", p.led_baseline_m, 0.01, 20.0);
    u.number("sigma_px", p.sigma_px, 0.0, 100.0);
    u.number("min_sigma_range_m", p.min_sigma_range_m, 0.0, 10.0);
    u.degrees("sigma_extrinsic_deg", p.sigma_extrinsic_rad, 0.0, 30.0);
    u.number("outlier_probability", p.outlier_probability, 0.0, 1.0);
    u.number("outlier_scale", p.outlier_scale, 1.0, 1000.0);
    u.boolean("output_yaw", p.output_yaw);
    visit_latency(u, "latency", p.latency);
    visit_loss(u, "dropout", p.dropout);
    u.finish();
  }
  {
    auto o = m.map("odometry");
    sensing::UavOdometryParams& p = sc.uav_odometry;
    o.number("rate_hz", p.rate_hz, 0.1, 1000.0);
    o.number("sigma_pos_white_m", p.sigma_pos_white_m, 0.0, 100.0);
    o.bias("pos_bias_h", p.pos_bias_h, "sigma_m", 1.0, 100.0);
    o.bias("pos_bias_v", p.pos_bias_v, "sigma_m", 1.0, 100.0);
    o.number("sigma_vel_white_mps", p.sigma_vel_white_mps, 0.0, 10.0);
    o.bias("vel_bias", p.vel_bias, "sigma_mps", 1.0, 10.0);
    o.degrees("sigma_att_white_deg", p.sigma_att_white_rad, 0.0, 30.0);
    o.bias("tilt_bias", p.tilt_bias, "sigma_deg", kDeg, 30.0);
    o.bias("yaw_bias", p.yaw_bias, "sigma_deg", kDeg, 90.0);
    o.number("sigma_rate_white_radps", p.sigma_rate_white_radps, 0.0, 10.0);
    o.integer("drift_order", p.drift_order, 1, 2);
    visit_latency(o, "latency", p.latency);
    visit_loss(o, "dropout", p.dropout);
    o.finish();
  }
  {
    auto i = m.map("uav_imu");
    i.number("accel_noise_std_mps2", sc.uav_imu.accel_noise_std_mps2, 0.0, 100.0);
    i.number("gyro_noise_std_radps", sc.uav_imu.gyro_noise_std_radps, 0.0, 10.0);
    i.finish();
  }
  {
    auto r = m.map("range_finder");
    r.number("min_range_m", sc.range_finder.min_range_m, 0.0, 10.0);
    r.number("max_range_m", sc.range_finder.max_range_m, 0.01, 1000.0);
    r.number("noise_std_m", sc.range_finder.noise_std_m, 0.0, 10.0);
    r.boolean("sees_water", sc.range_finder.sees_water);
    r.finish();
  }
  m.finish();
}

template <class V>
void visit_estimator(V& v, sim::Scenario& sc) {
  estimation::UsvEstimatorParams& p = sc.estimator;
  auto m = v.map("estimator");
  m.boolean("use_range_finder", sc.estimator_uses_range_finder);
  m.boolean("identify_frequencies", p.identify_frequencies);
  m.boolean("identification_on_worker", sc.identification_on_worker);
  m.number("identification_delay_s", sc.identification.delay_s, 0.0, 60.0);
  m.boolean("identification_deterministic", sc.identification.deterministic);
  {
    // The oscillators' frequencies before the first identification (three components).
    Eigen::Vector3d prior(p.initial_frequencies.omega_radps[0],
                          p.initial_frequencies.omega_radps[1],
                          p.initial_frequencies.omega_radps[2]);
    m.vec("prior_wave_frequencies_radps", prior, 0.0, 20.0);
    m.number("measurement_noise_scale", p.measurement_noise_scale, 0.1, 10.0);
    for (int i = 0; i < 3; ++i)
      p.initial_frequencies.omega_radps[static_cast<std::size_t>(i)] = prior(i);
  }
  m.number("reidentify_period_s", p.reidentify_period_s, 0.1, 1e4);
  m.number("identifier_window_s", p.identifier.window_s, 5.0, 300.0);
  m.boolean("directional_identification", p.identifier.directional);
  m.number("directional_window_s", p.identifier.directional_window_s, 10.0, 400.0);
  m.number("wave_damping_ratio", p.model.wave_damping_ratio, 0.001, 1.0);
  m.number("surge_accel_psd", p.model.surge.accel_noise_psd, 0.0, 100.0);
  m.number("sway_accel_psd", p.model.sway.accel_noise_psd, 0.0, 100.0);
  m.number("surge_drift_accel_std", p.model.surge.drift_accel_std, 0.0, 10.0);
  m.number("sway_drift_accel_std", p.model.sway.drift_accel_std, 0.0, 10.0);
  m.number("surge_drift_accel_tau_s", p.model.surge.drift_accel_tau_s, 0.01, 1000.0);
  m.number("sway_drift_accel_tau_s", p.model.sway.drift_accel_tau_s, 0.01, 1000.0);
  m.number("max_delay_s", p.max_delay_s, 0.01, 10.0);
  m.number("gate_probability", p.gate_probability, 0.5, 1.0);
  m.integer("max_consecutive_rejections", p.max_consecutive_rejections, 1, 100000);
  m.number("specific_force_model_std_mps2", p.specific_force_model_std_mps2, 0.0, 100.0);
  m.finish();
}

template <class V>
void visit_mission(V& v, sim::Scenario& sc) {
  auto m = v.map("mission");
  mission::MissionParams& p = sc.mission;
  m.number("link_timeout_s", p.link_timeout_s, 0.01, 1e4);
  m.number("altitude_tolerance_m", p.altitude_tolerance_m, 0.01, 100.0);
  m.number("visual_acquire_timeout_s", p.visual_acquire_timeout_s, 0.01, 100.0);
  m.number("follow_visual_timeout_s", p.follow_visual_timeout_s, 0.01, 100.0);
  m.number("usv_search_radius_m", p.usv_search_radius_m, 0.01, 1000.0);
  m.number("usv_search_timeout_s", p.usv_search_timeout_s, 0.01, 1e4);
  m.number("stable_radius_m", p.stable_radius_m, 0.01, 100.0);
  m.number("stable_height_tolerance_m", p.stable_height_tolerance_m, 0.01, 100.0);
  m.number("stable_speed_mps", p.stable_speed_mps, 0.01, 100.0);
  m.number("stable_hold_s", p.stable_hold_s, 0.0, 100.0);
  m.number("landing_radius_m", p.landing_radius_m, 0.01, 100.0);
  m.number("landing_exit_radius_m", p.landing_exit_radius_m, 0.01, 100.0);
  m.number("covariance_trace_max_m2", p.covariance_trace_max_m2, 1e-6, 100.0);
  m.number("covariance_trace_exit_m2", p.covariance_trace_exit_m2, 1e-6, 100.0);
  m.number("landing_hold_s", p.landing_hold_s, 0.0, 100.0);
  m.number("landing_fail_debounce_s", p.landing_fail_debounce_s, 0.0, 100.0);
  m.number("descent_measurement_timeout_s", p.descent_measurement_timeout_s, 0.01, 100.0);
  m.number("flare_exit_height_m", p.flare_exit_height_m, 0.05, 100.0);
  m.number("flare_miss_radius_m", p.flare_miss_radius_m, 0.01, 100.0);
  m.number("flare_measurement_timeout_s", p.flare_measurement_timeout_s, 0.01, 100.0);
  m.number("min_altitude_m", p.min_altitude_m, 0.0, 100.0);
  m.integer("max_aborted_landings", p.max_aborted_landings, 0, 1000);
  m.number("mission_timeout_s", p.mission_timeout_s, 1.0, 1e6);
  {
    auto t = m.map("touchdown");
    mission::TouchdownParams& d = sc.touchdown;
    t.number("thrust_ratio_max", d.thrust_ratio_max, 0.01, 1.0);
    t.number("support_residual_min_mps2", d.support_residual_min_mps2, 0.01, 100.0);
    t.number("impact_residual_min_mps2", d.impact_residual_min_mps2, 0.01, 1000.0);
    t.number("range_tolerance_m", d.range_tolerance_m, 0.001, 10.0);
    t.integer("min_votes", d.min_votes, 1, 3);
    t.boolean("range_veto", d.range_veto);
    t.number("persistence_s", d.persistence_s, 0.0, 10.0);
    t.finish();
  }
  {
    auto f = m.map("feasibility");
    mission::FeasibilityLimits& l = sc.feasibility;
    f.number("max_horizontal_speed_mps", l.max_horizontal_speed_mps, 0.01, 100.0);
    f.number("max_vertical_speed_mps", l.max_vertical_speed_mps, 0.01, 100.0);
    f.degrees("max_tilt_deg", l.max_tilt_rad, 1.0, 89.0);
    f.number("max_euler_rate_radps", l.max_euler_rate_radps, 0.01, 100.0);
    f.number("max_thrust_to_weight", l.max_thrust_to_weight, 0.01, 100.0);
    f.number("min_thrust_to_weight", l.min_thrust_to_weight, 0.0, 100.0);
    f.boolean("check_attitude", l.check_attitude);
    f.finish();
  }
  m.finish();
}

template <class V>
void visit_planner(V& v, planner::PlannerParams& p, sim::PlanInit& init,
                   control::DisturbanceObserverParams& dob, planner::TouchdownTimingParams& tt) {
  auto m = v.map("planner");
  m.boolean("tilt_consistent_reference", p.tilt_consistent_reference);
  m.number("navigation_rate_hz", p.navigation_rate_hz, 0.1, 1000.0);
  m.number("follow_rate_hz", p.follow_rate_hz, 0.1, 1000.0);
  m.number("approach_speed_mps", p.approach_speed_mps, 0.01, 50.0);
  m.number("climb_speed_mps", p.climb_speed_mps, 0.01, 50.0);
  m.number("reference_accel_mps2", p.reference_accel_mps2, 0.01, 50.0);
  m.number("reference_yaw_rate_radps", p.reference_yaw_rate_radps, 0.01, 10.0);
  m.number("reference_yaw_accel_radps2", p.reference_yaw_accel_radps2, 0.01, 100.0);
  m.number("flare_floor_m", p.flare_floor_m, 0.0, 10.0);
  m.number("over_pad_margin_m", p.over_pad_margin_m, 0.0, 100.0);
  // The MPC's initial state (sim::PlanInit): the names are to_string(PlanInit::Mode)'s.
  auto i = m.map("plan_init");
  i.choice(
      "mode", init.mode,
      Options<sim::PlanInit::Mode>{{"measured", sim::PlanInit::Mode::kMeasured},
                                   {"reference_attitude", sim::PlanInit::Mode::kReferenceAttitude},
                                   {"reference", sim::PlanInit::Mode::kReference}});
  i.number("reset_position_m", init.reset_position_m, 0.0, 100.0);
  i.number("reset_velocity_mps", init.reset_velocity_mps, 0.0, 100.0);
  i.degrees("reset_attitude_deg", init.reset_attitude_rad, 0.0, 180.0);
  i.finish();
  // The external-acceleration observer of the offset-free MPC (control/disturbance_observer.hpp).
  auto d = m.map("disturbance_observer");
  d.boolean("enabled", dob.enabled);
  d.number("bandwidth_radps", dob.bandwidth_radps, 0.01, 100.0);
  d.number("max_accel_mps2", dob.max_accel_mps2, 0.01, 100.0);
  d.number("max_gap_s", dob.max_gap_s, 0.001, 10.0);
  d.finish();
  // MPC-FAA's touchdown timing (planner/touchdown_timing.hpp).
  auto tm = m.map("touchdown_timing");
  tm.boolean("enabled", tt.enabled);
  tm.number("max_wait_s", tt.max_wait_s, 0.0, 30.0);
  tm.number("hold_feet_height_m", tt.hold_feet_height_m, 0.05, 20.0);
  tm.number("wait_cost_per_s", tt.wait_cost_per_s, 0.0, 1000.0);
  tm.number("tilt_weight", tt.tilt_weight, 0.0, 1000.0);
  tm.finish();
  m.finish();
}

template <class V>
void visit_mpc(V& v, mpc::MpcParams& p) {
  auto m = v.map("mpc");
  m.number("r_du", p.r_du, 0.0, 1e6);
  m.number("du_max", p.du_max, 1e-3, 1.0);
  m.number("min_altitude_m", p.min_altitude_m, -100.0, 100.0);
  m.integer("max_iterations", p.max_iterations, 1, 1000000);
  m.integer("realtime_iterations", p.realtime_iterations, 1, 1000000);
  m.integer("max_capped_in_row", p.max_capped_in_row, 0, 1000000);
  auto b = m.map("bounds");
  b.degrees("max_tilt_deg", p.bounds.max_tilt_rad, 1.0, 89.0);
  b.number("max_horizontal_speed_mps", p.bounds.max_horizontal_speed_mps, 0.01, 100.0);
  b.number("max_vertical_speed_mps", p.bounds.max_vertical_speed_mps, 0.01, 100.0);
  b.number("max_euler_rate_radps", p.bounds.max_euler_rate_radps, 0.01, 100.0);
  b.finish();
  m.finish();
}

template <class V>
void visit_success(V& v, sim::SuccessCriteria& s) {
  auto m = v.map("success");
  m.number("pad_margin_m", s.pad_margin_m, 0.0, 10.0);
  m.number("max_vertical_impact_mps", s.max_vertical_impact_mps, 0.0, 100.0);
  m.number("max_roll_error_deg", s.max_roll_error_deg, 0.0, 180.0);
  m.number("max_pitch_error_deg", s.max_pitch_error_deg, 0.0, 180.0);
  m.boolean("forbid_water_contact", s.forbid_water_contact);
  m.boolean("forbid_hull_contact", s.forbid_hull_contact);
  m.number("max_bounce_m", s.max_bounce_m, 0.001, 10.0);
  m.number("settle_hold_s", s.settle_hold_s, 0.01, 60.0);
  m.finish();
}

/// The MPC-NE baseline's choices that its authors' code does not fix (issue 14).
template <class V>
void visit_mpc_ne(V& v, sim::MpcNeParams& p) {
  auto m = v.map("mpc_ne");
  m.number("min_observation_s", p.integration.min_observation_s, 0.0, 100.0);
  m.number("tag_loss_bridge_s", p.integration.tag_loss_bridge_s, 0.0, 60.0);
  m.number("max_closing_mps", p.planner.max_closing_mps, 0.0, 10.0);
  m.number("max_descent_mps", p.planner.mpc.max_descent_mps, 0.1, 10.0);
  m.finish();
}

/// One injected fault (sim::FaultSpec): its type, its start (`at_s`, or `on` a mission state
/// with `delay_s`), `duration_s` (absent: to the end of the run) and the type's parameters.
/// `magnitude` is in the type's unit (sim::magnitude_range), degrees for boat_turn.
template <class V>
void visit_fault(V& m, sim::FaultSpec& f) {
  Options<sim::FaultType> types{{"gnss_outage", sim::FaultType::kGnssOutage},
                                {"gnss_jump", sim::FaultType::kGnssJump},
                                {"link_outage", sim::FaultType::kLinkOutage},
                                {"link_latency", sim::FaultType::kLinkLatency},
                                {"tag_occlusion", sim::FaultType::kTagOcclusion},
                                {"visual_occlusion", sim::FaultType::kVisualOcclusion},
                                {"tag_outliers", sim::FaultType::kTagOutliers},
                                {"usv_imu_frozen", sim::FaultType::kUsvImuFrozen},
                                {"usv_imu_nan", sim::FaultType::kUsvImuNan},
                                {"odometry_jump", sim::FaultType::kOdometryJump},
                                {"wind", sim::FaultType::kWind},
                                {"rotor_weak", sim::FaultType::kRotorWeak},
                                {"boat_turn", sim::FaultType::kBoatTurn}};
  Options<mission::State> states{{"get_altitude", mission::State::kGetAltitude},
                                 {"approach", mission::State::kApproach},
                                 {"tracking", mission::State::kTracking},
                                 {"tracking_stable", mission::State::kTrackingStable},
                                 {"descent", mission::State::kDescent},
                                 {"flare", mission::State::kFlare},
                                 {"climb", mission::State::kClimb}};
  if constexpr (V::kReading) {
    if (!m.has("type")) {
      throw ConfigError(m.yaml().where("type") + ": expected a fault type, got nothing");
    }
    if (m.has("on") && m.has("at_s")) {
      throw ConfigError(m.yaml().where("on") + ": expected either 'on' or 'at_s', got both");
    }
  }
  m.choice("type", f.type, types);
  if (m.has("on") || (!V::kReading && f.on_state)) {
    mission::State st = f.on_state.value_or(mission::State::kDescent);
    m.choice("on", st, states);
    f.on_state = st;
    m.number("delay_s", f.start_s, 0.0, 1e6);
  } else {
    m.number("at_s", f.start_s, 0.0, 1e6);
  }
  m.number("duration_s", f.duration_s, 1e-3, 1e6);
  const sim::MagnitudeRange r = sim::magnitude_range(f.type);
  if constexpr (V::kReading) {
    if (!r.used && m.has("magnitude")) {
      throw ConfigError(m.yaml().where("magnitude") + ": expected no magnitude for " +
                        std::string(sim::to_string(f.type)) + ", got one");
    }
  }
  if (r.used && f.type == sim::FaultType::kBoatTurn) {
    m.degrees("magnitude", f.magnitude, -180.0, 180.0);
  } else if (r.used && (V::kReading || !std::isnan(f.magnitude))) {
    m.number("magnitude", f.magnitude, r.lo, r.hi);
  }
  if (f.type == sim::FaultType::kTagOutliers) m.number("probability", f.probability, 0.0, 1.0);
  if (f.type == sim::FaultType::kGnssJump || f.type == sim::FaultType::kOdometryJump ||
      f.type == sim::FaultType::kWind) {
    m.degrees("direction_deg", f.direction_rad, -360.0, 360.0);
  }
  if (f.type == sim::FaultType::kWind) m.number("gust_std_mps", f.gust_std_mps, 0.0, 20.0);
  if (f.type == sim::FaultType::kRotorWeak) m.integer("rotor", f.rotor, 0, 3);
}

/// The whole schema. `randomize` and `seed` are handled by load_scenario before this.
template <class V>
void visit_scenario(V& v, sim::Scenario& s, std::string& description) {
  v.text("name", s.name);
  v.text("description", description);
  // The echo writes the first name of a value: "mpc-nofaa" is canonical, "mpc-no-faa" an
  // alias kept for older files.
  v.choice("method", s.method,
           Options<sim::Method>{{"mpc-faa", sim::Method::kMpcFaa},
                                {"mpc-nofaa", sim::Method::kMpcNoFaa},
                                {"mpc-no-faa", sim::Method::kMpcNoFaa},
                                {"mpc-ne", sim::Method::kMpcNe}});
  v.choice("start_phase", s.start_phase,
           Options<sim::StartPhase>{{"full", sim::StartPhase::kFull},
                                    {"follow", sim::StartPhase::kFollow}});
  v.number("time_limit_s", s.time_limit_s, 1.0, 3600.0);
  v.number("max_after_contact_s", s.max_after_contact_s, 0.0, 60.0);
  v.number("abort_hold_s", s.abort_hold_s, 0.0, 600.0);
  v.number("usv_history_s", s.usv_history_s, 0.0, 3600.0);
  visit_sea(v, s.waves);
  visit_usv(v, s.boat);
  visit_uav(v, s);
  visit_sensors(v, s);
  visit_estimator(v, s);
  {
    // h_a, h_t, v_la, v_fa, the flare height, the guide acceleration and the alignment
    // time: mission::LandingProfile, one range per key (kLandingProfileFields).
    auto m = v.map("landing");
    visit_landing_profile(m, s.landing);
    m.finish();
  }
  visit_mission(v, s);
  visit_planner(v, s.planner, s.plan_init, s.disturbance_observer, s.touchdown_timing);
  visit_mpc(v, s.mpc);
  visit_mpc_ne(v, s.mpc_ne);
  visit_success(v, s.success);
  v.list("faults", s.faults, [](auto& m, sim::FaultSpec& f) { visit_fault(m, f); });
}

}  // namespace deckland::app::schema
