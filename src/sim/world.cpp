#include "deckland/sim/world.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <numbers>
#include <optional>
#include <stdexcept>

#include "deckland/estimation/usv_predictor.hpp"
#include "deckland/math/rotation.hpp"
#include "deckland/mission/feasibility.hpp"
#include "deckland/sensing/comm_link.hpp"
#include "deckland/sim/mpc_ne_pilot.hpp"
#include "deckland/sim/plan_handover.hpp"
#include "deckland/sim/world_surfaces.hpp"

namespace deckland::sim {

std::string_view to_string(Outcome o) {
  switch (o) {
    case Outcome::kSuccess:
      return "success";
    case Outcome::kWaterContact:
      return "water_contact";
    case Outcome::kHullContact:
      return "hull_contact";
    case Outcome::kOutsidePad:
      return "outside_pad";
    case Outcome::kImpactTooFast:
      return "impact_too_fast";
    case Outcome::kRollError:
      return "roll_error";
    case Outcome::kPitchError:
      return "pitch_error";
    case Outcome::kTimeLimit:
      return "time_limit";
    case Outcome::kAborted:
      return "aborted";
    case Outcome::kDiverged:
      return "diverged";
  }
  return "unknown";
}

std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t stream) {
  // SplitMix64 over (seed, stream): distinct streams of one seed are independent, and
  // nearby seeds give unrelated streams.
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  z ^= z >> 31;
  z += 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

sea::WaveParams seeded_waves(const Scenario& s, std::uint64_t seed, double t_start_s) {
  sea::WaveParams w = s.waves;
  w.phase_seed = stream_seed(seed, kWaves);
  w.ramp_start_s = t_start_s;
  return w;
}

namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

int steps_per(double rate_hz, double dt_s) {
  return std::max(1, static_cast<int>(std::lround(1.0 / (rate_hz * dt_s))));
}

FlightSimParams flight_params(const Scenario& s) {
  FlightSimParams f = s.flight;
  f.uav = s.uav;
  return f;
}

control::FlightControllerParams controller_params(const Scenario& s) {
  control::FlightControllerParams c = s.controller;
  if (s.controller_from_uav) {
    const control::FlightControllerParams d = control::FlightControllerParams::from_uav(s.uav);
    c.se3.mass_kg = d.se3.mass_kg;
    c.se3.gravity_mps2 = d.se3.gravity_mps2;
    c.se3.thrust_min_n = d.se3.thrust_min_n;
    c.se3.thrust_max_n = d.se3.thrust_max_n;
    c.rate.inertia_kgm2 = d.rate.inertia_kgm2;
    c.allocation = d.allocation;
  }
  return c;
}

mission::TouchdownParams touchdown_params(const Scenario& s) {
  mission::TouchdownParams t = s.touchdown;
  t.mass_kg = s.uav.mass_kg;
  t.gravity_mps2 = s.uav.gravity_mps2;
  t.motor_time_constant_s = s.uav.motor_time_constant_s;
  // The range finder standing on the deck reads the gear height minus its own offset
  // below the CoG (RangeFinderParams::position_c, along body z).
  t.range_on_deck_m = std::max(s.uav.landing_gear_height_m + s.range_finder.position_c.z(),
                               s.range_finder.min_range_m);
  return t;
}

double start_follow_altitude(const Scenario& s) {
  const usv::UsvState rest = usv::Usv::rest_state(s.usv, Eigen::Vector2d::Zero(), 0.0);
  return rest.p_w.z() + s.usv.pad.position_b.z() + s.mission.tracking_altitude_m;
}

planner::PlannerParams planner_params(const Scenario& s) {
  planner::PlannerParams p = s.planner;
  if (s.start_phase == StartPhase::kFollow) p.approach_altitude_m = start_follow_altitude(s);
  p.landing_gear_height_m = s.uav.landing_gear_height_m;
  p.flare_height_m = s.mission.flare_height_m;  // the guide slows where the mission flares
  p.pad_half_length_m = 0.5 * s.usv.pad.length_m;
  p.pad_half_width_m = 0.5 * s.usv.pad.width_m;
  // The single switch point of the method (MPC-NE of issue 5 goes here too).
  switch (s.method) {
    case Method::kMpcFaa:
      p.faa = true;
      break;
    case Method::kMpcNoFaa:
      p.faa = false;
      break;
    case Method::kMpcNe:  // our planner idles; MpcNePilot plans (mpc_ne_pilot.hpp)
      p.faa = true;
      break;
  }
  return p;
}

/// The boat's CoG position at t = 0 is only known after its history has run; the UAV
/// start is placed then. kFollow needs the pad height too.
struct Start {
  Eigen::Vector3d p_w = Eigen::Vector3d::Zero();
  double yaw = 0.0;
};

math::EulerState euler_state_of(const Eigen::Vector3d& p, const Eigen::Matrix3d& R,
                                const Eigen::Vector3d& v, const Eigen::Vector3d& omega_b) {
  math::EulerState s;
  s.p_w = p;
  s.euler = math::euler_from_rotation(R);
  s.v_w = v;
  s.euler_rate = math::euler_rate_from_body_rate(s.euler, omega_b);
  return s;
}

}  // namespace

struct World::Impl {
  // --- configuration -----------------------------------------------------------------
  Scenario sc;
  std::uint64_t seed;
  double dt;
  int n_usv, n_pos, n_rate, n_mission, n_imu, n_rf, n_trace, n_autopilot;

  // --- sea and boat ----------------------------------------------------------------------
  sea::WaveField waves;
  usv::Usv boat;
  usv::Autopilot autopilot;
  long boat_steps = 0;
  usv::ThrustCommand boat_cmd{};
  double t_boat_prev = 0.0;
  usv::PadState pad_prev{}, pad_next{};
  HullBox hull_box{};

  // --- boat sensors and link -------------------------------------------------------------
  sensing::UsvGnss usv_gnss;
  sensing::UsvImu usv_imu;
  sensing::RadioLink link;
  sensing::DelayQueue<sensing::UsvGnssMeasurement, 64> gnss_q;
  sensing::DelayQueue<sensing::UsvImuMeasurement, 256> imu_q;

  // --- UAV sensors --------------------------------------------------------------------------
  sensing::UavOdometryModel odom_model;
  sensing::AprilTagDetector tag;
  sensing::UvdarModel uvdar;
  sensing::DelayQueue<sensing::UavOdometry, 64> odom_q;
  sensing::DelayQueue<sensing::AprilTagMeasurement, 32> tag_q;
  sensing::DelayQueue<sensing::UvdarMeasurement, 32> uvdar_q;
  sensing::UavOdometry odom_sampled{};  ///< newest sample taken (by t_meas), for the cameras
  sensing::UavOdometry odom{};          ///< newest arrived on the UAV's computer
  bool have_odom = false;
  UavImu uav_imu;
  UavRangeFinder range_finder;
  ImuSample imu_sample{};
  RangeSample range_sample{};

  // --- estimation, mission, planning, control -------------------------------------------------
  estimation::UsvEstimator est;
  estimation::UsvPredictor predictor;
  estimation::PadPrediction pad_pred{};
  planner::DeckPrediction deck_pred{};
  mission::FeasibilityLimits feasibility;
  mission::MissionStateMachine msm;
  mission::TouchdownDetector detector;
  planner::TrajectoryGenerator planner;
  control::FlightController controller;
  std::unique_ptr<MpcNePilot> ne;  ///< Method::kMpcNe only (mpc_ne_pilot.hpp)
  double t_last_link = kNaN;
  double t_last_visual = kNaN;
  double t_last_range_fed = -std::numeric_limits<double>::infinity();
  mission::State state = mission::State::kIdle;
  mpc::Trajectory last_plan{};  ///< the last plan the tracker accepted
  long mission_cycles = 0;
  int n_slow_prediction = 1;  ///< mission cycles per prediction in NAVIGATION

  // --- UAV physics ---------------------------------------------------------------------------
  UavFlightSim uav;
  WorldSurfaces surfaces;
  RotorCommand rotor_cmd{};

  // --- run bookkeeping --------------------------------------------------------------------------
  long k = 0;  ///< UAV ticks since t = 0
  double t = 0.0;
  bool finished = false;
  double t_last_descent = kNaN;
  double t_end_limit = 0.0;  ///< run ends at this time (time limit, settle, after contact)
  bool deck_contact_done = false;
  bool hull_touched = false;
  bool water_touched = false;
  RunResult result;
  TraceRow row{};
  double solve_us_pending = kNaN;  ///< solve time of a plan not yet in a trace row [us]

  Impl(const Scenario& s, std::uint64_t sd)
      : sc(validated(s)),
        seed(sd),
        dt(s.flight.dt_s),
        n_usv(static_cast<int>(std::lround(s.usv.dt_s / s.flight.dt_s))),
        n_pos(steps_per(s.rates.position_control_hz, s.flight.dt_s)),
        n_rate(steps_per(s.rates.rate_control_hz, s.flight.dt_s)),
        n_mission(steps_per(s.rates.mission_hz, s.flight.dt_s)),
        n_imu(steps_per(s.rates.uav_imu_hz, s.flight.dt_s)),
        n_rf(steps_per(s.rates.range_finder_hz, s.flight.dt_s)),
        n_trace(steps_per(s.rates.trace_hz, s.flight.dt_s)),
        n_autopilot(
            std::max(1, static_cast<int>(std::lround(s.boat.autopilot_period_s / s.usv.dt_s)))),
        waves(seeded_waves(s, sd, -s.usv_history_s)),
        boat(s.usv, waves, s.boat.current),
        autopilot(s.boat.autopilot, s.usv),
        hull_box(HullBox::from_usv(s.usv, s.flight.contact.deck.max_penetration_m)),
        usv_gnss(s.usv_gnss, stream_seed(sd, kUsvGnss), -s.usv_history_s),
        usv_imu(s.usv_imu, stream_seed(sd, kUsvImu), -s.usv_history_s),
        link(s.link, stream_seed(sd, kLink), -s.usv_history_s),
        odom_model(s.uav_odometry, stream_seed(sd, kOdometry), 0.0),
        tag(s.apriltag, stream_seed(sd, kAprilTag), 0.0),
        uvdar(s.uvdar, stream_seed(sd, kUvdar), 0.0),
        uav_imu(s.uav_imu, stream_seed(sd, kUavImu)),
        range_finder(s.range_finder, stream_seed(sd, kRangeFinder)),
        est(s.run_estimator_params()),
        feasibility(s.feasibility),
        msm(mission_params(s)),
        detector(touchdown_params(s)),
        planner(planner_params(s), s.mpc, s.uav),
        controller(controller_params(s)),
        ne(s.method == Method::kMpcNe ? std::make_unique<MpcNePilot>(s) : nullptr),
        uav(flight_params(s), stream_seed(sd, kFlight)),
        surfaces(waves, s.usv) {
    feasibility.validate();
    result.seed = sd;
    n_slow_prediction = std::max(
        1, static_cast<int>(std::lround(s.rates.mission_hz / s.planner.navigation_rate_hz)));
    result.events.reserve(mission::EventLog::kCapacity);
    start_boat();
    run_history();
    start_uav();
    t_end_limit = sc.time_limit_s;
    after_physics();  // sensors, mission and control at t = 0
  }

  static const Scenario& validated(const Scenario& s) {
    s.validate();
    return s;
  }

  static mission::MissionParams mission_params(const Scenario& s) {
    mission::MissionParams m = s.mission;
    // The MPC-NE baseline sees only the tag (lost below ~1.3 m): it keeps MissionParams'
    // 1 m flare, or Descent's measurement timeout ends its landing before a lower flare.
    if (s.method == Method::kMpcNe) m.flare_height_m = mission::MissionParams{}.flare_height_m;
    if (s.start_phase == StartPhase::kFollow) {
      // No "start in Tracking" entry in the state machine: an approach altitude equal to
      // the start altitude lets it pass Get altitude and Approach in the first cycles.
      // The start altitude is h_t above the pad; the pad's still-water height is the
      // boat design's (usv::PadParams on the hydrostatic rest state).
      m.approach_altitude_m = start_follow_altitude(s);
    }
    return m;
  }

  // --- boat ------------------------------------------------------------------------------
  void start_boat() {
    usv::UsvState s0 = usv::Usv::rest_state(sc.usv, sc.boat.start_xy_w, sc.boat.start_heading_rad);
    // Start moving with the current (a drifting boat is in equilibrium with it) plus
    // the initial surge speed.
    const Eigen::Vector2d vc = sc.boat.current.at(-sc.usv_history_s);
    const Eigen::Vector3d v_w(vc.x(), vc.y(), 0.0);
    s0.v_b = s0.q_w_b.conjugate() * v_w + Eigen::Vector3d(sc.boat.start_speed_mps, 0.0, 0.0);
    boat.reset(s0, -sc.usv_history_s);
    const double c = std::cos(sc.boat.start_heading_rad), sn = std::sin(sc.boat.start_heading_rad);
    const Eigen::Vector2d fwd(c, sn), left(-sn, c);
    switch (sc.boat.mode) {
      case BoatMode::kDrift:
        autopilot.set_off();
        break;
      case BoatMode::kStraightLine: {
        const std::array<Eigen::Vector2d, 1> wp{sc.boat.start_xy_w + sc.boat.line_length_m * fwd};
        autopilot.follow_waypoints(wp, sc.boat.speed_mps, false);
        break;
      }
      case BoatMode::kSquarePath: {
        const double a = sc.boat.square_side_m;
        const Eigen::Vector2d p0 = sc.boat.start_xy_w;
        const std::array<Eigen::Vector2d, 4> wp{p0 + a * fwd, p0 + a * fwd + a * left,
                                                p0 + a * left, p0};
        autopilot.follow_waypoints(wp, sc.boat.speed_mps, sc.boat.square_loop);
        break;
      }
      case BoatMode::kHoldHeading:
        autopilot.hold_heading(sc.boat.hold_heading_rad, sc.boat.speed_mps);
        break;
    }
    pad_next = boat.pad_state();
    pad_prev = pad_next;
    t_boat_prev = boat.time();
  }

  /// One boat step (its own RK4), its autopilot and its sensors over the link.
  void step_boat() {
    if (boat_steps % n_autopilot == 0) {
      boat_cmd = autopilot.update(boat.state(), n_autopilot * sc.usv.dt_s);
    }
    pad_prev = pad_next;
    t_boat_prev = boat.time();
    const usv::StepStatus st = boat.step(boat_cmd);
    ++boat_steps;
    if (st == usv::StepStatus::kDiverged) {
      diverged();
      return;
    }
    pad_next = boat.pad_state();
    const double tb = boat.time();
    const usv::UsvState& bs = boat.state();
    sensing::BodyTruth truth;
    truth.p_w = bs.p_w;
    truth.R_w_x = bs.R_w_b();
    truth.v_w = bs.v_w();
    truth.omega_x = bs.omega_b;
    const usv::ImuSample ideal = boat.imu();
    truth.a_w =
        truth.R_w_x * ideal.specific_force_b - Eigen::Vector3d(0.0, 0.0, sc.usv.gravity_mps2);
    if (const auto m = usv_gnss.step(tb, truth)) sensing::send(link, gnss_q, *m);
    if (const auto m = usv_imu.step(tb, truth)) sensing::send(link, imu_q, *m);
  }

  /// Keeps the boat strictly ahead of the UAV time t (for the interpolation).
  void boat_ahead_of(double t_now) {
    while (!finished && boat.time() <= t_now + 1e-9) step_boat();
  }

  /// The pad at time tq in [t_boat_prev, boat.time()]: cubic Hermite position, slerp
  /// attitude, linear velocities.
  void pad_at(double tq, Eigen::Vector3d& p, Eigen::Matrix3d& R, Eigen::Vector3d& v,
              Eigen::Vector3d& omega_w) const {
    const double h = boat.time() - t_boat_prev;
    const double s = h > 0.0 ? std::clamp((tq - t_boat_prev) / h, 0.0, 1.0) : 1.0;
    const double s2 = s * s, s3 = s2 * s;
    const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2,
                 h11 = s3 - s2;
    p = h00 * pad_prev.p_w_pad + h10 * h * pad_prev.v_w_pad + h01 * pad_next.p_w_pad +
        h11 * h * pad_next.v_w_pad;
    const Eigen::Quaterniond qa(pad_prev.R_w_pad), qb(pad_next.R_w_pad);
    R = qa.slerp(s, qb).toRotationMatrix();
    v = (1 - s) * pad_prev.v_w_pad + s * pad_next.v_w_pad;
    omega_w = (1 - s) * pad_prev.omega_w + s * pad_next.omega_w;
  }

  math::EulerState pad_truth_at(double tq) const {
    Eigen::Vector3d p, v, w;
    Eigen::Matrix3d R;
    pad_at(tq, p, R, v, w);
    return euler_state_of(p, R, v, R.transpose() * w);
  }

  void update_surfaces(double tq) {
    Eigen::Vector3d p, v, w;
    Eigen::Matrix3d R;
    pad_at(tq, p, R, v, w);
    surfaces.set(tq, p, R, v, w);
  }

  /// The boat's history before t = 0: boat, sensors, link, estimator.
  void run_history() {
    const int n_adv =
        std::max(1, static_cast<int>(std::lround(1.0 / (sc.rates.mission_hz * sc.usv.dt_s))));
    long i = 0;
    while (!finished && boat.time() < -1e-9) {
      step_boat();
      if (++i % n_adv == 0) feed_estimator(boat.time());
    }
    boat_ahead_of(0.0);
  }

  void start_uav() {
    Start st;
    if (sc.start_phase == StartPhase::kFollow) {
      st.p_w = pad_truth_at(0.0).p_w;
      st.p_w.z() = start_follow_altitude(sc);
      st.yaw = math::euler_from_rotation(boat.state().R_w_b()).z();
    } else {
      const Eigen::Vector3d boat_p = boat.state().p_w;
      st.p_w =
          Eigen::Vector3d(boat_p.x() + sc.uav_start.distance_m * std::cos(sc.uav_start.bearing_rad),
                          boat_p.y() + sc.uav_start.distance_m * std::sin(sc.uav_start.bearing_rad),
                          sc.uav_start.altitude_m);
      st.yaw = sc.uav_start.heading_rad;
    }
    uav.reset(uav.hover_state(st.p_w, st.yaw), 0.0);
    rotor_cmd.omega_radps.setConstant(uav.hover_omega_radps());
    rotor_cmd.armed = true;
    update_surfaces(0.0);
  }

  // --- estimation ------------------------------------------------------------------------
  /// Delivers every measurement that has arrived by t_now and advances the estimator.
  void feed_estimator(double t_now) {
    if (ne) {  // MPC-NE: AprilTag only; the link and UVDAR messages are dropped.
      while (gnss_q.pop(t_now).has_value()) {
      }
      while (imu_q.pop(t_now).has_value()) {
      }
      while (uvdar_q.pop(t_now).has_value()) {
      }
      while (const auto m = tag_q.pop(t_now)) {
        if (ne->add(*m)) {
          t_last_visual = m->t_arrival;
          ++result.counters.apriltag_valid;
        }
      }
      return;
    }
    while (const auto m = gnss_q.pop(t_now)) {
      t_last_link = m->t_arrival;
      count_add(est.add(*m));
    }
    while (const auto m = imu_q.pop(t_now)) {
      t_last_link = m->t_arrival;
      count_add(est.add(*m));
    }
    while (const auto m = tag_q.pop(t_now)) {
      const estimation::AddResult r = est.add(*m);
      count_add(r);
      if (r == estimation::AddResult::kQueued) {
        t_last_visual = m->t_arrival;
        ++result.counters.apriltag_valid;
      }
    }
    while (const auto m = uvdar_q.pop(t_now)) {
      const estimation::AddResult r = est.add(*m);
      count_add(r);
      if (r == estimation::AddResult::kQueued) {
        t_last_visual = m->t_arrival;
        ++result.counters.uvdar_valid;
      }
    }
    if (sc.estimator_uses_range_finder && range_sample.valid &&
        range_sample.t_s > t_last_range_fed) {
      t_last_range_fed = range_sample.t_s;
      feed_deck_range();
    }
    est.advance_to(t_now);
  }

  /// True if a point r_p in the pad frame lies over the pad rectangle shrunk by margin_m.
  bool inside_pad(const Eigen::Vector3d& r_p, double margin_m) const {
    return std::abs(r_p.x()) <= 0.5 * sc.usv.pad.length_m - margin_m &&
           std::abs(r_p.y()) <= 0.5 * sc.usv.pad.width_m - margin_m;
  }

  /// The range finder's return as a deck-height measurement (sensing::DeckRangeMeasurement),
  /// placed in W with the odometry, when the beam's hit point falls on the predicted pad
  /// (shrunk by 0.2 m: elsewhere it may be the hull's edge or the water).
  void feed_deck_range() {
    if (!have_odom || !deck_pred.valid) return;
    const Eigen::Vector3d p_c = odom.p_w_c + odom.R_w_c * sc.range_finder.position_c;
    const Eigen::Vector3d hit =
        p_c + odom.R_w_c * Eigen::Vector3d(0.0, 0.0, -range_sample.distance_m);
    const math::EulerState pad = deck_pred.at(range_sample.t_s);
    const Eigen::Vector3d r_p = math::rotation_from_euler(pad.euler).transpose() * (hit - pad.p_w);
    if (!inside_pad(r_p, 0.2)) return;
    sensing::DeckRangeMeasurement m;
    m.t_meas = range_sample.t_s;
    m.t_arrival = range_sample.t_s;
    m.valid = true;
    m.p_w_hit = hit;
    // Range noise plus 2 cm for the beam's footprint on a deck that is not a perfect plane.
    m.var_z_m2 = sc.range_finder.noise_std_m * sc.range_finder.noise_std_m + 0.02 * 0.02;
    count_add(est.add(m));
  }

  void count_add(estimation::AddResult r) {
    if (r != estimation::AddResult::kQueued) ++result.counters.estimator_add_rejected;
  }

  /// The estimator's prediction as the planner's DeckPrediction (k = 0..N at 0.1 s).
  void update_prediction(double t_now) {
    if (ne) {  // MPC-NE's own prediction
      ne->predict(t_now, deck_pred);
      return;
    }
    deck_pred.valid = false;
    if (!predictor.predict(est, t_now, pad_pred) || !pad_pred.valid) return;
    deck_pred.t0_s = pad_pred.t0;
    deck_pred.pad[0] = pad_pred.now;
    deck_pred.position_cov_trace_m2[0] = pad_pred.now_cov.topLeftCorner<3, 3>().trace();
    for (int i = 0; i < estimation::kPredictionSteps; ++i) {
      const auto u = static_cast<std::size_t>(i);
      deck_pred.pad[u + 1] = pad_pred.samples[u];
      deck_pred.position_cov_trace_m2[u + 1] = pad_pred.cov[u].topLeftCorner<3, 3>().trace();
    }
    deck_pred.valid = true;
  }

  double cov_trace_at(double tq) const {
    const double u = std::clamp((tq - deck_pred.t0_s) / mpc::kStepS, 0.0,
                                static_cast<double>(planner::kPredictionSamples - 1));
    const auto i = std::min(static_cast<std::size_t>(u), deck_pred.pad.size() - 2);
    const double s = u - static_cast<double>(i);
    return (1 - s) * deck_pred.position_cov_trace_m2[i] +
           s * deck_pred.position_cov_trace_m2[i + 1];
  }

  bool prediction_feasible() const {
    if (!deck_pred.valid) return false;
    std::array<mission::PadPredictionSample, planner::kPredictionSamples> samples{};
    for (std::size_t i = 0; i < samples.size(); ++i) {
      samples[i].p_w_pad = deck_pred.pad[i].p_w;
      samples[i].v_w_pad = deck_pred.pad[i].v_w;
      samples[i].euler_pad = deck_pred.pad[i].euler;
      samples[i].euler_rate_pad = deck_pred.pad[i].euler_rate;
    }
    return mission::evaluate_feasibility(samples, mpc::kStepS, feasibility).feasible();
  }

  // --- UAV side --------------------------------------------------------------------------
  sensing::BodyTruth uav_truth() const {
    const UavBodyState& s = uav.state();
    sensing::BodyTruth b;
    b.p_w = s.p_w;
    b.R_w_x = s.R_w_b();
    b.v_w = s.v_w;
    b.omega_x = s.omega_b;
    return b;
  }

  math::EulerState uav_estimate() const {
    math::EulerState x;
    x.p_w = odom.p_w_c;
    x.euler = odom.euler_w_c;
    x.v_w = odom.v_w_c;
    x.euler_rate = math::euler_rate_from_body_rate(odom.euler_w_c, odom.omega_c);
    return x;
  }

  math::EulerState uav_truth_state() const {
    const UavBodyState& s = uav.state();
    return euler_state_of(s.p_w, s.R_w_b(), s.v_w, s.omega_b);
  }

  void sample_uav_sensors() {
    const sensing::BodyTruth truth = uav_truth();
    if (const auto m = odom_model.step(t, truth)) {
      if (m->valid) odom_sampled = *m;
      odom_q.push(*m);
    }
    const math::EulerState pad = pad_truth_at(t);
    sensing::PoseTruth pad_pose;
    pad_pose.p_w = pad.p_w;
    pad_pose.R_w_x = math::rotation_from_euler(pad.euler);
    if (const auto m = tag.step(t, truth, pad_pose, odom_sampled)) {
      if (m->valid) tag_q.push(*m);
    }
    if (const auto m = uvdar.step(t, truth, pad_pose, odom_sampled)) {
      if (m->valid) uvdar_q.push(*m);
    }
    while (const auto m = odom_q.pop(t)) {
      if (m->valid) {
        odom = *m;
        have_odom = true;
      }
    }
    if (k % n_rate == 0 || k % n_imu == 0) imu_sample = uav_imu.sample(uav);
    if (k % n_rf == 0) range_sample = range_finder.sample(uav, surfaces);
    if (k % n_imu == 0) {
      mission::TouchdownInput in;
      in.t_s = t;
      in.thrust_cmd_n = controller.command().allocation.achieved.thrust_n;
      if (!rotor_cmd.armed) in.thrust_cmd_n = 0.0;
      in.specific_force_z_mps2 = imu_sample.specific_force_b.z();
      in.range_m = range_sample.valid ? range_sample.distance_m : kNaN;
      detector.update(in);
      if (detector.touchdown() && std::isnan(result.touchdown_detected_time_s)) {
        result.touchdown_detected_time_s = detector.detection_time_s();
      }
    }
  }

  void mission_cycle(TraceSink* sink) {
    feed_estimator(t);
    // The prediction (20 covariance propagations of the 51-state filter) is refreshed
    // every cycle in FOLLOW and LANDING, at the 10 Hz planner rate otherwise; in between
    // the state machine reads the last one at the current time.
    const bool slow =
        msm.phase() == mission::Phase::kNavigation || msm.phase() == mission::Phase::kNone;
    if (!slow || mission_cycles % n_slow_prediction == 0 || !deck_pred.valid) {
      update_prediction(t);
    }
    ++mission_cycles;
    mission::MissionInput in;
    in.t_s = t;
    in.landing_requested = true;
    in.uav_flying = rotor_cmd.armed && have_odom;
    const math::EulerState x = uav_estimate();
    if (have_odom) {
      in.p_w_uav = x.p_w;
      in.v_w_uav = x.v_w;
    }
    in.t_last_link_s = t_last_link;
    in.t_last_visual_s = t_last_visual;
    if (deck_pred.valid) {
      const math::EulerState pad = deck_pred.at(t);
      in.p_w_pad = pad.p_w;
      in.v_w_pad = pad.v_w;
      in.pad_position_cov_trace_m2 = cov_trace_at(t);
      if (have_odom) {
        in.height_above_deck_m =
            planner.feet_height_above_deck(x, pad) + planner.params().landing_gear_height_m;
      }
      in.prediction_feasible = prediction_feasible();
    }
    in.touchdown_detected = detector.touchdown();
    if (ne) ne->adapt_mission_input(t, in);  // MPC-NE's guard inputs
    const mission::MissionOutput out = msm.update(in);
    if (out.transitioned) on_transition(out.event);
    state = msm.state();
    if (state == mission::State::kLanded) rotor_cmd.armed = false;

    if (!have_odom) return;
    planner::UavPlanState ps;
    ps.t_s = t;
    ps.x = x;
    if (ne) {  // MPC-NE plans from the odometry (its own model state)
      const bool ne_due = ne->due(t, state);
      if (ne_due && sink) sink->plan_begin(t);
      ne->plan(ps, state, deck_pred, controller, result.counters, last_plan);
      if (ne_due && sink) sink->plan_end(t, planner.last());
      return;
    }
    plan_initial_state(t, ps.x);
    const bool due = planner.due(t, state);
    if (due && sink) sink->plan_begin(t);
    const auto t_solve = std::chrono::steady_clock::now();
    const planner::PlanOutput& plan = planner.update(ps, state, deck_pred);
    const double solve_us =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t_solve)
            .count();
    if (due && sink) sink->plan_end(t, plan);
    const PlanCycle cycle{plan.status, plan.mpc.iterations, plan.mpc.max_slack,
                          &plan.mpc.trajectory};
    if (hand_over_plan(cycle, controller, result.counters, last_plan)) {
      solve_us_pending = solve_us;
      if (sink) sink->plan(t, plan.mpc.trajectory, solve_us);
    }
  }

  /// The MPC's initial state (Scenario::plan_init): x holds the odometry on entry.
  void plan_initial_state(double tq, math::EulerState& x) {
    if (sc.plan_init.mode == PlanInit::Mode::kMeasured || !last_plan.valid()) return;
    const auto& smp = last_plan.samples;
    const int n = last_plan.size;
    const double t0 = smp[0].t;
    if (!(tq >= t0) || tq > t0 + 2.0 * mpc::kStepS || n < 2) return;
    const int i = std::min(static_cast<int>((tq - t0) / mpc::kStepS), n - 2);
    const auto& a = smp[static_cast<std::size_t>(i)];
    const auto& b = smp[static_cast<std::size_t>(i + 1)];
    const double s = std::clamp((tq - a.t) / (b.t - a.t), 0.0, 1.0);
    math::EulerState r;
    r.euler = (1 - s) * a.euler + s * b.euler;
    r.euler_rate = (1 - s) * a.euler_rate + s * b.euler_rate;
    if (sc.plan_init.mode == PlanInit::Mode::kReferenceAttitude) {
      x.euler.x() = r.euler.x();
      x.euler.y() = r.euler.y();
      x.euler_rate = r.euler_rate;
      return;
    }
    // Position and velocity as the tracker interpolates them (quintic Hermite).
    // (Sampling the tracker at tq is what the position loop does at this tick anyway.)
    const control::Reference ref = controller.tracker().sample(tq, x.p_w, x.euler.z());
    const Eigen::AngleAxisd att_err(math::rotation_from_euler(r.euler).transpose() *
                                    math::rotation_from_euler(x.euler));
    if ((ref.p_w - x.p_w).norm() > sc.plan_init.reset_position_m ||
        (ref.v_w - x.v_w).norm() > sc.plan_init.reset_velocity_mps ||
        std::abs(att_err.angle()) > sc.plan_init.reset_attitude_rad) {
      ++result.counters.plan_resets;
      return;
    }
    x.p_w = ref.p_w;
    x.v_w = ref.v_w;
    x.euler = r.euler;
    x.euler_rate = r.euler_rate;
  }

  void on_transition(const mission::MissionEvent& e) {
    if (result.events.size() < result.events.capacity()) {
      result.events.push_back(EventRecord{e.t_s, e.from, e.to, e.reason});
    }
    if (e.to == mission::State::kDescent) t_last_descent = e.t_s;
    if (e.to == mission::State::kLanded) {
      result.landed_time_s = e.t_s;
      t_end_limit = std::min(t_end_limit, e.t_s + sc.settle_after_landed_s);
    }
    if (e.to == mission::State::kAborted) {
      if (!deck_contact_done) result.outcome = Outcome::kAborted;
      finish();
    }
  }

  control::UavState controller_state() const {
    control::UavState s;
    s.p_w = odom.p_w_c;
    s.v_w = odom.v_w_c;
    s.R_w_b = odom.R_w_c;
    s.omega_b = imu_sample.omega_b;  // the rate loop runs on the gyro
    return s;
  }

  void control_step() {
    if (!rotor_cmd.armed) return;
    if (!have_odom) {
      rotor_cmd.omega_radps.setConstant(uav.hover_omega_radps());
      return;
    }
    const control::UavState s = controller_state();
    if (k % n_pos == 0) controller.update_position(t, s, n_pos * dt);
    if (k % n_rate == 0) {
      rotor_cmd.omega_radps = controller.update_rates(s, n_rate * dt).omega_radps;
    }
  }

  // --- contact, metrics, end -----------------------------------------------------------
  void check_contact() {
    if (deck_contact_done) return;
    bool deck_now = false, water_now = false;
    for (const FootContact& f : uav.contact().feet) {
      deck_now = deck_now || f.surface == SurfaceKind::kDeck;
      water_now = water_now || f.surface == SurfaceKind::kWater;
    }
    if (water_now && !water_touched) {
      water_touched = true;
      if (sc.success.forbid_water_contact) {
        end_on_contact("water", Outcome::kWaterContact);
        return;
      }
    }
    if (!hull_touched && hull_box.touched(uav.foot_positions_w(), uav.state().p_w, surfaces)) {
      hull_touched = true;
      if (sc.success.forbid_hull_contact) {
        end_on_contact("hull", Outcome::kHullContact);
        return;
      }
    }
    if (!deck_now) return;
    deck_contact_done = true;
    if (std::isnan(result.first_contact_time_s)) {
      result.first_contact_time_s = t;
      result.first_contact_surface = "deck";
    }
    result.touchdown = true;
    compute_metrics(uav.state(), t);
    t_end_limit = std::min(t_end_limit, t + sc.max_after_contact_s);
  }

  void end_on_contact(std::string_view surface, Outcome o) {
    result.first_contact_time_s = t;
    result.first_contact_surface = surface;
    result.outcome = o;
    result.metrics.total_time_s = t;
    finish();
  }

  void compute_metrics(const UavBodyState& s, double tc) {
    Eigen::Vector3d p_pad, v_pad, w_pad;
    Eigen::Matrix3d R_pad;
    pad_at(tc, p_pad, R_pad, v_pad, w_pad);
    LandingMetrics& m = result.metrics;
    const Eigen::Vector3d r_p = R_pad.transpose() * (s.p_w - p_pad);
    m.position_error_m = std::hypot(r_p.x(), r_p.y());
    m.touchdown_x_pad_m = r_p.x();
    m.touchdown_y_pad_m = r_p.y();
    const Eigen::Vector3d v_deck = v_pad + w_pad.cross(s.p_w - p_pad);
    const Eigen::Vector3d v_rel_p = R_pad.transpose() * (s.v_w - v_deck);
    m.horizontal_velocity_error_mps = std::hypot(v_rel_p.x(), v_rel_p.y());
    m.vertical_impact_velocity_mps = -v_rel_p.z();
    const Eigen::Vector3d e_uav = math::euler_from_rotation(s.R_w_b());
    const Eigen::Vector3d e_pad = math::euler_from_rotation(R_pad);
    m.roll_error_deg = math::wrap_angle(e_uav.x() - e_pad.x()) * kRadToDeg;
    m.pitch_error_deg = math::wrap_angle(e_uav.y() - e_pad.y()) * kRadToDeg;
    m.yaw_error_deg = math::wrap_angle(e_uav.z() - e_pad.z()) * kRadToDeg;
    m.landing_duration_s = tc - t_last_descent;  // NaN without a Descent
    m.total_time_s = tc;
    if (deck_pred.valid) {
      result.pad_estimate_error_w = deck_pred.at(tc).p_w - p_pad;
    }
    const SuccessCriteria& sc_ = sc.success;
    if (!inside_pad(r_p, sc_.pad_margin_m)) {
      result.outcome = Outcome::kOutsidePad;
    } else if (!(m.vertical_impact_velocity_mps <= sc_.max_vertical_impact_mps)) {
      result.outcome = Outcome::kImpactTooFast;
    } else if (!(std::abs(m.roll_error_deg) <= sc_.max_roll_error_deg)) {
      result.outcome = Outcome::kRollError;
    } else if (!(std::abs(m.pitch_error_deg) <= sc_.max_pitch_error_deg)) {
      result.outcome = Outcome::kPitchError;
    } else {
      result.outcome = Outcome::kSuccess;
    }
  }

  void diverged() {
    if (!deck_contact_done) result.outcome = Outcome::kDiverged;
    finish();
  }

  void finish() {
    if (finished) return;
    finished = true;
    result.end_time_s = t;
    result.final_state = msm.state();
    result.metrics.aborted_landings = msm.aborted_landings();
    if (!result.touchdown && std::isnan(result.metrics.total_time_s)) {
      result.metrics.total_time_s = t;
    }
    result.success = result.touchdown && result.outcome == Outcome::kSuccess;
    RunCounters& c = result.counters;
    for (int i = 0; i < estimation::kNumChannels; ++i) {
      const estimation::ChannelCounters& cc = est.counters(static_cast<estimation::Channel>(i));
      c.estimator_gated += static_cast<long>(cc.gated);
      c.estimator_forced += static_cast<long>(cc.forced);
      c.estimator_accepted += static_cast<long>(cc.accepted);
    }
    c.wave_identifications = est.identifications();
    if (ne) {
      c.wave_identifications = ne->estimator().fft_count();
      c.estimator_accepted = ne->tags_used();
      c.estimator_add_rejected = ne->tags_rejected();
    }
    c.link_sent = static_cast<long>(link.sent());
    c.link_lost = static_cast<long>(link.lost());
    c.queue_overflows =
        static_cast<long>(gnss_q.overflows() + imu_q.overflows() + odom_q.overflows() +
                          tag_q.overflows() + uvdar_q.overflows());
  }

  /// Everything at the current time t after the physics step (and at t = 0).
  void after_physics(TraceSink* sink = nullptr) {
    boat_ahead_of(t);
    if (finished) return;
    update_surfaces(t);
    if (k > 0) check_contact();
    if (finished) return;
    sample_uav_sensors();
    if (k % n_mission == 0) mission_cycle(sink);
    if (finished) return;
    control_step();
    if (sink && k % n_trace == 0) trace(*sink);
    if (t >= t_end_limit - 1e-9) {
      if (!deck_contact_done) result.outcome = Outcome::kTimeLimit;
      finish();
    }
  }

  bool step(TraceSink* sink) {
    if (finished) return false;
    // The deck moves during the step: take it at mid-step.
    update_surfaces(t + 0.5 * dt);
    const FlightStepStatus fs = uav.step(rotor_cmd, surfaces);
    ++k;
    t = static_cast<double>(k) * dt;
    if (fs == FlightStepStatus::kDiverged) {
      diverged();
      return false;
    }
    after_physics(sink);
    return !finished;
  }

  void trace(TraceSink& sink) {
    row.t_s = t;
    row.uav = uav_truth_state();
    row.deck = pad_truth_at(t);
    if (deck_pred.valid) {
      row.pad_estimate = deck_pred.pad[0];
      row.pad_cov_trace_m2 = deck_pred.position_cov_trace_m2[0];
    } else {
      row.pad_estimate = math::EulerState::from_vector(math::Vector12::Constant(kNaN));
      row.pad_cov_trace_m2 = kNaN;
    }
    const control::Reference& r = controller.reference();
    row.ref_p_w = r.p_w;
    row.ref_v_w = r.v_w;
    row.ref_a_w = r.a_w;
    row.ref_heading_rad = r.heading_rad;
    row.state = msm.state();
    row.phase = msm.phase();
    const planner::PlanOutput& plan = planner.last();
    row.plan_status = plan.status;
    row.mpc_status = plan.mpc.status;
    row.mpc_iterations = plan.mpc.iterations;
    row.d_to_deck_m = plan.d_to_deck_m;
    if (ne) {
      row.plan_status = ne->planner().last().status;
      row.d_to_deck_m = ne->planner().last().feet_height_above_deck_m;
    }
    row.thrust_cmd_n = rotor_cmd.armed ? controller.command().allocation.achieved.thrust_n : 0.0;
    row.feet_in_contact = uav.contact().feet_in_contact;
    row.t_last_visual_s = t_last_visual;
    row.t_last_link_s = t_last_link;
    row.touchdown_detected = detector.touchdown();
    row.rotor_omega_radps = uav.state().rotor_omega_radps;
    row.solve_us = solve_us_pending;
    solve_us_pending = kNaN;
    sink.row(row);
  }
};

World::World(const Scenario& scenario, std::uint64_t seed)
    : impl_(std::make_unique<Impl>(scenario, seed)) {}
World::~World() = default;

bool World::step(TraceSink* sink) {
  return impl_->step(sink);
}

RunResult World::run(TraceSink* sink) {
  while (impl_->step(sink)) {
  }
  return impl_->result;
}

double World::time_s() const {
  return impl_->t;
}
bool World::finished() const {
  return impl_->finished;
}
mission::State World::mission_state() const {
  return impl_->msm.state();
}
const RunResult& World::result() const {
  return impl_->result;
}
const Scenario& World::scenario() const {
  return impl_->sc;
}
const sea::WaveField& World::waves() const {
  return impl_->waves;
}

RunResult run_landing(const Scenario& scenario, std::uint64_t seed, TraceSink* sink) {
  World w(scenario, seed);
  return w.run(sink);
}

}  // namespace deckland::sim
