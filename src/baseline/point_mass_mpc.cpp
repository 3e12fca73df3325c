#include "deckland/baseline/point_mass_mpc.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "deckland/math/rotation.hpp"

namespace deckland::baseline {
namespace {

constexpr int N = kPmHorizon;
constexpr double kDt = kPmStepS;

/// ZYX Euler angles of a multirotor flying acceleration a with heading psi (differential
/// flatness, Mellinger & Kumar, ICRA 2011): the thrust axis b3 is along a + g e3 and b1 lies in
/// the vertical plane of the heading, so that the ZYX yaw is psi (the construction of our
/// SE(3) controller, control/se3_controller.cpp).
Eigen::Vector3d flat_euler(const Eigen::Vector3d& a, double psi) {
  const Eigen::Vector3d f = a + Eigen::Vector3d(0.0, 0.0, kGravity);
  const double thrust = f.norm();
  if (thrust < 1e-6 || f.z() < 1e-6) return Eigen::Vector3d(0.0, 0.0, math::wrap_angle(psi));
  const Eigen::Vector3d b3 = f / thrust;
  const Eigen::Vector3d yc(-std::sin(psi), std::cos(psi), 0.0);
  const Eigen::Vector3d b1 = yc.cross(b3).normalized();
  Eigen::Matrix3d R;
  R.col(0) = b1;
  R.col(1) = b3.cross(b1);
  R.col(2) = b3;
  return math::euler_from_rotation(R);
}

/// Attitude and its Euler-angle rates along the plan: the rates are the derivative of the
/// flat map along a(t) = a + j t, psi(t) = psi + psi' t (central difference, O(eps^2)).
void flat_attitude(const Eigen::Vector3d& a, const Eigen::Vector3d& j, double psi, double psi_rate,
                   Eigen::Vector3d& euler, Eigen::Vector3d& euler_rate) {
  constexpr double eps = 1e-4;
  euler = flat_euler(a, psi);
  const Eigen::Vector3d ep = flat_euler(a + eps * j, psi + eps * psi_rate);
  const Eigen::Vector3d em = flat_euler(a - eps * j, psi - eps * psi_rate);
  for (int i = 0; i < 3; ++i) euler_rate(i) = math::wrap_angle(ep(i) - em(i)) / (2.0 * eps);
}

}  // namespace

PointMassReference::PointMassReference() {
  for (auto& v : p_w) v.setZero();
  for (auto& v : v_w) v.setZero();
  for (auto& v : a_w) v.setZero();
  heading.fill(0.0);
  heading_rate.fill(0.0);
  touchdown_z.fill(0.0);
  tilt_sq.fill(0.0);
  vz_floor.fill(kNoVzFloor);
}

bool PointMassState::finite() const {
  return p_w.allFinite() && v_w.allFinite() && a_w.allFinite() && std::isfinite(heading) &&
         std::isfinite(heading_rate);
}

void PointMassMpcParams::validate() const {
  auto fail = [](const std::string& name, double v, const char* expected) {
    throw std::invalid_argument("PointMassMpcParams." + name + ": expected " + expected + ", got " +
                                std::to_string(v));
  };
  auto positive = [&](double v, const std::string& name) {
    if (!(v > 0.0) || !std::isfinite(v)) fail(name, v, "a positive number");
  };
  auto non_negative = [&](double v, const std::string& name) {
    if (!(v >= 0.0) || !std::isfinite(v)) fail(name, v, "a finite number >= 0");
  };
  for (const auto& [w, name] : {std::pair{horizontal, std::string("horizontal")},
                                std::pair{vertical, std::string("vertical")}}) {
    positive(w.position, name + ".position");
    non_negative(w.velocity, name + ".velocity");
    non_negative(w.acceleration, name + ".acceleration");
    positive(w.jerk_increment, name + ".jerk_increment");
  }
  non_negative(heading_weight, "heading_weight");
  non_negative(heading_rate_weight, "heading_rate_weight");
  positive(heading_accel_increment_weight, "heading_accel_increment_weight");
  positive(max_speed_xy_mps, "max_speed_xy_mps");
  positive(max_climb_mps, "max_climb_mps");
  positive(max_descent_mps, "max_descent_mps");
  positive(max_accel_xy_mps2, "max_accel_xy_mps2");
  positive(max_accel_up_mps2, "max_accel_up_mps2");
  positive(max_accel_down_mps2, "max_accel_down_mps2");
  if (max_accel_down_mps2 >= kGravity) fail("max_accel_down_mps2", max_accel_down_mps2, "< g");
  positive(max_jerk_xy_mps3, "max_jerk_xy_mps3");
  positive(max_jerk_z_mps3, "max_jerk_z_mps3");
  positive(max_heading_rate_radps, "max_heading_rate_radps");
  positive(max_heading_accel_radps2, "max_heading_accel_radps2");
  non_negative(alpha_landing, "alpha_landing");
  non_negative(sigmoid_center_m, "sigmoid_center_m");
  positive(sigmoid_steepness_per_m, "sigmoid_steepness_per_m");
  if (sqp_iterations < 1 || sqp_iterations > 20) {
    fail("sqp_iterations", sqp_iterations, "an integer in 1..20");
  }
  positive(slack_linear, "slack_linear");
  positive(slack_quadratic, "slack_quadratic");
  qp.validate();
}

void PointMassMpc::axis_model(double dt, Eigen::Matrix3d& A, Eigen::Vector3d& B) {
  A << 1.0, dt, 0.5 * dt * dt, 0.0, 1.0, dt, 0.0, 0.0, 1.0;
  B << dt * dt * dt / 6.0, 0.5 * dt * dt, dt;
}

void PointMassMpc::heading_model(double dt, Eigen::Matrix2d& A, Eigen::Vector2d& B) {
  A << 1.0, dt, 0.0, 1.0;
  B << 0.5 * dt * dt, dt;
}

double PointMassMpc::sigmoid(double z_tilde) const {
  const double e = params_.sigmoid_steepness_per_m * (z_tilde - params_.sigmoid_center_m);
  if (e > 700.0) return 0.0;
  return 1.0 / (1.0 + std::exp(e));
}

PointMassMpc::PointMassMpc(const PointMassMpcParams& params) : params_(params) {
  params_.validate();
  axis_model(kDt, A_, B_);
  heading_model(kDt, Ah_, Bh_);
  build_axis(params_.horizontal, horizontal_);
  build_axis(params_.vertical, vertical_);
  build_heading();
  build_rows();
  for (auto& s : axis_solver_) s.set_settings(params_.qp);
  heading_solver_.set_settings(params_.qp);
  for (auto& x : axis_x_) x.setZero();
  reset();
}

void PointMassMpc::reset() {
  have_plan_ = false;
  t_plan_s_ = 0.0;
  for (auto& s : axis_solver_) s.clear_warm_start();
  heading_solver_.clear_warm_start();
  out_ = PointMassResult{};
}

void PointMassMpc::build_axis(const AxisWeights& w, AxisCondensed& c) const {
  c.Phi.setZero();
  c.Gam.setZero();
  Eigen::Matrix3d Ak = A_;
  std::array<Eigen::Vector3d, N> AkB{};  // A^k B
  Eigen::Matrix3d P = Eigen::Matrix3d::Identity();
  for (int k = 0; k < N; ++k) {
    AkB[static_cast<std::size_t>(k)] = P * B_;
    P = A_ * P;
  }
  for (int k = 0; k < N; ++k) {
    c.Phi.block<3, 3>(3 * k, 0) = Ak;
    Ak = A_ * Ak;
    for (int j = 0; j <= k; ++j) c.Gam.block<3, 1>(3 * k, j) = AkB[static_cast<std::size_t>(k - j)];
  }
  Eigen::Matrix<double, 3 * N, 1> q;
  for (int k = 0; k < N; ++k) q.segment<3>(3 * k) << w.position, w.velocity, w.acceleration;
  c.GamTQ2 = 2.0 * c.Gam.transpose() * q.asDiagonal();
  MatN DtD = MatN::Zero();
  for (int i = 0; i < N; ++i) {
    DtD(i, i) = i < N - 1 ? 2.0 : 1.0;
    if (i + 1 < N) {
      DtD(i, i + 1) = -1.0;
      DtD(i + 1, i) = -1.0;
    }
  }
  c.H_base = c.GamTQ2 * c.Gam + 2.0 * w.jerk_increment * DtD;
}

void PointMassMpc::build_heading() {
  PhiH_.setZero();
  GamH_.setZero();
  Eigen::Matrix2d Ak = Ah_;
  std::array<Eigen::Vector2d, N> AkB{};
  Eigen::Matrix2d P = Eigen::Matrix2d::Identity();
  for (int k = 0; k < N; ++k) {
    AkB[static_cast<std::size_t>(k)] = P * Bh_;
    P = Ah_ * P;
  }
  for (int k = 0; k < N; ++k) {
    PhiH_.block<2, 2>(2 * k, 0) = Ak;
    Ak = Ah_ * Ak;
    for (int j = 0; j <= k; ++j) GamH_.block<2, 1>(2 * k, j) = AkB[static_cast<std::size_t>(k - j)];
  }
  Eigen::Matrix<double, 2 * N, 1> q;
  for (int k = 0; k < N; ++k)
    q.segment<2>(2 * k) << params_.heading_weight, params_.heading_rate_weight;
  GamHTQ2_ = 2.0 * GamH_.transpose() * q.asDiagonal();
  MatN DtD = MatN::Zero();
  for (int i = 0; i < N; ++i) {
    DtD(i, i) = i < N - 1 ? 2.0 : 1.0;
    if (i + 1 < N) {
      DtD(i, i + 1) = -1.0;
      DtD(i + 1, i) = -1.0;
    }
  }
  HH_base_ = GamHTQ2_ * GamH_ + 2.0 * params_.heading_accel_increment_weight * DtD;
}

void PointMassMpc::build_rows() {
  // Axis rows (constant parts): v lo, v hi, a lo, a hi, each scaled by its bound.
  for (int a = 0; a < 3; ++a) {
    const AxisCondensed& c = a < 2 ? horizontal_ : vertical_;
    const double v_lo = a < 2 ? params_.max_speed_xy_mps : params_.max_descent_mps;
    const double v_hi = a < 2 ? params_.max_speed_xy_mps : params_.max_climb_mps;
    const double a_lo = a < 2 ? params_.max_accel_xy_mps2 : params_.max_accel_down_mps2;
    const double a_hi = a < 2 ? params_.max_accel_xy_mps2 : params_.max_accel_up_mps2;
    const double j_max = a < 2 ? params_.max_jerk_xy_mps3 : params_.max_jerk_z_mps3;
    AxisQp& qp = axis_qp_[static_cast<std::size_t>(a)];
    qp.H.setZero();
    qp.g.setZero();
    qp.A.setZero();
    for (int k = 0; k < N; ++k) {
      qp.A.block<1, N>(k, 0) = c.Gam.block<1, N>(3 * k + 1, 0) / v_lo;
      qp.A(k, N) = 1.0;
      qp.A.block<1, N>(N + k, 0) = c.Gam.block<1, N>(3 * k + 1, 0) / v_hi;
      qp.A(N + k, N) = -1.0;
      qp.A.block<1, N>(2 * N + k, 0) = c.Gam.block<1, N>(3 * k + 2, 0) / a_lo;
      qp.A(2 * N + k, N + 1) = 1.0;
      qp.A.block<1, N>(3 * N + k, 0) = c.Gam.block<1, N>(3 * k + 2, 0) / a_hi;
      qp.A(3 * N + k, N + 1) = -1.0;
    }
    qp.lower.setConstant(-mpc::kQpInf);
    qp.upper.setConstant(mpc::kQpInf);
    qp.x_lower.head<N>().setConstant(-j_max);
    qp.x_upper.head<N>().setConstant(j_max);
    qp.x_lower.tail<2>().setZero();
    qp.x_upper.tail<2>().setConstant(mpc::kQpInf);
  }
  HeadingQp& qp = heading_qp_;
  qp.H.setZero();
  qp.g.setZero();
  qp.A.setZero();
  const double r = params_.max_heading_rate_radps;
  for (int k = 0; k < N; ++k) {
    qp.A.block<1, N>(k, 0) = GamH_.block<1, N>(2 * k + 1, 0) / r;
    qp.A(k, N) = 1.0;
    qp.A.block<1, N>(N + k, 0) = GamH_.block<1, N>(2 * k + 1, 0) / r;
    qp.A(N + k, N) = -1.0;
  }
  qp.lower.setConstant(-mpc::kQpInf);
  qp.upper.setConstant(mpc::kQpInf);
  qp.x_lower.head<N>().setConstant(-params_.max_heading_accel_radps2);
  qp.x_upper.head<N>().setConstant(params_.max_heading_accel_radps2);
  qp.x_lower(N) = 0.0;
  qp.x_upper(N) = mpc::kQpInf;
}

bool PointMassMpc::solve_axis(int a, const Eigen::Vector3d& x0, double u_prev, bool landing) {
  const AxisCondensed& c = a < 2 ? horizontal_ : vertical_;
  const AxisWeights& w = a < 2 ? params_.horizontal : params_.vertical;
  const double v_lo = a < 2 ? params_.max_speed_xy_mps : params_.max_descent_mps;
  const double v_hi = a < 2 ? params_.max_speed_xy_mps : params_.max_climb_mps;
  const double a_lo = a < 2 ? params_.max_accel_xy_mps2 : params_.max_accel_down_mps2;
  const double a_hi = a < 2 ? params_.max_accel_xy_mps2 : params_.max_accel_up_mps2;
  AxisQp& qp = axis_qp_[static_cast<std::size_t>(a)];
  const Eigen::Matrix<double, 3 * N, 1> free = c.Phi * x0;
  const Eigen::Matrix<double, 3 * N, 1> e = free - ref_axis_[static_cast<std::size_t>(a)];
  qp.H.topLeftCorner<N, N>() = c.H_base;
  qp.g.head<N>().noalias() = c.GamTQ2 * e;
  qp.g(0) -= 2.0 * w.jerk_increment * u_prev;
  if (landing) {
    // Gauss-Newton model of J_L: w_k (z_k - zbar_k)^2 + grad_k (z_k - zbar_k), identical to
    // the target form of the header (w_k (z_k - t_k)^2 + const) but without the division.
    for (int k = 0; k < N; ++k) {
      const auto gp = c.Gam.block<1, N>(3 * k, 0);
      const double wk = lin_w_(k);
      if (wk > 0.0) qp.H.topLeftCorner<N, N>().noalias() += 2.0 * wk * gp.transpose() * gp;
      const double gk = 2.0 * wk * (free(3 * k) - zbar_(k)) + lin_grad_(k);
      qp.g.head<N>().noalias() += gk * gp.transpose();
    }
  }
  qp.H(N, N) = params_.slack_quadratic;
  qp.H(N + 1, N + 1) = params_.slack_quadratic;
  qp.g(N) = params_.slack_linear;
  qp.g(N + 1) = params_.slack_linear;
  for (int k = 0; k < N; ++k) {
    const double v_free = free(3 * k + 1);
    const double a_free = free(3 * k + 2);
    const double v_min = a == 2 ? std::max(-v_lo, vz_floor_(k)) : -v_lo;
    qp.lower(k) = (v_min - v_free) / v_lo;
    qp.upper(N + k) = (v_hi - v_free) / v_hi;
    qp.lower(2 * N + k) = (-a_lo - a_free) / a_lo;
    qp.upper(3 * N + k) = (a_hi - a_free) / a_hi;
  }
  AxisSolver& solver = axis_solver_[static_cast<std::size_t>(a)];
  const mpc::QpInfo info = solver.solve(qp, axis_x_[static_cast<std::size_t>(a)]);
  out_.qp_status[static_cast<std::size_t>(a)] = info.status;
  out_.iterations += info.iterations;
  if (info.status != mpc::QpStatus::kSolved) return false;
  solver.set_warm_start(solver.active_set());
  return true;
}

bool PointMassMpc::solve_heading(double psi0, double rate0, double u_prev) {
  HeadingQp& qp = heading_qp_;
  const Eigen::Matrix<double, 2 * N, 1> free = PhiH_ * Eigen::Vector2d(psi0, rate0);
  const Eigen::Matrix<double, 2 * N, 1> e = free - ref_heading_;
  qp.H.topLeftCorner<N, N>() = HH_base_;
  qp.g.head<N>().noalias() = GamHTQ2_ * e;
  qp.g(0) -= 2.0 * params_.heading_accel_increment_weight * u_prev;
  qp.H(N, N) = params_.slack_quadratic;
  qp.g(N) = params_.slack_linear;
  const double r = params_.max_heading_rate_radps;
  for (int k = 0; k < N; ++k) {
    qp.lower(k) = (-r - free(2 * k + 1)) / r;
    qp.upper(N + k) = (r - free(2 * k + 1)) / r;
  }
  const mpc::QpInfo info = heading_solver_.solve(qp, heading_x_);
  out_.qp_status[3] = info.status;
  out_.iterations += info.iterations;
  if (info.status != mpc::QpStatus::kSolved) return false;
  heading_solver_.set_warm_start(heading_solver_.active_set());
  return true;
}

double PointMassMpc::linearise_landing(const PointMassReference& ref) {
  const double kappa = params_.sigmoid_steepness_per_m;
  double cost = 0.0;
  for (int k = 0; k < N; ++k) {
    const auto i = static_cast<std::size_t>(k);
    const double c = params_.alpha_landing * std::max(ref.tilt_sq[i], 0.0);
    const double f = std::min(sigmoid(zbar_(k) - ref.touchdown_z[i]), 1.0 - 1e-12);
    cost += c * f;
    // rho = sqrt(c f), rho' = -sqrt(c) kappa (1 - f) sqrt(f) / 2: w = rho'^2, grad = 2 rho rho'.
    lin_w_(k) = 0.25 * c * kappa * kappa * f * (1.0 - f) * (1.0 - f);
    lin_grad_(k) = -c * kappa * f * (1.0 - f);
  }
  return cost;
}

bool PointMassMpc::plan_state_at(double t_s, PointMassState& x, Eigen::Vector4d& input) const {
  if (!have_plan_ || !std::isfinite(t_s)) return false;
  const double s = std::clamp((t_s - t_plan_s_) / kDt, 0.0, static_cast<double>(N));
  const int i = std::min(static_cast<int>(std::floor(s)), N - 1);
  const double tau = (s - i) * kDt;
  const PointMassState& xi = plan_states_[static_cast<std::size_t>(i)];
  const Eigen::Vector4d& u = plan_input_[static_cast<std::size_t>(i)];
  Eigen::Matrix3d A;
  Eigen::Vector3d B;
  axis_model(tau, A, B);
  Eigen::Matrix2d Ah;
  Eigen::Vector2d Bh;
  heading_model(tau, Ah, Bh);
  for (int a = 0; a < 3; ++a) {
    const Eigen::Vector3d xa = A * Eigen::Vector3d(xi.p_w(a), xi.v_w(a), xi.a_w(a)) + B * u(a);
    x.p_w(a) = xa(0);
    x.v_w(a) = xa(1);
    x.a_w(a) = xa(2);
  }
  const Eigen::Vector2d xh = Ah * Eigen::Vector2d(xi.heading, xi.heading_rate) + Bh * u(3);
  x.heading = xh(0);
  x.heading_rate = xh(1);
  input = u;
  return true;
}

void PointMassMpc::fallback_axis(int a, double t_s) {
  // The previous plan's inputs over the new horizon (zero beyond its end), within the bounds.
  const double lim = a == 3  ? params_.max_heading_accel_radps2
                     : a < 2 ? params_.max_jerk_xy_mps3
                             : params_.max_jerk_z_mps3;
  for (int k = 0; k < N; ++k) {
    double u = 0.0;
    if (have_plan_) {
      const double s = (t_s + k * kDt - t_plan_s_) / kDt;
      const int i = static_cast<int>(std::floor(s + 1e-9));
      if (i >= 0 && i < N) u = plan_input_[static_cast<std::size_t>(i)](a);
    }
    u = std::clamp(u, -lim, lim);
    if (a == 3) {
      heading_x_(k) = u;
    } else {
      axis_x_[static_cast<std::size_t>(a)](k) = u;
    }
  }
}

void PointMassMpc::roll_out(double t_s, const PointMassState& x0) {
  out_.states[0] = x0;
  for (int k = 0; k < N; ++k) {
    Eigen::Vector4d u;
    u << axis_x_[0](k), axis_x_[1](k), axis_x_[2](k), heading_x_(k);
    out_.input[static_cast<std::size_t>(k)] = u;
    const PointMassState& xk = out_.states[static_cast<std::size_t>(k)];
    PointMassState& xn = out_.states[static_cast<std::size_t>(k + 1)];
    for (int a = 0; a < 3; ++a) {
      const Eigen::Vector3d s = A_ * Eigen::Vector3d(xk.p_w(a), xk.v_w(a), xk.a_w(a)) + B_ * u(a);
      xn.p_w(a) = s(0);
      xn.v_w(a) = s(1);
      xn.a_w(a) = s(2);
    }
    const Eigen::Vector2d h = Ah_ * Eigen::Vector2d(xk.heading, xk.heading_rate) + Bh_ * u(3);
    xn.heading = h(0);
    xn.heading_rate = h(1);
  }
  make_trajectory(t_s);
}

void PointMassMpc::make_trajectory(double t_s) {
  mpc::Trajectory& tr = out_.trajectory;
  for (int k = 0; k < N; ++k) {
    const PointMassState& x = out_.states[static_cast<std::size_t>(k)];
    const Eigen::Vector4d& u = out_.input[static_cast<std::size_t>(k)];
    mpc::TrajectorySample& s = tr.samples[static_cast<std::size_t>(k)];
    s.t = t_s + k * kDt;
    s.p_w = x.p_w;
    s.v_w = x.v_w;
    s.a_w = x.a_w;
    s.heading = math::wrap_angle(x.heading);
    flat_attitude(x.a_w, u.head<3>(), x.heading, x.heading_rate, s.euler, s.euler_rate);
  }
  tr.size = N;
}

const PointMassResult& PointMassMpc::solve(double t_s, const PointMassState& x0,
                                           const PointMassReference& ref) {
  out_.iterations = 0;
  out_.max_slack = 0.0;
  out_.landing_cost = 0.0;
  out_.qp_status.fill(mpc::QpStatus::kSolved);
  out_.landing_weight.fill(0.0);
  out_.landing_sigmoid.fill(0.0);
  bool finite_ref = true;
  for (int k = 0; k < N; ++k) {
    const auto i = static_cast<std::size_t>(k);
    finite_ref = finite_ref && ref.p_w[i].allFinite() && ref.v_w[i].allFinite() &&
                 ref.a_w[i].allFinite() && std::isfinite(ref.heading[i]) &&
                 std::isfinite(ref.heading_rate[i]);
    if (ref.landing_cost) {
      finite_ref = finite_ref && std::isfinite(ref.touchdown_z[i]) && std::isfinite(ref.tilt_sq[i]);
    }
  }
  if (!std::isfinite(t_s) || !x0.finite() || !finite_ref) {
    out_.status = PointMassStatus::kInvalidInput;
    out_.trajectory.size = 0;
    return out_;
  }
  // Input applied now (from the previous plan) and the GN linearisation point.
  Eigen::Vector4d u_prev = Eigen::Vector4d::Zero();
  PointMassState xp;
  if (have_plan_ && t_s - t_plan_s_ < N * kDt) plan_state_at(t_s, xp, u_prev);
  for (int k = 0; k < N; ++k) {
    PointMassState xk;
    Eigen::Vector4d uk;
    zbar_(k) = have_plan_ && plan_state_at(t_s + (k + 1) * kDt, xk, uk) ? xk.p_w.z() : x0.p_w.z();
  }
  // Stacked references; the heading reference is unwrapped next to the current heading.
  for (int a = 0; a < 3; ++a) {
    auto& r = ref_axis_[static_cast<std::size_t>(a)];
    for (int k = 0; k < N; ++k) {
      const auto i = static_cast<std::size_t>(k);
      r.segment<3>(3 * k) << ref.p_w[i](a), ref.v_w[i](a), ref.a_w[i](a);
    }
  }
  for (int k = 0; k < N; ++k) {
    const auto i = static_cast<std::size_t>(k);
    vz_floor_(k) = std::isfinite(ref.vz_floor[i]) ? ref.vz_floor[i] : kNoVzFloor;
    ref_heading_(2 * k) = x0.heading + math::wrap_angle(ref.heading[i] - x0.heading);
    ref_heading_(2 * k + 1) = ref.heading_rate[i];
  }

  bool ok = true;
  for (int a = 0; a < 2; ++a) {
    if (!solve_axis(a, Eigen::Vector3d(x0.p_w(a), x0.v_w(a), x0.a_w(a)), u_prev(a), false)) {
      fallback_axis(a, t_s);
      ok = false;
    }
  }
  const Eigen::Vector3d xz(x0.p_w.z(), x0.v_w.z(), x0.a_w.z());
  const int iters = ref.landing_cost ? params_.sqp_iterations : 1;
  for (int it = 0; it < iters; ++it) {
    if (ref.landing_cost) linearise_landing(ref);
    if (!solve_axis(2, xz, u_prev(2), ref.landing_cost)) {
      fallback_axis(2, t_s);
      ok = false;
      break;
    }
    if (it + 1 < iters) {
      // Next linearisation point: the heights of this solution.
      const Eigen::Matrix<double, 3 * N, 1> xs =
          vertical_.Phi * xz + vertical_.Gam * axis_x_[2].head<N>();
      for (int k = 0; k < N; ++k) zbar_(k) = xs(3 * k);
    }
  }
  if (!solve_heading(x0.heading, x0.heading_rate, u_prev(3))) {
    fallback_axis(3, t_s);
    ok = false;
  }
  for (int a = 0; a < 3; ++a) {
    if (out_.qp_status[static_cast<std::size_t>(a)] == mpc::QpStatus::kSolved) {
      out_.max_slack =
          std::max(out_.max_slack, axis_x_[static_cast<std::size_t>(a)].tail<2>().maxCoeff());
    }
  }
  if (out_.qp_status[3] == mpc::QpStatus::kSolved) {
    out_.max_slack = std::max(out_.max_slack, heading_x_(N));
  }
  roll_out(t_s, x0);
  if (ref.landing_cost) {
    for (int k = 0; k < N; ++k) {
      const auto i = static_cast<std::size_t>(k);
      const double f = sigmoid(out_.states[i + 1].p_w.z() - ref.touchdown_z[i]);
      out_.landing_sigmoid[i] = f;
      out_.landing_weight[i] = lin_w_(k);
      out_.landing_cost += params_.alpha_landing * std::max(ref.tilt_sq[i], 0.0) * f;
    }
  }
  out_.status = ok ? PointMassStatus::kSolved : PointMassStatus::kFallback;
  // Keep this plan for the next cycle.
  have_plan_ = true;
  t_plan_s_ = t_s;
  plan_input_ = out_.input;
  plan_states_ = out_.states;
  return out_;
}

}  // namespace deckland::baseline
