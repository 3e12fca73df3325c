/// @file
/// The world's UAV side: its sensors (to the pilot and the flight controller), the pilot's
/// mission cycle with its trajectories to the tracker, and the control loops.
#include "world_impl.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

#include "deckland/math/rotation.hpp"
#include "world_setup.hpp"

namespace deckland::sim {

using detail::euler_state_of;

sensing::BodyTruth World::Impl::uav_truth() const {
  const UavBodyState& s = uav.state();
  sensing::BodyTruth b;
  b.p_w = s.p_w;
  b.R_w_x = s.R_w_b();
  b.v_w = s.v_w;
  b.omega_x = s.omega_b;
  return b;
}

math::EulerState World::Impl::uav_truth_state() const {
  const UavBodyState& s = uav.state();
  return euler_state_of(s.p_w, s.R_w_b(), s.v_w, s.omega_b);
}

void World::Impl::sample_uav_sensors() {
  const sensing::BodyTruth truth = uav_truth();
  if (auto m = odom_model.step(t, truth)) {
    faults.apply(*m);  // an odometry jump moves everything the UAV composes with it
    if (m->valid) odom_sampled = *m;
    odom_q.push(*m);
  }
  const math::EulerState pad = pad_truth_at(t);
  sensing::PoseTruth pad_pose;
  pad_pose.p_w = pad.p_w;
  pad_pose.R_w_x = math::rotation_from_euler(pad.euler);
  if (auto m = tag.step(t, truth, pad_pose, odom_sampled); m && m->valid) {
    if (faults.apply(*m)) {
      tag_q.push(*m);
    } else {
      ++fault_dropped;
    }
  }
  if (auto m = uvdar.step(t, truth, pad_pose, odom_sampled); m && m->valid) {
    if (faults.apply(*m)) {
      uvdar_q.push(*m);
    } else {
      ++fault_dropped;
    }
  }
  while (const auto m = odom_q.pop(t)) {
    pilot->add(*m);
    if (m->valid) {
      odom = *m;
      have_odom = true;
    }
  }
  if (k % n_rate == 0 || k % n_imu == 0) imu_sample = uav_imu.sample(uav);
  if (k % n_rf == 0) {
    range_sample = range_finder.sample(uav, surfaces);
    pilot->add(onboard::RangeReturn{range_sample.t_s, range_sample.valid, range_sample.distance_m});
  }
  if (k % n_imu == 0) {
    onboard::TouchdownSample in;
    in.t_s = t;
    in.thrust_cmd_n = controller.command().allocation.achieved.thrust_n;
    if (!rotor_cmd.armed) in.thrust_cmd_n = 0.0;
    in.specific_force_z_mps2 = imu_sample.specific_force_b.z();
    pilot->add(in);
    if (pilot->touchdown_detected() && std::isnan(result.touchdown_detected_time_s)) {
      result.touchdown_detected_time_s = pilot->touchdown_time_s();
    }
  }
}

void World::Impl::mission_cycle(TraceSink* sink) {
  feed_pilot(t);
  onboard::CycleInput in;
  in.t_s = t;
  in.landing_requested = true;
  in.armed = rotor_cmd.armed;
  const onboard::CycleOutput& out = pilot->cycle(in);
  if (out.transitioned) on_transition(out.event);
  if (out.state == mission::State::kLanded) rotor_cmd.armed = false;
  if (out.trajectory == nullptr) return;
  controller.set_trajectory(*out.trajectory);  // the tracker accepts what the pilot's does
  controller.set_disturbance(out.disturbance_accel_w);
  solve_us_pending = out.solve_us;
  if (sink) sink->plan(t, *out.trajectory, out.solve_us);
}

void World::Impl::on_transition(const mission::MissionEvent& e) {
  const EventRecord rec{e.t_s, e.from, e.to, e.reason};
  if (result.events.size() < result.events.capacity()) result.events.push_back(rec);
  const bool fallback = mission::phase_of(e.from) == mission::Phase::kLanding &&
                        e.from != mission::State::kLanded &&
                        (e.to == mission::State::kTracking || e.to == mission::State::kClimb);
  if ((fallback || e.to == mission::State::kAborted) &&
      result.aborts.size() < result.aborts.capacity()) {
    result.aborts.push_back(AbortRecord{rec, faults.active(e.t_s)});
  }
  if (e.to == mission::State::kDescent) t_last_descent = e.t_s;
  if (e.to == mission::State::kLanded) {
    result.landed_time_s = e.t_s;  // the run goes on until the landing has settled
  }
  if (e.to == mission::State::kAborted) {
    // The pilot holds (onboard::Pilot::hold): the run goes on to check that it is safe.
    aborted = true;
    result.aborted_time_s = e.t_s;
    t_end_limit = std::min(t_end_limit, e.t_s + sc.abort_hold_s);
  }
}

control::UavState World::Impl::controller_state() const {
  control::UavState s;
  s.p_w = odom.p_w_c;
  s.v_w = odom.v_w_c;
  s.R_w_b = odom.R_w_c;
  s.omega_b = imu_sample.omega_b;  // the rate loop runs on the gyro
  return s;
}

void World::Impl::control_step() {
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

}  // namespace deckland::sim
