#include "deckland/planner/trajectory_generator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "deckland/math/rotation.hpp"
#include "deckland/mpc/tilt_alignment.hpp"
#include "deckland/planner/approach_guide.hpp"
#include "deckland/planner/heading_profile.hpp"

namespace deckland::planner {
namespace {

using math::Vector12;
namespace idx = math::idx;
using mission::State;

mpc::WeightSet make_weights(const std::array<double, math::kNx>& base) {
  mpc::WeightSet w;
  for (int j = 0; j < math::kNx; ++j) {
    w.q[static_cast<std::size_t>(j)] = mpc::WeightTerm{base[static_cast<std::size_t>(j)], 0.0, 0.0};
  }
  return w;
}

bool finite(const math::EulerState& s) {
  return s.to_vector().allFinite();
}

/// A speed that starts at v0 and moves toward v_max at no more than accel: at time t, the
/// speed [m/s] and the distance covered since 0 [m].
struct Ramp {
  double speed;
  double distance;
};
Ramp ramp(double v0, double v_max, double accel, double t) {
  const double v = std::clamp(v0, -v_max, v_max);
  const double speed = v < v_max ? std::min(v_max, v + accel * t) : v_max;
  const double t_ramp = std::max(0.0, (v_max - v) / accel);
  if (t <= t_ramp) return {speed, v * t + 0.5 * accel * t * t};
  return {speed, v * t_ramp + 0.5 * accel * t_ramp * t_ramp + v_max * (t - t_ramp)};
}

/// Sets the reference's heading and heading rate from a turn.
void set_heading(Vector12& r, const HeadingTurn& turn) {
  r(idx::kYaw) = turn.yaw;
  r(idx::kYawRate) = turn.rate;
}

bool is_navigation(State s) {
  return s == State::kGetAltitude || s == State::kApproach || s == State::kClimb;
}

}  // namespace

// Navigation (Get altitude, Approach, Climb): position and heading with Table 4's base
// position weights; the velocity weights at 10 make the UAV follow the moving point
// reference smoothly instead of lunging at it. Design choice (the paper gives Q only
// for the landing).
mpc::WeightSet PhaseWeights::navigation_default() {
  return make_weights({30, 30, 40, 1, 1, 50, 10, 10, 10, 1, 1, 1});
}

// FOLLOW: §4.3 "if the UAV is following the USV, the penalization of the UAV's and
// USV's linear velocity difference is increased": 50 on vx, vy (from 10), the rest as
// Table 4's bases with a moderate vz weight. Design choice.
mpc::WeightSet PhaseWeights::follow_default() {
  return make_weights({30, 30, 40, 1, 1, 50, 50, 50, 50, 1, 1, 1});
}

// Descent: Table 4 without FAA (the paper's Q far from the deck), but with the horizontal
// position weighted 3 + 27 e^(-2 d) instead of 30, d the feet's height above the deck (eq. 25's
// form; our change, issue 15 item 1; README "The Descent wobble"): 3 in most of the Descent,
// 8.5 at the 0.8 m flare height, Table 4's 30 at the deck. At 30 on every stage the plan nulled
// a centimetre of the pad estimate's wander within a fraction of a second. That wander is
// mostly the boat GNSS's Doppler noise (0.1 m/s at 5 Hz) through the estimated pad velocity
// (the deck's own acceleration is ~0.01 m/s^2 on a calm sea), and following it tilted the UAV
// by 1.3 deg std in Descent. High up, the UAV only has to stay over the pad; the Flare (Table
// 4) makes the touchdown precise. Chosen on seeds no judging campaign uses, calm-sea Descent
// tilt std (drift-moderate with A = 0.01 m, seeds 11-16) / campaign-drift-moderate at seed 77
// (40 runs) position mean and roll std / mpc-replay's seven rows, RMS touchdown tilt:
//   30 (Table 4):       1.31 deg / 0.108 m, 1.12 deg / 1.14 deg
//   3:                  0.79 deg / 0.108 m, 1.20 deg / 1.48 deg
//   3 + 27 e^(-2 d):    0.82 deg / 0.109 m, 1.15 deg / 1.17 deg
//   3 + 27 e^(-d):      0.90 deg / 0.110 m, 1.14 deg / 1.09 deg
// (10 and 1: 1.01 and 0.76 deg calm, 0.109 and 0.116 m.) A flat 3 let the UAV reach the flare
// height off the centre, and the Flare's 30 then moved it sideways during the alignment
// (replay row 700: 2.5 deg roll at touchdown, 0.5 with 30).
mpc::WeightSet PhaseWeights::descent_default() {
  mpc::WeightSet w = mpc::WeightSet::descent_table4();
  w.q[0] = w.q[1] = mpc::WeightTerm{3.0, 27.0, 2.0};
  return w;
}

void PlannerParams::validate() const {
  auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      throw std::invalid_argument(std::string("PlannerParams.") + name +
                                  ": expected a positive number, got " + std::to_string(v));
    }
  };
  positive(navigation_rate_hz, "navigation_rate_hz");
  positive(follow_rate_hz, "follow_rate_hz");
  positive(approach_speed_mps, "approach_speed_mps");
  positive(climb_speed_mps, "climb_speed_mps");
  positive(reference_accel_mps2, "reference_accel_mps2");
  positive(reference_yaw_rate_radps, "reference_yaw_rate_radps");
  positive(reference_yaw_accel_radps2, "reference_yaw_accel_radps2");
  positive(pad_half_length_m, "pad_half_length_m");
  positive(pad_half_width_m, "pad_half_width_m");
  if (!(flare_floor_m >= 0.0) || !(landing_gear_height_m >= 0.0) || !(over_pad_margin_m >= 0.0)) {
    throw std::invalid_argument(
        "PlannerParams: flare_floor_m, landing_gear_height_m and over_pad_margin_m must be >= 0");
  }
  weights.navigation.validate();
  weights.follow.validate();
  weights.descent.validate();
  weights.flare.validate();
}

TrajectoryGenerator::TrajectoryGenerator(const PlannerParams& params,
                                         const mission::LandingProfile& profile,
                                         const mpc::MpcParams& mpc_params,
                                         const uav::UavParams& uav)
    : params_(params),
      profile_(profile),
      mpc_(mpc_params, uav),
      flare_weights_(params.faa ? params.weights.flare : params.weights.flare.without_faa()),
      gravity_mps2_(uav.gravity_mps2),
      t_last_plan_s_(-std::numeric_limits<double>::infinity()),
      u_prev_(Eigen::Vector4d::Constant(mpc_.u_hover())) {
  params_.validate();
  profile_.validate();
}

void TrajectoryGenerator::reset() {
  mpc_.reset();
  out_ = PlanOutput{};
  t_last_plan_s_ = -std::numeric_limits<double>::infinity();
  last_state_ = State::kIdle;
  u_prev_.setConstant(mpc_.u_hover());
  have_u_prev_ = false;
}

const mpc::WeightSet& TrajectoryGenerator::weights_for(State state) const {
  switch (state) {
    case State::kTracking:
    case State::kTrackingStable:
      return params_.weights.follow;
    case State::kDescent:
      return params_.weights.descent;
    case State::kFlare:
    case State::kLanded:
      return flare_weights_;
    default:
      return params_.weights.navigation;
  }
}

bool TrajectoryGenerator::due(double t_s, State state) const {
  const double rate = is_navigation(state) ? params_.navigation_rate_hz : params_.follow_rate_hz;
  if (state != last_state_) {
    return true;
  }
  return t_s - t_last_plan_s_ >= 1.0 / rate - 1e-9;
}

double height_above_plane(const Eigen::Vector3d& p, const math::EulerState& pad) {
  const Eigen::Vector3d n = math::rotation_from_euler(pad.euler).col(2);
  if (n.z() < 0.2) {  // a deck tilted beyond ~78 deg: the vertical distance is meaningless
    return p.z() - pad.p_w.z();
  }
  return n.dot(p - pad.p_w) / n.z();
}

double TrajectoryGenerator::feet_height_above_deck(const math::EulerState& uav,
                                                   const math::EulerState& pad) const {
  return planner::feet_height_above_deck(uav, pad, params_.landing_gear_height_m);
}

bool TrajectoryGenerator::over_pad(const math::EulerState& uav, const math::EulerState& pad) const {
  const Eigen::Vector2d d = (uav.p_w - pad.p_w).head<2>();
  const double c = std::cos(pad.euler.z()), s = std::sin(pad.euler.z());
  const double along = c * d.x() + s * d.y();
  const double across = -s * d.x() + c * d.y();
  return std::abs(along) <= params_.pad_half_length_m + params_.over_pad_margin_m &&
         std::abs(across) <= params_.pad_half_width_m + params_.over_pad_margin_m;
}

bool TrajectoryGenerator::build_reference(const UavPlanState& uav, State state,
                                          const DeckPrediction& deck,
                                          std::array<Vector12, mpc::kHorizon>& ref) const {
  const math::EulerState& x = uav.x;
  const bool have_deck = deck.valid && finite(deck.at(uav.t_s));
  const double g = params_.landing_gear_height_m;
  // Descent/Flare guide height of the feet above the deck, starting at the current one.
  const bool landing =
      state == State::kDescent || state == State::kFlare || state == State::kLanded;
  ApproachGuide guide;
  if (deck.valid && landing) {
    const math::EulerState pad_now = deck.at(uav.t_s);
    guide = approach_guide(
        height_above_plane(x.p_w, pad_now) - g, x.v_w.z() - pad_now.v_w.z(),
        state != State::kDescent, profile_, -params_.flare_floor_m,
        state == State::kDescent ? descent_hold_m_ : -std::numeric_limits<double>::infinity());
  }
  const TurnLimits turn_limits{params_.reference_yaw_rate_radps,
                               params_.reference_yaw_accel_radps2};
  for (int i = 0; i < mpc::kHorizon; ++i) {
    const double tk = (i + 1) * mpc::kStepS;
    Vector12 r = Vector12::Zero();
    math::EulerState pad;
    if (have_deck) {
      pad = deck.at(uav.t_s + tk);
    }
    switch (state) {
      case State::kGetAltitude:
      case State::kClimb: {
        const double target_z = state == State::kClimb
                                    ? std::max(profile_.approach_altitude_m, x.p_w.z())
                                    : profile_.approach_altitude_m;
        const double dz = target_z - x.p_w.z();
        // The climb starts at the UAV's own vertical speed and changes at most at
        // reference_accel_mps2 (a step to the climb speed saturated the rotors over the first
        // stages: each flight's first plan took ~500 QP iterations).
        const Ramp climb = ramp(std::copysign(1.0, dz) * x.v_w.z(), params_.climb_speed_mps,
                                params_.reference_accel_mps2, tk);
        r.segment<2>(idx::kX) = x.p_w.head<2>();
        r(idx::kZ) = x.p_w.z() + std::copysign(std::min(std::abs(dz), climb.distance), dz);
        r(idx::kVz) = std::abs(dz) > climb.distance ? std::copysign(climb.speed, dz) : 0.0;
        double yaw = x.euler.z();
        if (have_deck && (pad.p_w - x.p_w).head<2>().norm() > 2.0) {
          yaw = std::atan2(pad.p_w.y() - x.p_w.y(), pad.p_w.x() - x.p_w.x());
        }
        set_heading(r, turn_toward(x.euler.z(), x.euler_rate.z(), yaw, turn_limits, tk));
        break;
      }
      case State::kApproach: {
        if (!have_deck) {
          return false;
        }
        const Eigen::Vector2d to_usv = (pad.p_w - x.p_w).head<2>();
        const double dist = to_usv.norm();
        // The carrot moves from the UAV's own speed toward the USV, changing at most at
        // reference_accel_mps2 up to the approach speed.
        const Eigen::Vector2d dir =
            dist > 1e-6 ? Eigen::Vector2d(to_usv / dist) : Eigen::Vector2d::Zero();
        const Ramp carrot = ramp(x.v_w.head<2>().dot(dir), params_.approach_speed_mps,
                                 params_.reference_accel_mps2, tk);
        const bool far = dist > carrot.distance;
        r.segment<2>(idx::kX) = far ? Eigen::Vector2d(x.p_w.head<2>() + carrot.distance * dir)
                                    : Eigen::Vector2d(pad.p_w.head<2>());
        r.segment<2>(idx::kVx) =
            far ? Eigen::Vector2d(carrot.speed * dir) : Eigen::Vector2d(pad.v_w.head<2>());
        r(idx::kZ) = profile_.approach_altitude_m;
        const double heading = dist > 2.0 ? std::atan2(to_usv.y(), to_usv.x()) : pad.euler.z();
        set_heading(r, turn_toward(x.euler.z(), x.euler_rate.z(), heading, turn_limits, tk));
        break;
      }
      case State::kTracking:
      case State::kTrackingStable: {
        if (!have_deck) {
          return false;
        }
        r.segment<3>(idx::kX) = pad.p_w + Eigen::Vector3d(0, 0, profile_.tracking_altitude_m);
        r.segment<3>(idx::kVx) = pad.v_w;
        r(idx::kVz) = 0.0;  // hold h_t above the mean deck, not its heave
        r(idx::kZ) = deck.at(uav.t_s).p_w.z() + profile_.tracking_altitude_m;
        // The pad's heading, turned to at no more than the reference yaw rate (after the
        // Approach the UAV faces the boat, not along its deck: up to half a turn).
        set_heading(r, turn_toward(x.euler.z(), x.euler_rate.z(), pad.euler.z(), turn_limits, tk,
                                   pad.euler_rate.z()));
        break;
      }
      case State::kDescent:
      case State::kFlare:
      case State::kLanded: {
        if (!have_deck) {
          return false;
        }
        const bool flare = state != State::kDescent;
        const double h = guide.feet_height_m[static_cast<std::size_t>(i)];
        const double vz_rel = guide.rate_mps[static_cast<std::size_t>(i)];
        if (flare) {
          // Full pad state (§4.3): the touchdown pose is the pad plus the landing-gear
          // height along the pad normal; the approach runs along the normal too.
          const Eigen::Vector3d n = math::rotation_from_euler(pad.euler).col(2);
          r.segment<3>(idx::kX) = pad.p_w + n * (g + h);
          r.segment<3>(idx::kRoll) = pad.euler;
          r.segment<3>(idx::kVx) = pad.v_w + n * vz_rel;
          r.segment<3>(idx::kRollRate) = pad.euler_rate;
        } else {  // the deck's attitude is kept for the alignment below
          r.segment<3>(idx::kX) = pad.p_w + Eigen::Vector3d(0, 0, g + h);
          r.segment<3>(idx::kVx) = pad.v_w + Eigen::Vector3d(0, 0, vz_rel);
          r.segment<3>(idx::kRoll) = pad.euler;
          r.segment<3>(idx::kRollRate) = pad.euler_rate;
        }
        break;
      }
      case State::kIdle:
      case State::kAborted:
        return false;
    }
    ref[static_cast<std::size_t>(i)] = r;
  }
  if (landing) {
    mpc::shape_landing_attitude(ref, guide.feet_height_m,
                                params_.faa && params_.tilt_consistent_reference,
                                state == State::kDescent, profile_.alignment_time_s, gravity_mps2_);
  }
  return true;
}

const PlanOutput& TrajectoryGenerator::update(const UavPlanState& uav, State state,
                                              const DeckPrediction& deck) {
  if (state == State::kIdle || state == State::kAborted || state == State::kLanded) {
    out_.status = PlanStatus::kNotPlanning;
    last_state_ = state;
    return out_;
  }
  if (!std::isfinite(uav.t_s) || !finite(uav.x)) {
    out_.status = PlanStatus::kInvalidInput;
    return out_;
  }
  if (!due(uav.t_s, state)) {
    out_.status = PlanStatus::kNotDue;
    return out_;
  }
  if (!build_reference(uav, state, deck, out_.reference)) {
    out_.status = PlanStatus::kNoPrediction;
    return out_;
  }
  const bool have_deck = deck.valid && finite(deck.at(uav.t_s));
  const math::EulerState pad_now = have_deck ? deck.at(uav.t_s) : math::EulerState{};
  // Without a deck, "distance to the deck" is the height above the water (no FAA effect:
  // the navigation weights have no alpha terms).
  out_.d_to_deck_m = have_deck ? feet_height_above_deck(uav.x, pad_now)
                               : uav.x.p_w.z() - params_.landing_gear_height_m;
  out_.over_pad = have_deck && over_pad(uav.x, pad_now);
  // u_prev: the input the previous plan applies now; after a gap, hover.
  if (!have_u_prev_ || uav.t_s - t_last_plan_s_ > 2.0 * mpc::kStepS) {
    u_prev_.setConstant(mpc_.u_hover());
  }
  out_.mpc = mpc_.solve(uav.t_s, uav.x.to_vector(), u_prev_, out_.reference, weights_for(state),
                        out_.d_to_deck_m, out_.over_pad);
  switch (out_.mpc.status) {
    case mpc::MpcStatus::kSolved:
      out_.status = PlanStatus::kPlanned;
      break;
    case mpc::MpcStatus::kFallback:
      out_.status = PlanStatus::kFallback;
      break;
    case mpc::MpcStatus::kInvalidInput:
      out_.status = PlanStatus::kInvalidInput;
      return out_;
  }
  u_prev_ = out_.mpc.u_first;
  have_u_prev_ = true;
  t_last_plan_s_ = uav.t_s;
  last_state_ = state;
  return out_;
}

std::string_view to_string(PlanStatus s) {
  switch (s) {
    case PlanStatus::kPlanned:
      return "planned";
    case PlanStatus::kFallback:
      return "fallback";
    case PlanStatus::kNotDue:
      return "not_due";
    case PlanStatus::kNotPlanning:
      return "not_planning";
    case PlanStatus::kNoPrediction:
      return "no_prediction";
    case PlanStatus::kInvalidInput:
      return "invalid_input";
  }
  return "unknown";
}

}  // namespace deckland::planner
