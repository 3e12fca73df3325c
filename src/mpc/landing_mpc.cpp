#include "deckland/mpc/landing_mpc.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "deckland/math/discretize.hpp"
#include "deckland/math/rotation.hpp"

namespace deckland::mpc {

namespace {
namespace idx = math::idx;
constexpr int kNx = math::kNx;
constexpr int kNu = uav::kNu;
constexpr int kN = kHorizon;
constexpr int kSoftStates = 8;

/// The softened states, their slack group, in the order of the soft rows of a stage.
struct SoftRow {
  int state;
  SlackGroup group;
};
constexpr std::array<SoftRow, kSoftStates> kSoftRows{{
    {idx::kRoll, SlackGroup::kTilt},
    {idx::kPitch, SlackGroup::kTilt},
    {idx::kVx, SlackGroup::kHorizontalSpeed},
    {idx::kVy, SlackGroup::kHorizontalSpeed},
    {idx::kVz, SlackGroup::kVerticalSpeed},
    {idx::kRollRate, SlackGroup::kEulerRate},
    {idx::kPitchRate, SlackGroup::kEulerRate},
    {idx::kYawRate, SlackGroup::kEulerRate},
}};
constexpr int kSoftVx = 2, kSoftVy = 3;              // positions of vx, vy in kSoftRows
constexpr int kRowRotor = 0;                         // + i, 4 rows
constexpr int kRowSoft = kNu;                        // + 2 s (upper), + 2 s + 1 (lower)
constexpr int kRowAltitude = kNu + 2 * kSoftStates;  // 1 row
static_assert(kRowAltitude + 1 == kRowsPerStage);

int slack_var(SlackGroup g) {
  return kNdu + static_cast<int>(g);
}

double soft_bound(const StateBounds& b, int state) {
  switch (state) {
    case idx::kRoll:
    case idx::kPitch:
      return b.max_tilt_rad;
    case idx::kVx:
    case idx::kVy:
      return b.max_horizontal_speed_mps;
    case idx::kVz:
      return b.max_vertical_speed_mps;
    default:
      return b.max_euler_rate_radps;
  }
}
}  // namespace

std::string_view to_string(MpcStatus status) {
  switch (status) {
    case MpcStatus::kSolved:
      return "solved";
    case MpcStatus::kFallback:
      return "fallback";
    case MpcStatus::kInvalidInput:
      return "invalid_input";
  }
  return "unknown";
}

namespace {

/// The whole MPC stages (rounded, in [0, N]) from a plan at t_then to a solve at t_now;
/// if_not_finite when either time is not finite.
int stages_passed(double t_then, double t_now, int if_not_finite) {
  // Clamped to the horizon first: past it every staged entry falls off anyway.
  const double stages = std::clamp((t_now - t_then) / kStepS, 0.0, static_cast<double>(kN));
  return std::isfinite(stages) ? static_cast<int>(std::lround(stages)) : if_not_finite;
}

}  // namespace

struct LandingMpc::Workspace {
  MpcQp qp;
  MpcDualActiveSet solver;
  Eigen::MatrixXd h_static = Eigen::MatrixXd::Zero(kNdu, kNdu);   ///< R + sum base_j G_j
  math::Vector12 h_static_base = math::Vector12::Constant(-1.0);  ///< bases it was built for
  VectorZ z0 = VectorZ::Zero();
  VectorY reference = VectorY::Zero();
  VectorY free = VectorY::Zero();  ///< Phi z0
  VectorY work = VectorY::Zero();
  Eigen::Matrix<double, 2 * kHorizon, 1> free_soft_vxy =
      Eigen::Matrix<double, 2 * kHorizon, 1>::Zero();  ///< free response of vx_w, vy_w
  VectorY predicted = VectorY::Zero();
  /// Response of y_1..y_N to a unit constant acceleration along each axis of Y.
  Eigen::Matrix<double, kNy, 3> disturbance_response = Eigen::Matrix<double, kNy, 3>::Zero();
  Eigen::Vector3d disturbance_y = Eigen::Vector3d::Zero();  ///< of the current solve
  VectorDu g = VectorDu::Zero();
  VectorDu du = VectorDu::Zero();
  VectorDu prev_du = VectorDu::Zero();
  Eigen::Matrix<double, kNv, 1> x = Eigen::Matrix<double, kNv, 1>::Zero();
  /// The last solve's working set, unshifted, and that solve's time.
  std::array<ActiveConstraint, kNc + kNv> warm{};
  int warm_count = 0;
  double warm_t = 0.0;
  /// warm shifted to the current solve's stages.
  std::array<ActiveConstraint, kNc + kNv> warm_shifted{};
  bool has_prev = false;
  double prev_t = 0.0;    ///< the time of the plan prev_du belongs to
  int capped_in_row = 0;  ///< consecutive solves stopped at the real-time cap
  // The yaw-aligned frame of the current solve.
  Eigen::Vector3d p0 = Eigen::Vector3d::Zero();
  double psi0 = 0.0;
  Eigen::Matrix3d R_w_y = Eigen::Matrix3d::Identity();

  explicit Workspace(const DualActiveSetSettings& s) : solver(s) {}
};

LandingMpc::LandingMpc(const MpcParams& params, const uav::UavParams& uav)
    : params_(params), uav_(uav) {
  params_.validate();
  uav_.validate();
  lin_ = uav::hover_linearisation(uav_);
  const double w_max_sq = uav_.omega_max_radps * uav_.omega_max_radps;
  discrete_ = uav::discretise(lin_, kStepS, w_max_sq);
  condensed_ = std::make_unique<CondensedModel>(augment(discrete_));
  u_min_ = uav_.omega_min_radps * uav_.omega_min_radps / w_max_sq;
  u_hover_ = lin_.omega_sq_hover / w_max_sq;
  DualActiveSetSettings settings;
  settings.max_iterations = params_.max_iterations;
  ws_ = std::make_unique<Workspace>(settings);
  build_constant_rows();
  // The disturbance as an input of the continuous model (into v'), held over each step.
  Eigen::Matrix<double, kNx, 3> Ec = Eigen::Matrix<double, kNx, 3>::Zero();
  Ec.block<3, 3>(idx::kVx, 0).setIdentity();
  Eigen::Matrix<double, kNx, kNx> Ad;
  Eigen::Matrix<double, kNx, 3> Ed;
  math::discretize_zoh<kNx, 3>(lin_.Ac, Ec, kStepS, Ad, Ed);
  Eigen::Matrix<double, kNx, 3> x = Ed;  // y_1
  for (int k = 0; k < kN; ++k) {
    ws_->disturbance_response.block<kNx, 3>(k * kNx, 0) = x;
    x = Ad * x + Ed;
  }
}

LandingMpc::~LandingMpc() = default;

const MpcQp& LandingMpc::last_qp() const {
  return ws_->qp;
}

void LandingMpc::set_disturbance(const Eigen::Vector3d& accel_w) {
  disturbance_w_ = accel_w.allFinite() ? accel_w : Eigen::Vector3d::Zero();
}

void LandingMpc::reset() {
  ws_->warm_count = 0;
  ws_->has_prev = false;
  ws_->solver.clear_warm_start();
}

void LandingMpc::build_constant_rows() {
  MpcQp& qp = ws_->qp;
  const Eigen::MatrixXd& gamma = condensed_->gamma();
  qp.A.setZero();
  qp.H.setZero();
  qp.g.setZero();
  for (int k = 0; k < kN; ++k) {
    const int base = k * kRowsPerStage;
    for (int i = 0; i < kNu; ++i) {
      for (int m = 0; m <= k; ++m) {
        qp.A(base + kRowRotor + i, m * kNu + i) = 1.0;
      }
    }
    for (int s = 0; s < kSoftStates; ++s) {
      const SoftRow& sr = kSoftRows[static_cast<std::size_t>(s)];
      const double b = soft_bound(params_.bounds, sr.state);
      const auto row = gamma.row(k * kNx + sr.state);
      qp.A.row(base + kRowSoft + 2 * s).head<kNdu>() = row / b;
      qp.A(base + kRowSoft + 2 * s, slack_var(sr.group)) = -1.0;
      qp.A.row(base + kRowSoft + 2 * s + 1).head<kNdu>() = row / b;
      qp.A(base + kRowSoft + 2 * s + 1, slack_var(sr.group)) = 1.0;
    }
    qp.A.row(base + kRowAltitude).head<kNdu>() = gamma.row(k * kNx + idx::kZ);
    qp.A(base + kRowAltitude, slack_var(SlackGroup::kAltitude)) = 1.0;
  }
  qp.x_lower.head<kNdu>().setConstant(-params_.du_max);
  qp.x_upper.head<kNdu>().setConstant(params_.du_max);
  qp.x_lower.tail<kNumSlack>().setZero();
  qp.x_upper.tail<kNumSlack>().setConstant(kQpInf);
  for (int s = 0; s < kNumSlack; ++s) {
    qp.H(kNdu + s, kNdu + s) = params_.slack_weight_quadratic;
    qp.g(kNdu + s) = params_.slack_weight_linear;
  }
}

bool LandingMpc::inputs_finite(const math::Vector12& x0_w, const Eigen::Vector4d& u_prev,
                               const std::array<math::Vector12, kHorizon>& reference_w,
                               double d) const {
  if (!x0_w.allFinite() || !u_prev.allFinite() || !std::isfinite(d)) {
    return false;
  }
  return std::all_of(reference_w.begin(), reference_w.end(),
                     [](const math::Vector12& r) { return r.allFinite(); });
}

MpcResult LandingMpc::solve(double t_s, const math::Vector12& x0_w, const Eigen::Vector4d& u_prev,
                            const std::array<math::Vector12, kHorizon>& reference_w,
                            const WeightSet& weights, double d_to_deck, bool over_pad) {
  MpcResult out;
  Workspace& w = *ws_;
  MpcQp& qp = w.qp;
  const Eigen::Vector4d u_prev_c = u_prev.cwiseMax(u_min_).cwiseMin(1.0);
  if (!std::isfinite(t_s) || !inputs_finite(x0_w, u_prev, reference_w, d_to_deck)) {
    out.status = MpcStatus::kInvalidInput;
    out.u_first = u_prev.allFinite() ? u_prev_c : Eigen::Vector4d::Constant(u_hover_);
    return out;
  }

  // Yaw-aligned frame (file comment).
  w.p0 = x0_w.segment<3>(idx::kX);
  w.psi0 = x0_w(idx::kYaw);
  w.R_w_y = math::rot_z(w.psi0);
  const Eigen::Matrix3d R_y_w = w.R_w_y.transpose();
  w.z0.setZero();
  w.z0.segment<2>(idx::kRoll) = x0_w.segment<2>(idx::kRoll);
  w.z0.segment<3>(idx::kVx) = R_y_w * x0_w.segment<3>(idx::kVx);
  w.z0.segment<3>(idx::kRollRate) = x0_w.segment<3>(idx::kRollRate);
  w.z0.tail<kNu>() = u_prev_c.array() - u_hover_;
  double yaw_prev_w = 0.0, yaw_prev_y = 0.0;
  for (int k = 0; k < kN; ++k) {
    const math::Vector12& r = reference_w[static_cast<std::size_t>(k)];
    auto ry = w.reference.segment<kNx>(k * kNx);
    ry.segment<3>(idx::kX) = R_y_w * (r.segment<3>(idx::kX) - w.p0);
    ry.segment<2>(idx::kRoll) = r.segment<2>(idx::kRoll);
    const double yaw_y = k == 0 ? math::wrap_angle(r(idx::kYaw) - w.psi0)
                                : yaw_prev_y + math::wrap_angle(r(idx::kYaw) - yaw_prev_w);
    ry(idx::kYaw) = yaw_y;
    yaw_prev_w = r(idx::kYaw);
    yaw_prev_y = yaw_y;
    ry.segment<3>(idx::kVx) = R_y_w * r.segment<3>(idx::kVx);
    ry.segment<3>(idx::kRollRate) = r.segment<3>(idx::kRollRate);
  }

  // H(Q_t) = [R + sum_j base_j G_j] + sum_{FAA entries} alpha_j e^(-beta_j d) G_j.
  const math::Vector12 q = weights.at(d_to_deck);
  math::Vector12 q_base;
  for (int j = 0; j < kNx; ++j) {
    q_base(j) = weights.q[static_cast<std::size_t>(j)].base;
  }
  if (q_base != w.h_static_base) {
    condensed_->hessian(q_base, params_.terminal_weight, params_.r_du, w.h_static);
    w.h_static_base = q_base;
  }
  auto H_du = qp.H.topLeftCorner<kNdu, kNdu>();
  H_du = w.h_static;
  for (int j = 0; j < kNx; ++j) {
    const double extra = q(j) - q_base(j);
    if (extra != 0.0) {
      H_du += extra * condensed_->stage_term(j);
    }
  }

  // g = Gamma' W (Phi z0 + D d - r), D d the disturbance's response (set_disturbance).
  w.free.noalias() = condensed_->phi() * w.z0;
  w.disturbance_y = R_y_w * disturbance_w_;
  if (!disturbance_w_.isZero()) w.free.noalias() += w.disturbance_response * w.disturbance_y;
  w.work = w.free - w.reference;
  for (int k = 0; k < kN; ++k) {
    const math::Vector12& wk = (k + 1 < kN) ? q : params_.terminal_weight;
    w.work.segment<kNx>(k * kNx).array() *= wk.array();
  }
  w.g.noalias() = condensed_->gamma().transpose() * w.work;
  qp.g.head<kNdu>() = w.g;

  // The horizontal-speed bounds hold in W: v_w = Rz(psi0) v_y, so those rows rotate.
  const double c_psi = std::cos(w.psi0), s_psi = std::sin(w.psi0);
  const double b_h = params_.bounds.max_horizontal_speed_mps;
  for (int k = 0; k < kN; ++k) {
    const int base = k * kRowsPerStage;
    const auto gx = condensed_->gamma().row(k * kNx + idx::kVx);
    const auto gy = condensed_->gamma().row(k * kNx + idx::kVy);
    const int row_x = base + kRowSoft + 2 * kSoftVx, row_y = base + kRowSoft + 2 * kSoftVy;
    qp.A.row(row_x).head<kNdu>() = (c_psi / b_h) * gx - (s_psi / b_h) * gy;
    qp.A.row(row_x + 1).head<kNdu>() = qp.A.row(row_x).head<kNdu>();
    qp.A.row(row_y).head<kNdu>() = (s_psi / b_h) * gx + (c_psi / b_h) * gy;
    qp.A.row(row_y + 1).head<kNdu>() = qp.A.row(row_y).head<kNdu>();
    const double fx = w.free(k * kNx + idx::kVx), fy = w.free(k * kNx + idx::kVy);
    w.free_soft_vxy(2 * k) = c_psi * fx - s_psi * fy;
    w.free_soft_vxy(2 * k + 1) = s_psi * fx + c_psi * fy;
  }

  // Bounds of the rows.
  const double z_min_y = params_.water_level_z_m + params_.min_altitude_m - w.p0.z();
  for (int k = 0; k < kN; ++k) {
    const int base = k * kRowsPerStage;
    for (int i = 0; i < kNu; ++i) {
      qp.lower(base + kRowRotor + i) = u_min_ - u_prev_c(i);
      qp.upper(base + kRowRotor + i) = 1.0 - u_prev_c(i);
    }
    for (int s = 0; s < kSoftStates; ++s) {
      const SoftRow& sr = kSoftRows[static_cast<std::size_t>(s)];
      const double b = soft_bound(params_.bounds, sr.state);
      const double free = sr.state == idx::kVx   ? w.free_soft_vxy(2 * k)
                          : sr.state == idx::kVy ? w.free_soft_vxy(2 * k + 1)
                                                 : w.free(k * kNx + sr.state);
      const double c = free / b;
      qp.lower(base + kRowSoft + 2 * s) = -kQpInf;
      qp.upper(base + kRowSoft + 2 * s) = 1.0 - c;
      qp.lower(base + kRowSoft + 2 * s + 1) = -1.0 - c;
      qp.upper(base + kRowSoft + 2 * s + 1) = kQpInf;
    }
    qp.lower(base + kRowAltitude) = over_pad ? -kQpInf : z_min_y - w.free(k * kNx + idx::kZ);
    qp.upper(base + kRowAltitude) = kQpInf;
  }

  // Solve, warm-started by the previous working set shifted by one stage.
  QpInfo info;
  if (external_solver_ != nullptr) {
    info = external_solver_->solve(qp, w.x);
  } else {
    // The real-time cap, unless the last solves already stopped at it (MpcParams).
    const bool capped = w.capped_in_row < params_.max_capped_in_row;
    const int cap = capped ? std::min(params_.realtime_iterations, params_.max_iterations)
                           : params_.max_iterations;
    if (w.solver.settings().max_iterations != cap) w.solver.set_max_iterations(cap);
    w.solver.set_warm_start(shifted_working_set(t_s));
    info = w.solver.solve(qp, w.x);
    w.capped_in_row = info.status == QpStatus::kIterationLimit && capped ? w.capped_in_row + 1 : 0;
  }
  out.qp_status = info.status;
  out.iterations = info.iterations;
  out.objective = info.objective;

  if (info.status != QpStatus::kSolved || !w.x.allFinite()) {
    // At the iteration cap the dual iterate is not primal feasible, so the plan falls
    // back; its working set is where the solver had got to, and the next solve goes on
    // from it (shifted like an optimal one) instead of starting again from nothing. With
    // a low cap a cold start thus spreads over a few cycles of bounded time, each with the
    // previous plan (MpcParams::max_iterations says why the default cap is not low).
    w.warm_count = 0;
    if (info.status == QpStatus::kIterationLimit) keep_working_set(t_s);
    fallback(t_s, u_prev_c, out);
    return out;
  }
  out.status = MpcStatus::kSolved;
  w.du = w.x.head<kNdu>();
  out.max_slack = w.x.tail<kNumSlack>().maxCoeff();
  roll_out(t_s, u_prev_c, w.du, out);
  w.prev_du = w.du;
  w.prev_t = t_s;
  w.has_prev = true;
  keep_working_set(t_s);
  return out;
}

void LandingMpc::keep_working_set(double t_s) {
  Workspace& w = *ws_;
  w.warm_count = 0;
  w.warm_t = t_s;
  if (external_solver_ != nullptr) return;
  for (const ActiveConstraint& c : w.solver.active_set()) {
    w.warm[static_cast<std::size_t>(w.warm_count++)] = c;
  }
}

std::span<const ActiveConstraint> LandingMpc::shifted_working_set(double t_s) {
  // Stage k of this solve starts at t_s + k dt: the kept set moves by the whole stages
  // that have passed since its solve. At the 10 Hz NAVIGATION rate that is one stage per
  // cycle; at the 50 Hz FOLLOW and LANDING rates it is none for four cycles in five. (A
  // shift of one stage per cycle at 50 Hz put every kept constraint 0.8 stage off, and the
  // solves after a phase change took hundreds of iterations.)
  Workspace& w = *ws_;
  const int shift = stages_passed(w.warm_t, t_s, 0);
  int n = 0;
  for (int i = 0; i < w.warm_count; ++i) {
    ActiveConstraint s = w.warm[static_cast<std::size_t>(i)];
    if (s.kind == ActiveConstraint::Kind::kRow) {
      s.index -= shift * kRowsPerStage;
      if (s.index < 0) continue;
    } else if (s.index < kNdu) {
      s.index -= shift * kNu;
      if (s.index < 0) continue;
    }
    w.warm_shifted[static_cast<std::size_t>(n++)] = s;
  }
  return std::span<const ActiveConstraint>(w.warm_shifted.data(), static_cast<std::size_t>(n));
}

void LandingMpc::fallback(double t_s, const Eigen::Vector4d& u_prev, MpcResult& out) {
  Workspace& w = *ws_;
  out.status = MpcStatus::kFallback;
  // The previous plan moved by the s whole stages that have passed since it (as the warm
  // start is): u'_k = u_(k+s), so du'_0 = du_1 + .. + du_s and du'_k = du_(k+s), zero past
  // its horizon (u_prev is the previous plan's u_0). Without one, hold u_prev.
  if (w.has_prev) {
    const int s = stages_passed(w.prev_t, t_s, kN);
    Eigen::Vector4d du0 = Eigen::Vector4d::Zero();
    for (int m = 1; m <= s && m < kN; ++m) du0 += w.prev_du.segment<kNu>(m * kNu);
    for (int k = 1; k < kN; ++k) {
      w.du.segment<kNu>(k * kNu) = k + s < kN
                                       ? Eigen::Vector4d(w.prev_du.segment<kNu>((k + s) * kNu))
                                       : Eigen::Vector4d::Zero();
    }
    w.du.head<kNu>() = du0;
  } else {
    w.du.setZero();
  }
  // Project onto the hard input constraints: slew bound, then rotor limits.
  Eigen::Vector4d u = u_prev;
  for (int k = 0; k < kN; ++k) {
    Eigen::Vector4d du =
        w.du.segment<kNu>(k * kNu).cwiseMax(-params_.du_max).cwiseMin(params_.du_max);
    const Eigen::Vector4d u_next = (u + du).cwiseMax(u_min_).cwiseMin(1.0);
    w.du.segment<kNu>(k * kNu) = u_next - u;
    u = u_next;
  }
  w.prev_du = w.du;
  w.prev_t = t_s;
  w.has_prev = true;
  out.max_slack = 0.0;
  roll_out(t_s, u_prev, w.du, out);
}

void LandingMpc::roll_out(double t_s, const Eigen::Vector4d& u_prev, const VectorDu& du,
                          MpcResult& out) {
  Workspace& w = *ws_;
  condensed_->predict(w.z0, du, w.predicted);
  if (!disturbance_w_.isZero()) w.predicted.noalias() += w.disturbance_response * w.disturbance_y;
  const Eigen::Matrix<double, kNx, kNu> Bc_scaled = lin_.Bc * discrete_.input_scale;
  Eigen::Vector4d u_dev = u_prev.array() - u_hover_;  // u_k - u_h
  for (int k = 0; k < kN; ++k) {
    const Eigen::Vector4d du_k = du.segment<kNu>(k * kNu);
    out.du[static_cast<std::size_t>(k)] = du_k;
    u_dev += du_k;
    const math::Vector12 xk = k == 0 ? math::Vector12(w.z0.head<kNx>())
                                     : math::Vector12(w.predicted.segment<kNx>((k - 1) * kNx));
    math::Vector12 xdot = lin_.Ac * xk + Bc_scaled * u_dev;
    xdot.segment<3>(idx::kVx) += w.disturbance_y;  // kinematic: the tracker's Hermite needs it
    TrajectorySample& s = out.trajectory.samples[static_cast<std::size_t>(k)];
    s.t = t_s + k * kStepS;
    s.p_w = w.p0 + w.R_w_y * xk.segment<3>(idx::kX);
    s.v_w = w.R_w_y * xk.segment<3>(idx::kVx);
    s.a_w = w.R_w_y * xdot.segment<3>(idx::kVx);
    s.euler = Eigen::Vector3d(xk(idx::kRoll), xk(idx::kPitch), xk(idx::kYaw) + w.psi0);
    s.euler_rate = xk.segment<3>(idx::kRollRate);
    s.heading = s.euler.z();
  }
  out.trajectory.size = kN;
  out.u_first = u_prev + du.head<kNu>();
}

}  // namespace deckland::mpc
