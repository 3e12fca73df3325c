#include "deckland/baseline/mpc_ne_planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "deckland/math/rotation.hpp"

namespace deckland::baseline {
namespace {

using mission::State;

bool finite(const math::EulerState& s) {
  return s.to_vector().allFinite();
}

bool landing_state(State s) {
  return s == State::kDescent || s == State::kFlare;
}

}  // namespace

void MpcNePlannerParams::validate() const {
  mpc.validate();
  auto check = [](bool ok, const char* name, double v) {
    if (!ok) {
      throw std::invalid_argument(std::string("MpcNePlannerParams.") + name + ": invalid value " +
                                  std::to_string(v));
    }
  };
  check(tracking_altitude_m > 0.0 && std::isfinite(tracking_altitude_m), "tracking_altitude_m",
        tracking_altitude_m);
  check(follow_rate_hz > 0.0 && std::isfinite(follow_rate_hz), "follow_rate_hz", follow_rate_hz);
  check(landing_gear_height_m >= 0.0 && std::isfinite(landing_gear_height_m),
        "landing_gear_height_m", landing_gear_height_m);
  check(touchdown_press_m >= 0.0 && std::isfinite(touchdown_press_m), "touchdown_press_m",
        touchdown_press_m);
  check(plan_timeout_s > 0.0 && std::isfinite(plan_timeout_s), "plan_timeout_s", plan_timeout_s);
  check(max_closing_mps >= 0.0 && std::isfinite(max_closing_mps), "max_closing_mps",
        max_closing_mps);
}

MpcNePlanner::MpcNePlanner(const MpcNePlannerParams& params)
    : params_(params),
      mpc_((params.validate(), params.mpc)),
      t_last_plan_s_(-std::numeric_limits<double>::infinity()) {}

void MpcNePlanner::reset() {
  mpc_.reset();
  out_ = MpcNePlanOutput{};
  t_last_plan_s_ = -std::numeric_limits<double>::infinity();
  last_state_ = State::kIdle;
  heading_latched_ = false;
  heading_ref_ = 0.0;
}

bool MpcNePlanner::plans_in(State state) {
  return state == State::kTracking || state == State::kTrackingStable || landing_state(state);
}

bool MpcNePlanner::due(double t_s, State state) const {
  if (state != last_state_) return true;
  return t_s - t_last_plan_s_ >= 1.0 / params_.follow_rate_hz - 1e-9;
}

bool MpcNePlanner::build_reference(const planner::UavPlanState& uav, State state,
                                   const planner::DeckPrediction& deck) {
  if (!deck.valid) return false;
  const math::EulerState pad_now = deck.at(uav.t_s);
  if (!finite(pad_now)) return false;
  PointMassReference& r = out_.reference;
  const bool landing = landing_state(state);
  r.landing_cost = landing;
  const double g = params_.landing_gear_height_m;
  for (int k = 0; k < kPmHorizon; ++k) {
    const auto i = static_cast<std::size_t>(k);
    const math::EulerState pad = deck.at(uav.t_s + (k + 1) * kPmStepS);
    if (!finite(pad)) return false;
    r.heading[i] = heading_ref_;
    r.heading_rate[i] = 0.0;
    r.a_w[i].setZero();
    r.touchdown_z[i] = pad.p_w.z() + g;
    r.tilt_sq[i] = pad.euler.x() * pad.euler.x() + pad.euler.y() * pad.euler.y();
    r.vz_floor[i] = kNoVzFloor;
    if (landing) {
      r.p_w[i] =
          Eigen::Vector3d(pad.p_w.x(), pad.p_w.y(), pad.p_w.z() + g - params_.touchdown_press_m);
      r.v_w[i] = pad.v_w;
      // The closing limit slows or stops the descent; it never makes the UAV climb (a wrong
      // heave-rate forecast must not send it up).
      if (params_.max_closing_mps > 0.0) {
        r.vz_floor[i] = std::min(0.0, pad.v_w.z() - params_.max_closing_mps);
      }
    } else {
      r.p_w[i] =
          Eigen::Vector3d(pad.p_w.x(), pad.p_w.y(), pad_now.p_w.z() + params_.tracking_altitude_m);
      r.v_w[i] = Eigen::Vector3d(pad.v_w.x(), pad.v_w.y(), 0.0);
    }
  }
  out_.feet_height_above_deck_m = uav.x.p_w.z() - g - pad_now.p_w.z();
  return true;
}

const MpcNePlanOutput& MpcNePlanner::update(const planner::UavPlanState& uav, State state,
                                            const planner::DeckPrediction& deck) {
  if (!plans_in(state)) {
    out_.status = planner::PlanStatus::kNotPlanning;
    last_state_ = state;
    return out_;
  }
  if (!std::isfinite(uav.t_s) || !finite(uav.x)) {
    out_.status = planner::PlanStatus::kInvalidInput;
    return out_;
  }
  if (!due(uav.t_s, state)) {
    out_.status = planner::PlanStatus::kNotDue;
    return out_;
  }
  if (!heading_latched_) {
    heading_ref_ = math::wrap_angle(uav.x.euler.z());
    heading_latched_ = true;
  }
  if (!build_reference(uav, state, deck)) {
    out_.status = planner::PlanStatus::kNoPrediction;
    return out_;
  }
  PointMassState x0;
  x0.p_w = uav.x.p_w;
  x0.v_w = uav.x.v_w;
  x0.heading = uav.x.euler.z();
  // Yaw rate from the Euler rates (the heading is the ZYX yaw).
  x0.heading_rate = uav.x.euler_rate.z();
  PointMassState xp;
  Eigen::Vector4d up;
  if (uav.t_s - t_last_plan_s_ <= params_.plan_timeout_s && mpc_.plan_state_at(uav.t_s, xp, up)) {
    x0.a_w = xp.a_w;
  } else {
    const Eigen::Vector3d b3 = math::rotation_from_euler(uav.x.euler).col(2);
    x0.a_w = b3.z() > 0.2
                 ? Eigen::Vector3d(kGravity * b3.x() / b3.z(), kGravity * b3.y() / b3.z(), 0.0)
                 : Eigen::Vector3d::Zero();
  }
  const PointMassResult& res = mpc_.solve(uav.t_s, x0, out_.reference);
  out_.mpc_status = res.status;
  out_.qp_iterations = res.iterations;
  out_.landing_cost = res.landing_cost;
  switch (res.status) {
    case PointMassStatus::kSolved:
      out_.status = planner::PlanStatus::kPlanned;
      break;
    case PointMassStatus::kFallback:
      out_.status = planner::PlanStatus::kFallback;
      break;
    case PointMassStatus::kInvalidInput:
      out_.status = planner::PlanStatus::kInvalidInput;
      out_.trajectory.size = 0;
      return out_;
  }
  out_.trajectory = res.trajectory;
  t_last_plan_s_ = uav.t_s;
  last_state_ = state;
  return out_;
}

}  // namespace deckland::baseline
