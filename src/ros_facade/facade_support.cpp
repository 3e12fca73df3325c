/// @file
/// Loading, the context and the cycle's result (facade_support.hpp), and the verdict names.
#include "facade_support.hpp"

#include <stdexcept>

#include <Eigen/Geometry>

#include "deckland/math/rotation.hpp"

#include "deckland/app/yaml_config.hpp"
#include "deckland/mpc/landing_mpc.hpp"

namespace deckland::ros_facade {

const char* to_string(Verdict v) {
  switch (v) {
    case Verdict::kAccepted:
      return "accepted";
    case Verdict::kUnused:
      return "unused";
    case Verdict::kNonFinite:
      return "non_finite";
    case Verdict::kWrongFrame:
      return "wrong_frame";
    case Verdict::kFromFuture:
      return "from_future";
    case Verdict::kTooOld:
      return "too_old";
    case Verdict::kBadCovariance:
      return "bad_covariance";
    case Verdict::kInvalid:
      return "invalid";
    case Verdict::kNoOdometry:
      return "no_odometry";
    case Verdict::kRejected:
      return "rejected";
  }
  return "unknown";
}

Quat quaternion_from_euler(const Vec3& euler) {
  const Eigen::Quaterniond q(math::rotation_from_euler(Eigen::Vector3d(euler.x, euler.y, euler.z)));
  return {q.x(), q.y(), q.z(), q.w()};
}

Vec3 euler_from_quaternion(const Quat& q) {
  const Eigen::Vector3d e = math::euler_from_rotation(
      Eigen::Quaterniond(q.w, q.x, q.y, q.z).normalized().toRotationMatrix());
  return {e.x(), e.y(), e.z()};
}

void Outbox::clear() {
  uav_odometry.clear();
  usv_gnss.clear();
  usv_gnss_velocity.clear();
  usv_imu.clear();
  apriltag.clear();
  uvdar.clear();
  range.clear();
  uav_imu.clear();
  thrust.clear();
}

std::size_t Outbox::size() const {
  return uav_odometry.size() + usv_gnss.size() + usv_gnss_velocity.size() + usv_imu.size() +
         apriltag.size() + uvdar.size() + range.size() + uav_imu.size() + thrust.size();
}

namespace detail {

app::LoadedScenario load(const Config& config, const std::optional<std::uint64_t>& seed) {
  try {
    return app::load_scenario_file(config.scenario_path, config.overrides, seed);
  } catch (const std::exception& e) {
    throw std::runtime_error(e.what());
  }
}

Context context(const Config& config, const sim::Scenario& s) {
  Context c(config);
  c.r_b_antenna = s.usv_gnss.r_b_antenna;
  c.odometry_white_position_m = s.uav_odometry.sigma_pos_white_m;
  c.odometry_white_rate_radps = s.uav_odometry.sigma_rate_white_radps;
  c.apriltag_mount = s.apriltag.mount;
  return c;
}

namespace {
Vec3 vec(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}
}  // namespace

void fill(const onboard::Pilot& pilot, const onboard::CycleOutput& out, CycleResult& r) {
  r.status = std::string(onboard::to_string(out.status));
  r.state = std::string(mission::to_string(out.state));
  r.phase = std::string(mission::to_string(out.phase));
  r.state_id = static_cast<int>(out.state);
  r.transitioned = out.transitioned;
  if (out.transitioned) {
    const mission::MissionEvent& e = out.event;
    r.transition = {e.t_s,
                    std::string(mission::to_string(e.from)),
                    std::string(mission::to_string(e.to)),
                    std::string(mission::to_string(e.reason)),
                    static_cast<int>(e.from),
                    static_cast<int>(e.to),
                    static_cast<int>(e.reason)};
  }
  r.new_plan = out.trajectory != nullptr;
  r.disturbance_accel = vec(out.disturbance_accel_w);
  r.plan.clear();
  if (out.trajectory != nullptr) {
    for (int k = 0; k < out.trajectory->size; ++k) {
      const mpc::TrajectorySample& s = out.trajectory->samples[static_cast<std::size_t>(k)];
      r.plan.push_back(
          {s.t, vec(s.p_w), vec(s.v_w), vec(s.a_w), vec(s.euler), vec(s.euler_rate), s.heading});
    }
  }
  r.plan_status = std::string(planner::to_string(out.plan.status));
  r.mpc_status = std::string(mpc::to_string(out.plan.mpc_status));
  r.plan_status_id = static_cast<int>(out.plan.status);
  r.mpc_status_id = static_cast<int>(out.plan.mpc_status);
  r.qp_iterations = out.plan.iterations;
  r.solve_us = out.solve_us;
  r.d_to_deck_m = out.plan.d_to_deck_m;
  const planner::DeckPrediction& d = pilot.deck_prediction();
  r.deck_prediction_valid = d.valid;
  r.deck_prediction.clear();
  if (d.valid) {
    for (std::size_t k = 0; k < d.pad.size(); ++k) {
      const math::EulerState& p = d.pad[k];
      r.deck_prediction.push_back({d.t0_s + static_cast<double>(k) * mpc::kStepS, vec(p.p_w),
                                   vec(p.euler), vec(p.v_w), vec(p.euler_rate),
                                   d.position_cov_trace_m2[k]});
    }
  }
  r.touchdown = pilot.touchdown().touchdown();
  r.touchdown_time_s = pilot.touchdown().detection_time_s();
  r.aborted_landings = pilot.mission().aborted_landings();
  r.t_last_visual_s = pilot.t_last_visual_s();
  r.t_last_link_s = pilot.t_last_link_s();
  const onboard::PilotCounters c = pilot.counters();
  r.plans = c.plans;
  r.plan_fallbacks = c.plan_fallbacks;
}

}  // namespace detail
}  // namespace deckland::ros_facade
