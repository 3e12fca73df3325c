/// The open-loop estimation run of `deckland estimate` (include/deckland/app/estimate.hpp).
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "deckland/app/estimate.hpp"
#include "deckland/estimation/usv_predictor.hpp"
#include "deckland/math/rotation.hpp"
#include "deckland/sensing/apriltag.hpp"
#include "deckland/sensing/comm_link.hpp"
#include "deckland/sensing/uav_odometry.hpp"
#include "deckland/sensing/usv_sensors.hpp"
#include "deckland/sensing/uvdar.hpp"
#include "deckland/sim/boat_run.hpp"
#include "deckland/sim/world.hpp"
#include "estimate_metrics.hpp"

namespace deckland::app {
namespace {

using sim::kWaves, sim::kUsvGnss, sim::kUsvImu, sim::kLink, sim::kAprilTag, sim::kUvdar,
    sim::kOdometry, sim::kWander;
using sim::stream_seed;

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("deckland estimate: " + what);
}

/// The slow wander of the UAV's hover point: per axis three sinusoids with random phases.
class Wander {
 public:
  Wander(const FollowerParams& p, std::uint64_t seed) : p_(p) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 2.0 * std::numbers::pi);
    for (auto& axis : phase_) {
      for (double& ph : axis) ph = u(rng);
    }
  }
  /// Offset [m] and its rate [m/s] at t.
  void at(double t, Eigen::Vector3d& w, Eigen::Vector3d& w_dot) const {
    w.setZero();
    w_dot.setZero();
    for (int a = 0; a < 3; ++a) {
      const double amp = a < 2 ? p_.wander_amplitude_m : p_.wander_vertical_m;
      for (std::size_t j = 0; j < kPeriods.size(); ++j) {
        const double om = 2.0 * std::numbers::pi / kPeriods[j];
        const double th = om * t + phase_[static_cast<std::size_t>(a)][j];
        w(a) += amp * std::sin(th);
        w_dot(a) += amp * om * std::cos(th);
      }
    }
  }

 private:
  static constexpr std::array<double, 3> kPeriods{17.0, 41.0, 97.0};
  FollowerParams p_;
  std::array<std::array<double, 3>, 3> phase_{};
};

/// Attitude of a multirotor whose thrust produces the acceleration a_w, at heading yaw.
Eigen::Matrix3d attitude_for(const Eigen::Vector3d& a_w, double yaw, double g) {
  Eigen::Vector3d z_c = a_w + Eigen::Vector3d(0.0, 0.0, g);
  z_c.normalize();
  const Eigen::Vector3d x_d(std::cos(yaw), std::sin(yaw), 0.0);
  const Eigen::Vector3d y_c = z_c.cross(x_d).normalized();
  const Eigen::Vector3d x_c = y_c.cross(z_c);
  Eigen::Matrix3d R;
  R << x_c, y_c, z_c;
  return R;
}

/// The kinematic UAV above the pad.
class Follower {
 public:
  Follower(const FollowerParams& p, double altitude_m, std::uint64_t seed)
      : p_(p), altitude_m_(altitude_m), wander_(p, seed) {
    require(p.natural_frequency_radps > 0.0 && std::isfinite(p.natural_frequency_radps),
            "follower natural frequency must be > 0");
    require(p.damping_ratio > 0.0 && p.velocity_filter_s > 0.0 && p.yaw_filter_s > 0.0,
            "follower damping and filter time constants must be > 0");
    require(p.wander_amplitude_m >= 0.0 && p.wander_vertical_m >= 0.0,
            "wander amplitudes must be >= 0");
  }

  /// Low-pass filters of the pad's velocity and heading (run from the start of the history).
  void observe_pad(const usv::PadState& pad, double dt) {
    const double yaw = pad.euler_state.euler.z();
    if (!have_filters_) {
      v_lp_ = pad.v_w_pad;
      yaw_lp_ = yaw;
      have_filters_ = true;
      return;
    }
    v_lp_ += (pad.v_w_pad - v_lp_) * (dt / (p_.velocity_filter_s + dt));
    yaw_lp_ =
        math::wrap_angle(yaw_lp_ + math::wrap_angle(yaw - yaw_lp_) * (dt / (p_.yaw_filter_s + dt)));
  }

  /// Places the UAV on its hover point at t (the start of the visual phase).
  void start(double t, const usv::PadState& pad) {
    Eigen::Vector3d w, w_dot;
    wander_.at(t, w, w_dot);
    p_w_ = pad.p_w_pad + Eigen::Vector3d(0.0, 0.0, altitude_m_) + w;
    v_w_ = v_lp_ + w_dot;
    a_w_.setZero();
    R_w_c_ = attitude_for(a_w_, yaw_lp_, p_.gravity_mps2);
    omega_c_.setZero();
    started_ = true;
  }

  /// Advances by dt to time t toward the pad's current hover point.
  void step(double t, double dt, const usv::PadState& pad) {
    Eigen::Vector3d w, w_dot;
    wander_.at(t, w, w_dot);
    const Eigen::Vector3d p_ref = pad.p_w_pad + Eigen::Vector3d(0.0, 0.0, altitude_m_) + w;
    const Eigen::Vector3d v_ref = v_lp_ + w_dot;
    const double wn = p_.natural_frequency_radps;
    a_w_ = wn * wn * (p_ref - p_w_) + 2.0 * p_.damping_ratio * wn * (v_ref - v_w_);
    v_w_ += a_w_ * dt;
    p_w_ += v_w_ * dt;
    const Eigen::Matrix3d R_new = attitude_for(a_w_, yaw_lp_, p_.gravity_mps2);
    omega_c_ = sensing::so3_log(R_w_c_.transpose() * R_new) / dt;
    R_w_c_ = R_new;
  }

  bool started() const { return started_; }
  sensing::BodyTruth truth() const {
    sensing::BodyTruth b;
    b.p_w = p_w_;
    b.R_w_x = R_w_c_;
    b.v_w = v_w_;
    b.omega_x = omega_c_;
    b.a_w = a_w_;
    return b;
  }

 private:
  FollowerParams p_;
  double altitude_m_;
  Wander wander_;
  bool have_filters_ = false;
  bool started_ = false;
  Eigen::Vector3d v_lp_ = Eigen::Vector3d::Zero();
  double yaw_lp_ = 0.0;
  Eigen::Vector3d p_w_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_w_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d a_w_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_w_c_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d omega_c_ = Eigen::Vector3d::Zero();
};

int whole_steps(double period_s, double dt_s, const std::string& what) {
  const double n = period_s / dt_s;
  require(std::isfinite(n) && n >= 1.0 - 1e-9 && std::abs(n - std::round(n)) < 1e-6,
          what + " must be a whole number (>= 1) of boat steps of " + std::to_string(dt_s) + " s");
  return static_cast<int>(std::lround(n));
}

}  // namespace

nlohmann::json run_estimate(const sim::Scenario& scenario, const EstimateOptions& opt) {
  const auto wall_start = std::chrono::steady_clock::now();
  const sim::Scenario& sc = scenario;
  const double dt = sc.usv.dt_s;
  require(opt.duration_s > 0.0 && std::isfinite(opt.duration_s), "--duration must be > 0");
  const double history_s = opt.history_s.value_or(sc.usv_history_s);
  require(history_s >= 0.0 && std::isfinite(history_s), "the history must be >= 0 s");
  const long n_history = history_s > 0.0 ? whole_steps(history_s, dt, "the history") : 0;
  const long n_run = whole_steps(opt.duration_s, dt, "--duration");
  const int n_feed = whole_steps(1.0 / sc.rates.mission_hz, dt, "the mission period");
  const int n_pred = whole_steps(opt.prediction_period_s, dt, "the prediction period");
  const int n_autopilot = whole_steps(sc.boat.autopilot_period_s, dt, "the autopilot period");
  require(n_pred % n_feed == 0, "the prediction period must be a multiple of the mission period");
  require(opt.visual_window_s > 0.0, "the visual window must be > 0");
  const double t0 = -static_cast<double>(n_history) * dt;

  // The estimator, as the closed loop's (white GNSS and heading noise from the sensors).
  estimation::UsvEstimatorParams est_params = sc.run_estimator_params();
  if (opt.estimator_dt_s) est_params.dt_s = *opt.estimator_dt_s;

  const sea::WaveField waves(sim::seeded_waves(sc, opt.seed, t0));
  usv::Usv boat(sc.usv, waves, sc.boat.current);
  usv::Autopilot autopilot(sc.boat.autopilot, sc.usv);
  sim::start_boat(sc, t0, boat, autopilot);

  sensing::UsvGnss gnss(sc.usv_gnss, stream_seed(opt.seed, kUsvGnss), t0);
  sensing::UsvImu imu(sc.usv_imu, stream_seed(opt.seed, kUsvImu), t0);
  sensing::RadioLink link(sc.link, stream_seed(opt.seed, kLink), t0);
  sensing::UavOdometryModel odom_model(sc.uav_odometry, stream_seed(opt.seed, kOdometry), 0.0);
  sensing::AprilTagDetector tag(sc.apriltag, stream_seed(opt.seed, kAprilTag), 0.0);
  sensing::UvdarModel uvdar(sc.uvdar, stream_seed(opt.seed, kUvdar), 0.0);
  sensing::DelayQueue<sensing::UsvGnssMeasurement, 64> gnss_q;
  sensing::DelayQueue<sensing::UsvImuMeasurement, 256> imu_q;
  sensing::DelayQueue<sensing::AprilTagMeasurement, 32> tag_q;
  sensing::DelayQueue<sensing::UvdarMeasurement, 32> uvdar_q;
  sensing::UavOdometry odom_sampled{};

  estimation::UsvEstimator est(est_params);
  estimation::UsvPredictor predictor;
  estimation::PadPrediction ours{}, cv{};
  Follower uav(opt.follower, sc.landing.tracking_altitude_m, stream_seed(opt.seed, kWander));

  EstimateMetrics metrics(dt, t0, n_history, n_run, est_params.identifier.window_s);
  SensorCounters& counts = metrics.sensors();
  double t_last_visual_meas = -std::numeric_limits<double>::infinity();
  double t_last_tag_meas = -std::numeric_limits<double>::infinity();
  usv::ThrustCommand cmd{};

  metrics.record_truth(0, boat);  // index 0 is t0; only t >= 0 is used
  uav.observe_pad(boat.pad_state(), dt);
  const long n_total = n_history + n_run;
  for (long k = 1; k <= n_total; ++k) {
    if ((k - 1) % n_autopilot == 0) cmd = autopilot.update(boat.state(), n_autopilot * dt);
    const usv::StepStatus st = boat.step(cmd);
    require(st != usv::StepStatus::kDiverged, "the boat simulation diverged");
    const double t = t0 + static_cast<double>(k) * dt;  // == boat.time() up to rounding
    const usv::PadState pad = boat.pad_state();
    metrics.record_truth(k, boat);
    uav.observe_pad(pad, dt);

    // Boat sensors over the link.
    if (gnss.due(t) || imu.due(t)) {
      const sensing::BodyTruth usv_truth = sim::usv_body_truth(boat, sc.usv.gravity_mps2);
      if (const auto m = gnss.step(t, usv_truth)) {
        counts.count_gnss(*m, sensing::send(link, gnss_q, *m));
      }
      if (const auto m = imu.step(t, usv_truth)) {
        counts.count_imu(*m, sensing::send(link, imu_q, *m));
      }
    }

    // The UAV and its sensors, from t = 0.
    const bool uav_phase = k >= n_history;
    if (uav_phase) {
      if (!uav.started()) {
        uav.start(t, pad);
      } else {
        uav.step(t, dt, pad);
      }
      const sensing::BodyTruth uav_truth = uav.truth();
      // The cameras place their detections with the odometry at the exposure time.
      if (const auto m = odom_model.step(t, uav_truth)) {
        if (m->valid) odom_sampled = *m;
      }
      const bool odom_now = odom_sampled.valid && std::abs(odom_sampled.t_meas - t) < 0.5 * dt;
      metrics.record_uav(k, uav_truth.p_w,
                         odom_now
                             ? odom_sampled.p_w_c
                             : Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN()));
      sensing::PoseTruth pad_pose;
      pad_pose.p_w = pad.p_w_pad;
      pad_pose.R_w_x = pad.R_w_pad;
      counts.count_tag_geometry(tag.visibility(uav_truth, pad_pose).status);
      if (const auto m = tag.step(t, uav_truth, pad_pose, odom_sampled)) {
        counts.count_tag(*m);
        if (m->valid) {
          t_last_visual_meas = std::max(t_last_visual_meas, m->t_meas);
          t_last_tag_meas = std::max(t_last_tag_meas, m->t_meas);
          tag_q.push(*m);
        }
      }
      if (const auto m = uvdar.step(t, uav_truth, pad_pose, odom_sampled)) {
        counts.count_uvdar(*m);
        if (m->valid) {
          t_last_visual_meas = std::max(t_last_visual_meas, m->t_meas);
          uvdar_q.push(*m);
        }
      }
    }

    if (k % n_feed != 0) continue;
    // Everything that has arrived by t goes to the estimator.
    while (const auto m = gnss_q.pop(t)) counts.count_add(Sensor::kGnss, est.add(*m));
    while (const auto m = imu_q.pop(t)) counts.count_add(Sensor::kImu, est.add(*m));
    while (const auto m = tag_q.pop(t)) counts.count_add(Sensor::kTag, est.add(*m));
    while (const auto m = uvdar_q.pop(t)) counts.count_add(Sensor::kUvdar, est.add(*m));
    est.advance_to(t);
    if (!uav_phase || !est.initialized()) continue;

    const long k_run = k - n_history;
    const bool visual = t - t_last_visual_meas <= opt.visual_window_s;
    const bool tag_seen = t - t_last_tag_meas <= opt.visual_window_s;
    metrics.record_estimate(est, visual, tag_seen);
    if (k_run % n_pred == 0 && predictor.predict(est, t, ours) && ours.valid) {
      estimation::constant_velocity_prediction(ours.now, ours.t0, estimation::kPredictionStepS, cv);
      metrics.record_prediction(k_run, ours, cv);
    }
  }

  nlohmann::json out = metrics.report(est, waves);
  out["estimator"]["dt_s"] = est_params.dt_s;
  out["estimator"]["gnss_white_std_h_m"] = est_params.gnss_white_std_h_m;
  out["estimator"]["gnss_white_std_v_m"] = est_params.gnss_white_std_v_m;
  out["link"] = {{"sent", link.sent()},
                 {"lost", link.lost()},
                 {"queue_overflows", gnss_q.overflows() + imu_q.overflows() + tag_q.overflows() +
                                         uvdar_q.overflows()}};
  out["run"] = {{"scenario", sc.name},
                {"file", opt.scenario_path},
                {"seed", opt.seed},
                {"duration_s", opt.duration_s},
                {"history_s", history_s},
                {"boat_mode", std::string(sim::to_string(sc.boat.mode))},
                {"tracking_altitude_m", sc.landing.tracking_altitude_m},
                {"boat_dt_s", dt},
                {"mission_hz", sc.rates.mission_hz},
                {"prediction_period_s", opt.prediction_period_s},
                {"visual_window_s", opt.visual_window_s}};
  const std::chrono::duration<double> wall = std::chrono::steady_clock::now() - wall_start;
  out["wall_time_s"] = wall.count();
  return out;
}

}  // namespace deckland::app
