/// Scenario YAML <-> sim::Scenario. One schema, written once (visit_scenario), walked by a
/// Reader (YAML -> structs, validated) and by a Writer (structs -> the run.json echo), so
/// the echo always has the keys, names and units of the files.
#include "deckland/app/scenario_loader.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "deckland/app/landing_profile_keys.hpp"
#include "deckland/sea/sea_state.hpp"

namespace deckland::app {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kBig = 1e9;  ///< "unbounded" upper limit of a range

template <class E>
using Options = std::initializer_list<std::pair<const char*, E>>;

/// Reads a YamlMap into struct fields; every method leaves the field unchanged when the key
/// is absent.
class Reader {
 public:
  explicit Reader(YamlMap m) : m_(std::move(m)) {}
  static constexpr bool kReading = true;

  Reader map(const char* key) { return Reader(m_.map(key)); }
  void finish() const { m_.finish(); }
  bool has(const char* key) const { return m_.has(key); }

  void number(const char* key, double& v, double lo, double hi) { m_.number(key, v, lo, hi); }
  void integer(const char* key, int& v, int lo, int hi) { m_.integer(key, v, lo, hi); }
  void boolean(const char* key, bool& v) { m_.boolean(key, v); }
  void text(const char* key, std::string& v) { m_.string(key, v); }
  /// A `_deg` key into a radian field; the range is in degrees.
  void degrees(const char* key, double& rad, double lo_deg, double hi_deg) {
    if (!m_.has(key)) {
      return;
    }
    double deg = 0.0;
    m_.number(key, deg, lo_deg, hi_deg);
    rad = deg * kDeg;
  }
  template <class E>
  void choice(const char* key, E& v, Options<E> options) {
    std::string s;
    m_.string(key, s);
    if (!m_.has(key)) {
      return;
    }
    std::string names;
    for (const auto& [name, value] : options) {
      if (s == name) {
        v = value;
        return;
      }
      names += names.empty() ? "" : "|";
      names += name;
    }
    throw ConfigError(fmt::format("{}: expected one of {}, got '{}'", m_.where(key), names, s));
  }
  void vec(const char* key, Eigen::Vector2d& v, double lo, double hi) { read_vec(key, v, lo, hi); }
  void vec(const char* key, Eigen::Vector3d& v, double lo, double hi) { read_vec(key, v, lo, hi); }
  /// A first-order Gauss-Markov bias {sigma_<unit>: steady-state std, tau_s}.
  void bias(const char* key, sensing::BiasParams& b, const char* sigma_key, double scale,
            double sigma_hi) {
    Reader r = map(key);
    double sigma = b.steady_state_sigma() / scale;
    double tau = b.tau_s;
    r.number(sigma_key, sigma, 0.0, sigma_hi);
    r.number("tau_s", tau, 1e-3, kBig);
    r.finish();
    if (r.has(sigma_key) || r.has("tau_s")) {
      b = sensing::BiasParams::gauss_markov(sigma * scale, tau);
    }
  }
  YamlMap& yaml() { return m_; }

 private:
  template <class Vec>
  void read_vec(const char* key, Vec& v, double lo, double hi) {
    std::vector<double> xs;
    m_.numbers(key, xs, static_cast<std::size_t>(Vec::RowsAtCompileTime), lo, hi);
    for (std::size_t i = 0; i < xs.size(); ++i) v[static_cast<Eigen::Index>(i)] = xs[i];
  }
  YamlMap m_;
};

/// Writes struct fields into a JSON object with the schema's keys and units.
class Writer {
 public:
  explicit Writer(nlohmann::json& j) : j_(&j) {
    if (!j_->is_object()) *j_ = nlohmann::json::object();
  }
  static constexpr bool kReading = false;

  Writer map(const char* key) { return Writer((*j_)[key]); }
  void finish() const {}
  bool has(const char* /*key*/) const { return false; }

  void number(const char* key, double& v, double, double) { put(key, v); }
  void integer(const char* key, int& v, int, int) { (*j_)[key] = v; }
  void boolean(const char* key, bool& v) { (*j_)[key] = v; }
  void text(const char* key, std::string& v) { (*j_)[key] = v; }
  void degrees(const char* key, double& rad, double, double) { put(key, rad / kDeg); }
  template <class E>
  void choice(const char* key, E& v, Options<E> options) {
    for (const auto& [name, value] : options) {
      if (v == value) {
        (*j_)[key] = name;
        return;
      }
    }
  }
  void vec(const char* key, Eigen::Vector2d& v, double, double) { (*j_)[key] = {v.x(), v.y()}; }
  void vec(const char* key, Eigen::Vector3d& v, double, double) {
    (*j_)[key] = {v.x(), v.y(), v.z()};
  }
  void bias(const char* key, sensing::BiasParams& b, const char* sigma_key, double scale, double) {
    nlohmann::json& o = (*j_)[key];
    o = nlohmann::json::object();
    o[sigma_key] = b.steady_state_sigma() / scale;
    if (std::isfinite(b.tau_s)) o["tau_s"] = b.tau_s;
  }

 private:
  /// Non-finite values (e.g. an infinite mean time between bursts) are left out: the echo
  /// read back keeps the default.
  void put(const char* key, double v) {
    if (std::isfinite(v)) (*j_)[key] = v;
  }
  nlohmann::json* j_;
};

// --- the schema ------------------------------------------------------------------------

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
  m.number("reidentify_period_s", p.reidentify_period_s, 0.1, 1e4);
  m.number("identifier_window_s", p.identifier.window_s, 5.0, 300.0);
  m.boolean("directional_identification", p.identifier.directional);
  m.number("directional_window_s", p.identifier.directional_window_s, 10.0, 400.0);
  m.number("wave_damping_ratio", p.model.wave_damping_ratio, 0.001, 1.0);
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
void visit_planner(V& v, planner::PlannerParams& p, sim::PlanInit& init) {
  auto m = v.map("planner");
  m.boolean("tilt_consistent_reference", p.tilt_consistent_reference);
  m.number("navigation_rate_hz", p.navigation_rate_hz, 0.1, 1000.0);
  m.number("follow_rate_hz", p.follow_rate_hz, 0.1, 1000.0);
  m.number("approach_speed_mps", p.approach_speed_mps, 0.01, 50.0);
  m.number("climb_speed_mps", p.climb_speed_mps, 0.01, 50.0);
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
  m.finish();
}

template <class V>
void visit_mpc(V& v, mpc::MpcParams& p) {
  auto m = v.map("mpc");
  m.number("r_du", p.r_du, 0.0, 1e6);
  m.number("du_max", p.du_max, 1e-3, 1.0);
  m.number("min_altitude_m", p.min_altitude_m, -100.0, 100.0);
  m.integer("max_iterations", p.max_iterations, 1, 1000000);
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
  m.finish();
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
  v.number("settle_after_landed_s", s.settle_after_landed_s, 0.0, 60.0);
  v.number("max_after_contact_s", s.max_after_contact_s, 0.0, 60.0);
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
  visit_planner(v, s.planner, s.plan_init);
  visit_mpc(v, s.mpc);
  visit_success(v, s.success);
}

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : s) {
    h = (h ^ c) * 0x100000001b3ULL;
  }
  return h;
}

/// The `randomize` section of a document: key -> [lo, hi].
std::vector<RandomRange> read_ranges(YamlMap& root) {
  std::vector<RandomRange> ranges;
  YamlMap r = root.map("randomize");
  if (!r.node().IsMap()) return ranges;
  std::vector<std::string> keys;
  for (const auto& kv : r.node()) keys.push_back(kv.first.as<std::string>());
  for (const std::string& key : keys) {
    std::vector<double> lohi;
    r.numbers(key, lohi, 2, -1e9, 1e9);
    if (lohi[0] > lohi[1]) {
      throw ConfigError(fmt::format("{}: expected [lo, hi] with lo <= hi, got [{}, {}]",
                                    r.where(key), lohi[0], lohi[1]));
    }
    const std::string where = r.where(key);
    ranges.push_back({key, lohi[0], lohi[1], where.substr(0, where.rfind(": "))});
  }
  r.finish();
  return ranges;
}

/// Checks the module parameters the world would reject, naming the file.
void validate_modules(const sim::Scenario& s, const std::string& file) {
  try {
    s.validate();
    const sea::WaveField field(s.waves);
    s.usv.validate();
    s.boat.autopilot.validate();
    s.mission.validate(s.landing);
    s.touchdown.validate();
    s.feasibility.validate();
    s.planner.validate();
    s.mpc.validate();
    s.uav.validate();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(fmt::format("{}: invalid scenario: {}", file, e.what()));
  }
}

}  // namespace

double random_unit(std::uint64_t seed, const std::string& key) {
  const std::uint64_t h = splitmix64(splitmix64(seed) ^ fnv1a(key));
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

ScenarioSource ScenarioSource::from_file(const std::string& path) {
  // An ifstream opens a directory and reads it as empty: that would fly the defaults.
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw ConfigError(fmt::format("{}: expected a scenario file, got a directory", path));
  }
  std::ifstream in(path);
  if (!in) {
    throw ConfigError(fmt::format("{}: cannot open the file", path));
  }
  std::stringstream ss;
  ss << in.rdbuf();
  ScenarioSource src;
  src.path = path;
  src.text = ss.str();
  return src;
}

LoadedScenario load_scenario(const ScenarioSource& source,
                             const std::optional<std::uint64_t>& seed) {
  YamlMap root = YamlMap::load_string(source.text, source.path);
  for (const Override& o : source.overrides) {
    root.apply_override(o.assignment, o.origin);
  }
  LoadedScenario out;
  root.seed("seed", out.file_seed);
  out.seed = seed.value_or(out.file_seed);

  // Randomisation: the file's ranges, replaced or extended by the extra ones.
  std::vector<RandomRange> ranges = read_ranges(root);
  for (const RandomRange& extra : source.extra_ranges) {
    bool replaced = false;
    for (RandomRange& r : ranges) {
      if (r.key == extra.key) {
        r = extra;
        replaced = true;
      }
    }
    if (!replaced) ranges.push_back(extra);
  }
  for (const RandomRange& r : ranges) {
    const double u = source.fixed_unit.value_or(random_unit(out.seed, r.key));
    const double value = r.lo + u * (r.hi - r.lo);
    root.apply_override(fmt::format("{}={:.17g}", r.key, value),
                        fmt::format("{}: randomize {}", r.origin, r.key));
    out.randomized.emplace_back(r.key, value);
  }

  sim::Scenario& s = out.scenario;
  {
    // The default name is the file's stem.
    std::string stem = source.path.substr(source.path.find_last_of('/') + 1);
    s.name = stem.substr(0, stem.rfind(".yaml"));
  }
  Reader reader(root);
  visit_scenario(reader, s, out.description);
  root.finish();

  s.planner.faa = s.method == sim::Method::kMpcFaa;
  validate_modules(s, source.path);
  return out;
}

LoadedScenario load_scenario_file(const std::string& path, const std::vector<std::string>& set,
                                  const std::optional<std::uint64_t>& seed) {
  ScenarioSource src = ScenarioSource::from_file(path);
  for (const std::string& a : set) {
    src.overrides.push_back({a, ""});
  }
  return load_scenario(src, seed);
}

nlohmann::json scenario_to_json(const sim::Scenario& scenario) {
  sim::Scenario s = scenario;  // the visitor takes mutable references
  nlohmann::json j = nlohmann::json::object();
  Writer w(j);
  std::string description;
  visit_scenario(w, s, description);
  j.erase("description");
  return j;
}

nlohmann::json success_criteria_json(const sim::Scenario& s) {
  const sim::SuccessCriteria& c = s.success;
  return {{"rule",
           "first contact on the pad (not the water or the hull) with the UAV centre inside the "
           "pad rectangle shrunk by pad_margin_m, vertical impact <= max_vertical_impact_mps, "
           "|roll error| <= max_roll_error_deg, |pitch error| <= max_pitch_error_deg, within "
           "time_limit_s"},
          {"pad_length_m", s.usv.pad.length_m},
          {"pad_width_m", s.usv.pad.width_m},
          {"pad_margin_m", c.pad_margin_m},
          {"max_vertical_impact_mps", c.max_vertical_impact_mps},
          {"max_roll_error_deg", c.max_roll_error_deg},
          {"max_pitch_error_deg", c.max_pitch_error_deg},
          {"forbid_water_contact", c.forbid_water_contact},
          {"forbid_hull_contact", c.forbid_hull_contact},
          {"time_limit_s", s.time_limit_s}};
}

}  // namespace deckland::app
