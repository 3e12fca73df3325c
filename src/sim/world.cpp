/// @file
/// The world's construction, the boat side and the order of one tick (world_impl.hpp).
#include "deckland/sim/world.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <utility>

#include "deckland/math/rotation.hpp"
#include "deckland/sim/pilot_setup.hpp"
#include "world_impl.hpp"
#include "world_setup.hpp"

namespace deckland::sim {

using detail::controller_params;
using detail::euler_state_of;
using detail::flight_params;
using detail::start_follow_altitude;
using detail::steps_per;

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

/// The boat's CoG position at t = 0 is only known after its history has run; the UAV
/// start is placed then. kFollow needs the pad height too.
struct Start {
  Eigen::Vector3d p_w = Eigen::Vector3d::Zero();
  double yaw = 0.0;
};

}  // namespace

World::Impl::Impl(const Scenario& s, std::uint64_t sd, std::unique_ptr<PilotPort> port)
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
      faults(s.faults, stream_seed(sd, kFaults)),
      odom_model(s.uav_odometry, stream_seed(sd, kOdometry), 0.0),
      tag(s.apriltag, stream_seed(sd, kAprilTag), 0.0),
      uvdar(s.uvdar, stream_seed(sd, kUvdar), 0.0),
      uav_imu(s.uav_imu, stream_seed(sd, kUavImu)),
      range_finder(s.range_finder, stream_seed(sd, kRangeFinder)),
      pilot(port ? std::move(port) : make_pilot_port(s)),
      controller(controller_params(s)),
      uav(flight_params(s), stream_seed(sd, kFlight)),
      surfaces(waves, s.usv),
      post_judge(PostContactParams{
          s.success.max_bounce_m, s.success.settle_hold_s,
          tip_over_angle_deg(s.uav.foot_half_span_m, s.uav.landing_gear_height_m)}) {
  result.seed = sd;
  result.landing_profile = pilot->landing_profile();
  result.events.reserve(mission::EventLog::kCapacity);
  result.aborts.reserve(mission::EventLog::kCapacity);
  start_boat();
  run_history();
  start_uav();
  t_end_limit = sc.time_limit_s;
  after_physics();  // sensors, mission and control at t = 0
}

void World::Impl::start_boat() {
  sim::start_boat(sc, -sc.usv_history_s, boat, autopilot);
  pad_track.reset(boat.time(), boat.pad_state());
}

void World::Impl::step_boat() {
  if (boat_steps % n_autopilot == 0) {
    boat_cmd = autopilot.update(boat.state(), n_autopilot * sc.usv.dt_s);
  }
  const usv::StepStatus st = boat.step(boat_cmd);
  ++boat_steps;
  if (st == usv::StepStatus::kDiverged) {
    diverged();
    return;
  }
  const double tb = boat.time();
  pad_track.advance(tb, boat.pad_state());
  // The truth (its acceleration costs a wave sample at every hull point) only when a boat
  // sensor samples: the IMU at 50 Hz and the GNSS at 5 Hz of the boat's 100 Hz steps.
  if (usv_gnss.due(tb) || usv_imu.due(tb)) {
    const sensing::BodyTruth truth = usv_body_truth(boat, sc.usv.gravity_mps2);
    if (auto m = usv_gnss.step(tb, truth)) {
      if (faults.apply(*m)) {
        send_boat(gnss_q, *m);
      } else {
        ++fault_dropped;
      }
    }
    if (auto m = usv_imu.step(tb, truth)) {
      if (faults.apply(*m)) {
        send_boat(imu_q, *m);
      } else {
        ++fault_dropped;
      }
    }
  }
  if (const std::optional<double> turn = faults.boat_turn_due(tb)) {
    // The boat's crew (or its mission) turns it: heading hold, thrusters on, at the mission's
    // speed (a drifting boat turns on the spot).
    const double yaw = math::euler_from_rotation(boat.state().R_w_b()).z();
    const double speed = sc.boat.mode == BoatMode::kDrift ? 0.0 : sc.boat.speed_mps;
    autopilot.hold_heading(yaw + *turn, speed);
  }
}

math::EulerState World::Impl::pad_truth_at(double tq) const {
  const PadInterpolator::Sample pad = pad_track.at(tq);
  return euler_state_of(pad.p_w_pad, pad.R_w_pad, pad.v_w_pad,
                        pad.R_w_pad.transpose() * pad.omega_w);
}

void World::Impl::update_surfaces(double tq) {
  const PadInterpolator::Sample pad = pad_track.at(tq);
  surfaces.set(tq, pad.p_w_pad, pad.R_w_pad, pad.v_w_pad, pad.omega_w);
}

void World::Impl::run_history() {
  const int n_adv =
      std::max(1, static_cast<int>(std::lround(1.0 / (sc.rates.mission_hz * sc.usv.dt_s))));
  long i = 0;
  while (!finished && boat.time() < -1e-9) {
    step_boat();
    if (++i % n_adv == 0) {
      feed_pilot(boat.time());
      pilot->advance_estimation(boat.time());
    }
  }
  boat_ahead_of(0.0);
}

void World::Impl::start_uav() {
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

void World::Impl::after_physics(TraceSink* sink) {
  boat_ahead_of(t);
  if (finished) return;
  if (!faults.empty()) faults.update(t, pilot->state());
  update_surfaces(t);
  if (k > 0) check_contact();
  if (finished) return;
  sample_uav_sensors();
  if (k % n_mission == 0) mission_cycle(sink);
  if (finished) return;
  control_step();
  if (sink && k % n_trace == 0) trace(*sink);
  if (t >= t_end_limit - 1e-9) {
    result.outcome = deck_contact_done ? judged_outcome() : outcome_without_contact();
    finish();
  }
}

bool World::Impl::step(TraceSink* sink) {
  if (finished) return false;
  // The deck moves during the step: take it at mid-step.
  update_surfaces(t + 0.5 * dt);
  if (!faults.empty()) uav.set_disturbance(faults.step_wind(t, dt), faults.rotor_thrust_scale(t));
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

World::World(const Scenario& scenario, std::uint64_t seed)
    : impl_(std::make_unique<Impl>(scenario, seed, nullptr)) {}
World::World(const Scenario& scenario, std::uint64_t seed, std::unique_ptr<PilotPort> port)
    : impl_(std::make_unique<Impl>(scenario, seed, std::move(port))) {}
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
  return impl_->pilot->state();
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
