/// The closed-loop landing replay (see replay_landing.hpp).
#include "replay_landing.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "deckland/math/rotation.hpp"
#include "deckland/mpc/tilt_alignment.hpp"
#include "deckland/planner/approach_guide.hpp"
#include "deckland/uav/dynamics.hpp"

namespace deckland::app {

namespace {
namespace idx = math::idx;
constexpr double kRadToDeg = 180.0 / std::numbers::pi;

Eigen::Vector3d deck_normal(const math::Vector12& deck) {
  return math::rotation_from_euler(deck.segment<3>(idx::kRoll)).col(2);
}

/// Signed distance of the lowest landing foot above the deck plane [m].
double lowest_foot_clearance(const uav::UavParams& uav, const math::Vector12& x,
                             const math::Vector12& deck) {
  const Eigen::Matrix3d R = math::rotation_from_euler(x.segment<3>(idx::kRoll));
  const Eigen::Vector3d n = deck_normal(deck);
  const Eigen::Vector3d p = x.segment<3>(idx::kX), pd = deck.segment<3>(idx::kX);
  double lowest = std::numeric_limits<double>::infinity();
  for (double sx : {-1.0, 1.0}) {
    for (double sy : {-1.0, 1.0}) {
      const Eigen::Vector3d foot_b(sx * uav.foot_half_span_m, sy * uav.foot_half_span_m,
                                   -uav.landing_gear_height_m);
      lowest = std::min(lowest, n.dot(p + R * foot_b - pd));
    }
  }
  return lowest;
}

/// The plant over one MPC step, with touchdown detection in its substeps.
class Plant {
 public:
  Plant(const ReplayConfig& cfg, const mpc::LandingMpc& mpc) : cfg_(cfg), mpc_(mpc) {
    const double dt = mpc::kStepS / cfg.substeps;
    fine_ = uav::discretise(mpc.linearisation(), dt, mpc.input_scale());
  }
  /// Advances x from t over one step under u (scaled). Returns true at touchdown and
  /// then sets x, t_td and deck_td to the interpolated contact instant.
  bool step(math::Vector12& x, double t, const Eigen::Vector4d& u, const DeckRecording& deck,
            double& t_td, math::Vector12& deck_td) const {
    const double h = mpc::kStepS / cfg_.substeps;
    const double psi0 = x(idx::kYaw);
    const Eigen::Matrix3d Rz = math::rot_z(psi0);
    const Eigen::Vector3d p0 = x.segment<3>(idx::kX);
    math::Vector12 xy = x;  // yaw-aligned frame of the step start (linear plant)
    xy.segment<3>(idx::kX).setZero();
    xy(idx::kYaw) = 0.0;
    xy.segment<3>(idx::kVx) = Rz.transpose() * x.segment<3>(idx::kVx);
    const Eigen::Vector4d u_dev = u.array() - mpc_.u_hover();
    const uav::Vector4 omega_sq = u * mpc_.input_scale();
    double clearance_prev = lowest_foot_clearance(cfg_.uav, x, deck.at(t));
    for (int s = 1; s <= cfg_.substeps; ++s) {
      const math::Vector12 x_prev = x;
      if (cfg_.plant == PlantKind::kLinear) {
        xy = fine_.Ad * xy + fine_.Bd * u_dev;
        x = xy;
        x.segment<3>(idx::kX) = p0 + Rz * xy.segment<3>(idx::kX);
        x.segment<3>(idx::kVx) = Rz * xy.segment<3>(idx::kVx);
        x(idx::kYaw) = psi0 + xy(idx::kYaw);
      } else {
        x = uav::rk4_step(cfg_.uav, x, omega_sq, h);
      }
      const double ts = t + s * h;
      const math::Vector12 d_now = deck.at(ts);
      const double clearance = lowest_foot_clearance(cfg_.uav, x, d_now);
      if (clearance <= 0.0) {
        const double a = clearance_prev / (clearance_prev - clearance);
        x = x_prev + a * (x - x_prev);
        t_td = ts - h + a * h;
        deck_td = deck.at(t_td);
        return true;
      }
      clearance_prev = clearance;
    }
    return false;
  }

 private:
  const ReplayConfig& cfg_;
  const mpc::LandingMpc& mpc_;
  uav::DiscreteLinearModel fine_;
};
}  // namespace

ReplayResult run_replay(const DeckRecording& deck, const ReplayConfig& cfg) {
  if (cfg.start_row < 0 || cfg.start_row + 1 >= deck.rows()) {
    throw std::invalid_argument("start row " + std::to_string(cfg.start_row) +
                                " is outside the recording (" + std::to_string(deck.rows()) +
                                " rows)");
  }
  planner::PlannerParams pp = cfg.planner;
  pp.landing_gear_height_m = cfg.uav.landing_gear_height_m;
  planner::TrajectoryGenerator gen(pp, cfg.landing, cfg.mpc, cfg.uav);
  const mpc::LandingMpc& mpc = gen.mpc();
  const Plant plant(cfg, mpc);
  const uav::UavParams& u = cfg.uav;

  ReplayResult out;
  const int last = deck.rows() - 1;
  const double t_start = deck.t[static_cast<std::size_t>(cfg.start_row)];
  const math::Vector12 deck0 = deck.x[static_cast<std::size_t>(cfg.start_row)];
  math::Vector12 x = math::Vector12::Zero();
  x.segment<3>(idx::kX) = deck0.segment<3>(idx::kX);
  x(idx::kZ) += cfg.start_height_m + u.landing_gear_height_m;
  x(idx::kYaw) = deck0(idx::kYaw);
  x.segment<3>(idx::kVx) = deck0.segment<3>(idx::kVx);
  Eigen::Vector4d u_prev = Eigen::Vector4d::Constant(mpc.u_hover());
  bool flare = false;

  for (int row = cfg.start_row; row < last; ++row) {
    const double t = deck.t[static_cast<std::size_t>(row)];
    const math::Vector12& deck_now = deck.x[static_cast<std::size_t>(row)];
    // The deck prediction is the recorded future (rows row .. row + N, clamped).
    planner::DeckPrediction pred;
    pred.t0_s = t;
    for (int k = 0; k < planner::kPredictionSamples; ++k) {
      const auto i = static_cast<std::size_t>(std::min(row + k, last));
      pred.pad[static_cast<std::size_t>(k)] = math::EulerState::from_vector(deck.x[i]);
      pred.position_cov_trace_m2[static_cast<std::size_t>(k)] = 0.0;
    }
    pred.valid = true;
    planner::UavPlanState ps;
    ps.t_s = t;
    ps.x = math::EulerState::from_vector(x);
    const double d = planner::feet_height_above_deck(ps.x, pred.pad[0], u.landing_gear_height_m);
    flare = flare || d <= cfg.landing.flare_height_m;
    const mission::State state = flare ? mission::State::kFlare : mission::State::kDescent;

    const auto c0 = std::chrono::steady_clock::now();
    const planner::PlanOutput& plan = gen.update(ps, state, pred);
    const auto c1 = std::chrono::steady_clock::now();
    const double us = std::chrono::duration<double, std::micro>(c1 - c0).count();
    if (plan.status != planner::PlanStatus::kPlanned &&
        plan.status != planner::PlanStatus::kFallback) {
      throw std::runtime_error("replay: the planner did not plan at t = " + std::to_string(t) +
                               " s (status " + std::to_string(static_cast<int>(plan.status)) + ")");
    }
    const mpc::MpcResult& res = plan.mpc;
    CycleInput in;
    in.t = t;
    in.x0 = x;
    in.u_prev = u_prev;
    in.reference = plan.reference;
    in.weights = gen.weights_for(state);
    in.flare = flare;
    in.d = plan.d_to_deck_m;
    in.over_pad = plan.over_pad;

    TraceRow tr;
    tr.t = t;
    tr.uav = x;
    tr.deck = deck_now;
    tr.u = res.u_first;
    tr.du = res.du[0];
    tr.solve_us = us;
    tr.status = res.status;
    out.trace.push_back(tr);
    out.inputs.push_back(in);
    out.solve_us.push_back(us);
    out.cycles += 1;
    out.fallbacks += res.status == mpc::MpcStatus::kSolved ? 0 : 1;
    u_prev = res.u_first;

    double t_td = 0.0;
    math::Vector12 deck_td;
    if (plant.step(x, t, u_prev, deck, t_td, deck_td)) {
      out.touched_down = true;
      out.touchdown_time_s = t_td - t_start;
      const Eigen::Vector3d n = deck_normal(deck_td);
      const Eigen::Vector3d e = x.segment<3>(idx::kX) - deck_td.segment<3>(idx::kX);
      out.position_error_m = (e - n * n.dot(e)).norm();
      out.roll_error_deg = math::wrap_angle(x(idx::kRoll) - deck_td(idx::kRoll)) * kRadToDeg;
      out.pitch_error_deg = math::wrap_angle(x(idx::kPitch) - deck_td(idx::kPitch)) * kRadToDeg;
      out.yaw_error_deg = math::wrap_angle(x(idx::kYaw) - deck_td(idx::kYaw)) * kRadToDeg;
      const Eigen::Vector3d dv = x.segment<3>(idx::kVx) - deck_td.segment<3>(idx::kVx);
      out.vertical_impact_velocity_mps = -n.dot(dv);
      out.horizontal_velocity_error_mps = (dv - n * n.dot(dv)).norm();
      break;
    }
  }
  return out;
}

}  // namespace deckland::app
