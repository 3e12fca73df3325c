#include "deckland/usv/usv.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "deckland/math/rotation.hpp"
#include "deckland/usv/hydrostatics.hpp"

namespace deckland::usv {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

double clamp_command(double cmd, const ThrusterParams& t, bool* invalid) {
  if (std::isnan(cmd)) {
    *invalid = true;
    return 0.0;
  }
  return std::clamp(cmd, -t.max_reverse_n, t.max_forward_n);
}

Eigen::Quaterniond quat_from(const Eigen::Vector4d& c) {
  Eigen::Quaterniond q(c(3), c(0), c(1), c(2));  // (w, x, y, z)
  const double n = q.norm();
  if (n > 0.0) {
    q.coeffs() /= n;
  }
  return q;
}

}  // namespace

Eigen::Vector2d WaterCurrent::at(double t) const {
  return velocity_w + oscillation_w * std::sin(kTwoPi * t / period_s);
}

Eigen::Vector2d WaterCurrent::rate(double t) const {
  return oscillation_w * (kTwoPi / period_s) * std::cos(kTwoPi * t / period_s);
}

double DeckPlane::height_at(const Eigen::Vector2d& p_xy) const {
  if (!(std::abs(normal_w.z()) > 1e-12)) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  // n . (p - p0) = 0  ->  z = z0 - (nx dx + ny dy) / nz
  const Eigen::Vector2d d = p_xy - p_w_pad.head<2>();
  return p_w_pad.z() - (normal_w.x() * d.x() + normal_w.y() * d.y()) / normal_w.z();
}

Usv::Usv(const UsvParams& params, const sea::WaveField& waves, const WaterCurrent& current)
    : params_(params), waves_(&waves), current_(current) {
  params_.validate();
  if (!current_.velocity_w.allFinite() || !current_.oscillation_w.allFinite() ||
      !(current_.period_s > 0.0) || !std::isfinite(current_.period_s)) {
    throw std::invalid_argument(
        "Usv: the water current must be finite with a positive, finite period");
  }
  mass_diag_ << params_.mass_kg, params_.mass_kg, params_.mass_kg, params_.inertia_kgm2;
  mass_diag_ += params_.hydro.added_mass;
  const PontoonParams& pon = params_.pontoon;
  const int n = pon.points_per_pontoon;
  segment_length_m_ = pon.length_m / n;
  num_points_ = kNumPontoons * n;
  for (int side = 0; side < kNumPontoons; ++side) {
    const double y = side == 0 ? pon.y_m : -pon.y_m;
    for (int i = 0; i < n; ++i) {
      const double x = pon.x_center_m - 0.5 * pon.length_m + (i + 0.5) * segment_length_m_;
      points_b_[static_cast<std::size_t>(side * n + i)] = Eigen::Vector3d(x, y, pon.z_m);
    }
  }
  reset(rest_state(params_, Eigen::Vector2d::Zero(), 0.0), 0.0);
}

UsvState Usv::rest_state(const UsvParams& params, const Eigen::Vector2d& p_xy_w, double yaw_rad) {
  const StillWaterEquilibrium eq = still_water_equilibrium(params);
  UsvState s;
  s.p_w = Eigen::Vector3d(p_xy_w.x(), p_xy_w.y(), eq.z_cog_w_m);
  s.q_w_b = Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()));
  return s;
}

void Usv::reset(const UsvState& state, double t_s) {
  if (!state.p_w.allFinite() || !state.q_w_b.coeffs().allFinite() || !state.v_b.allFinite() ||
      !state.omega_b.allFinite() || !state.thrust_n.allFinite() || !std::isfinite(t_s) ||
      !(state.q_w_b.norm() > 0.0)) {
    throw std::invalid_argument("Usv::reset: the state and the time must be finite");
  }
  state_ = state;
  state_.q_w_b.normalize();
  t0_s_ = t_s;
  t_s_ = t_s;
  step_count_ = 0;
  for (WaveLevel& level : levels_) {
    level.valid = false;
  }
}

Usv::StateVector Usv::pack(const UsvState& s) {
  StateVector x;
  x.segment<3>(0) = s.p_w;
  x.segment<4>(3) = s.q_w_b.coeffs();  // (x, y, z, w)
  x.segment<3>(7) = s.v_b;
  x.segment<3>(10) = s.omega_b;
  x.segment<2>(13) = s.thrust_n;
  return x;
}

UsvState Usv::unpack(const StateVector& x) {
  UsvState s;
  s.p_w = x.segment<3>(0);
  s.q_w_b = quat_from(x.segment<4>(3));
  s.v_b = x.segment<3>(7);
  s.omega_b = x.segment<3>(10);
  s.thrust_n = x.segment<2>(13);
  return s;
}

void Usv::sample_level(const StateVector& x, double dt_ahead, double t, WaveLevel& level) const {
  const Eigen::Quaterniond q = quat_from(x.segment<4>(3));
  const Eigen::Matrix3d R = q.toRotationMatrix();
  const Eigen::Vector3d p = x.segment<3>(0);
  const Eigen::Vector3d v_w = R * x.segment<3>(7);
  const Eigen::Vector3d omega_w = R * x.segment<3>(10);
  level.t_s = t;
  level.converged = true;
  level.mean_velocity_w.setZero();
  // A pontoon's points are equally spaced along x_B, so where they are sampled (each moved
  // ahead by its own velocity over dt_ahead) is affine in the point's index: one line each.
  const int n = params_.pontoon.points_per_pontoon;
  const Eigen::Vector3d d_w = R * Eigen::Vector3d(segment_length_m_, 0.0, 0.0);
  const Eigen::Vector2d step = (d_w + omega_w.cross(d_w) * dt_ahead).head<2>();
  for (int side = 0; side < kNumPontoons; ++side) {
    const auto k0 = static_cast<std::size_t>(side * n);
    const Eigen::Vector3d r_w = R * points_b_[k0];
    const Eigen::Vector3d point_v_w = v_w + omega_w.cross(r_w);
    const Eigen::Vector2d xy0 = (p + r_w + point_v_w * dt_ahead).head<2>();
    waves_->sample_line(xy0, step, t,
                        std::span(level.surface.data() + k0, static_cast<std::size_t>(n)));
    for (int i = 0; i < n; ++i) {
      level.p_xy[k0 + static_cast<std::size_t>(i)] = xy0 + static_cast<double>(i) * step;
    }
  }
  for (int i = 0; i < num_points_; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const sea::SurfaceSample& s = level.surface[k];
    const double nz = s.normal_w.z() > 1e-6 ? s.normal_w.z() : 1e-6;
    level.gradient[k] = Eigen::Vector2d(-s.normal_w.x() / nz, -s.normal_w.y() / nz);
    level.mean_velocity_w += s.velocity_w;
    level.converged = level.converged && s.converged;
  }
  level.mean_velocity_w /= num_points_;
  level.valid = true;
}

void Usv::evaluate(const StateVector& x, double t, const WaveLevel& level,
                   const Eigen::Vector2d& cmd, StateVector* xdot, UsvWrench* wrench,
                   Vector6* nu_dot_out) const {
  const Eigen::Quaterniond q = quat_from(x.segment<4>(3));
  const Eigen::Matrix3d R = q.toRotationMatrix();
  const Eigen::Vector3d p = x.segment<3>(0);
  const Eigen::Vector3d v = x.segment<3>(7);
  const Eigen::Vector3d w = x.segment<3>(10);
  const Eigen::Vector2d thrust = x.segment<2>(13);
  const UsvParams& P = params_;
  const double m = P.mass_kg;
  const double g = P.gravity_mps2;
  const double r = P.pontoon.radius_m;
  const double strip = P.water_density_kgpm3 * g * segment_length_m_;

  // Buoyancy at the sample points.
  Eigen::Vector3d f_w = Eigen::Vector3d::Zero();  // force in W
  Eigen::Vector3d m_w = Eigen::Vector3d::Zero();  // moment about the CoG in W
  double volume = 0.0;
  for (int i = 0; i < num_points_; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Eigen::Vector3d r_w = R * points_b_[k];
    const Eigen::Vector3d pt = p + r_w;
    const double zeta =
        level.surface[k].elevation_m + level.gradient[k].dot(pt.head<2>() - level.p_xy[k]);
    const double area = segment_area(r, zeta - pt.z() + r);
    if (area <= 0.0) {
      continue;
    }
    volume += area * segment_length_m_;
    const Eigen::Vector3d dir = P.buoyancy_direction == BuoyancyDirection::kSurfaceNormal
                                    ? level.surface[k].normal_w
                                    : Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d f = strip * area * dir;
    f_w += f;
    m_w += r_w.cross(f);
  }
  const Eigen::Matrix3d Rt = R.transpose();
  Vector6 tau_b;
  tau_b << Rt * f_w, Rt * m_w;

  Vector6 tau_g = Vector6::Zero();
  tau_g.head<3>() = Rt * Eigen::Vector3d(0.0, 0.0, -m * g);

  // Thrusters: force along +x_B.
  Vector6 tau_t = Vector6::Zero();
  for (int j = 0; j < kNumThrusters; ++j) {
    const Eigen::Vector3d f(thrust(j), 0.0, 0.0);
    tau_t.head<3>() += f;
    tau_t.tail<3>() += P.thrusters[static_cast<std::size_t>(j)].position_b.cross(f);
  }

  // Velocities relative to the current, and to current + waves (for the damping).
  const Eigen::Vector2d vc_xy = current_.at(t);
  const Eigen::Vector3d vc_w(vc_xy.x(), vc_xy.y(), 0.0);
  const Eigen::Vector3d vc_b = Rt * vc_w;
  const Eigen::Vector3d v_r = v - vc_b;
  const Eigen::Vector3d v_rw =
      P.damp_relative_to_waves ? Eigen::Vector3d(v - Rt * (vc_w + level.mean_velocity_w)) : v_r;
  Vector6 nu_rw;
  nu_rw << v_rw, w;
  const HydroParams& H = P.hydro;
  const Vector6 tau_d =
      -(H.linear_damping.array() + H.quadratic_damping.array() * nu_rw.array().abs()) *
      nu_rw.array();

  // Coriolis-centripetal terms (rigid body on nu, added mass on nu_r) and the added-mass
  // term of the current's rate in B: M_A d/dt [R^T v_c; 0] = M_A [R^T vc_dot - w x vc_b; 0].
  const Eigen::Vector3d a1 = H.added_mass.head<3>().asDiagonal() * v_r;
  const Eigen::Vector3d a2 = H.added_mass.tail<3>().asDiagonal() * w;
  const Eigen::Vector3d iw = P.inertia_kgm2.asDiagonal() * w;
  const Eigen::Vector2d vc_rate = current_.rate(t);
  const Eigen::Vector3d vc_rate_b = Rt * Eigen::Vector3d(vc_rate.x(), vc_rate.y(), 0.0);
  Vector6 tau_c;
  tau_c.head<3>() = -(m * w.cross(v) + w.cross(a1)) +
                    H.added_mass.head<3>().cwiseProduct(vc_rate_b - w.cross(vc_b));
  tau_c.tail<3>() = -(w.cross(iw) + v_r.cross(a1) + w.cross(a2));

  const Vector6 nu_dot = (tau_b + tau_g + tau_t + tau_d + tau_c).cwiseQuotient(mass_diag_);

  if (xdot != nullptr) {
    xdot->segment<3>(0) = R * v;
    // q_dot = 1/2 q (x) [0, w], on the raw (unnormalised) coefficients of x.
    const Eigen::Quaterniond q_raw(x(6), x(3), x(4), x(5));
    const Eigen::Quaterniond dq = q_raw * Eigen::Quaterniond(0.0, w.x(), w.y(), w.z());
    xdot->segment<4>(3) = 0.5 * dq.coeffs();
    xdot->segment<6>(7) = nu_dot;
    for (int j = 0; j < kNumThrusters; ++j) {
      const ThrusterParams& tp = P.thrusters[static_cast<std::size_t>(j)];
      (*xdot)(13 + j) = (cmd(j) - thrust(j)) / tp.time_constant_s;
    }
  }
  if (wrench != nullptr) {
    wrench->buoyancy = tau_b;
    wrench->gravity = tau_g;
    wrench->damping = tau_d;
    wrench->thrust = tau_t;
    wrench->coriolis = tau_c;
    wrench->submerged_volume_m3 = volume;
  }
  if (nu_dot_out != nullptr) {
    *nu_dot_out = nu_dot;
  }
}

StepStatus Usv::step(const ThrustCommand& command) {
  bool invalid = false;
  const Eigen::Vector2d cmd(clamp_command(command.left_n, params_.thrusters[0], &invalid),
                            clamp_command(command.right_n, params_.thrusters[1], &invalid));
  const double h = params_.dt_s;
  const double t = t_s_;
  const double t_next = t0_s_ + static_cast<double>(step_count_ + 1) * h;
  const StateVector x0 = pack(state_);

  // The previous step's t + h samples are this step's t samples.
  if (levels_[level_index_[2]].valid && levels_[level_index_[2]].t_s == t) {
    std::swap(level_index_[0], level_index_[2]);
  } else {
    sample_level(x0, 0.0, t, levels_[level_index_[0]]);
  }
  const WaveLevel& l0 = levels_[level_index_[0]];
  WaveLevel& l1 = levels_[level_index_[1]];
  WaveLevel& l2 = levels_[level_index_[2]];
  sample_level(x0, 0.5 * h, t + 0.5 * h, l1);
  sample_level(x0, t_next - t, t_next, l2);

  StateVector k1;
  StateVector k2;
  StateVector k3;
  StateVector k4;
  evaluate(x0, t, l0, cmd, &k1, nullptr, nullptr);
  evaluate(x0 + 0.5 * h * k1, t + 0.5 * h, l1, cmd, &k2, nullptr, nullptr);
  evaluate(x0 + 0.5 * h * k2, t + 0.5 * h, l1, cmd, &k3, nullptr, nullptr);
  evaluate(x0 + h * k3, t_next, l2, cmd, &k4, nullptr, nullptr);
  const StateVector x1 = x0 + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  if (!x1.allFinite() || !(x1.segment<4>(3).norm() > 0.0)) {
    for (WaveLevel& level : levels_) {
      level.valid = false;
    }
    return StepStatus::kDiverged;
  }
  state_ = unpack(x1);
  ++step_count_;
  t_s_ = t_next;
  if (invalid) {
    return StepStatus::kInvalidCommand;
  }
  const bool converged = l0.converged && l1.converged && l2.converged;
  return converged ? StepStatus::kOk : StepStatus::kWaveNotConverged;
}

UsvWrench Usv::wrench() const {
  WaveLevel level;
  const StateVector x = pack(state_);
  sample_level(x, 0.0, t_s_, level);
  UsvWrench out;
  evaluate(x, t_s_, level, state_.thrust_n, nullptr, &out, nullptr);
  return out;
}

ImuSample Usv::imu(const Eigen::Vector3d& r_b) const {
  WaveLevel level;
  const StateVector x = pack(state_);
  sample_level(x, 0.0, t_s_, level);
  Vector6 nu_dot;
  evaluate(x, t_s_, level, state_.thrust_n, nullptr, nullptr, &nu_dot);
  const Eigen::Vector3d& v = state_.v_b;
  const Eigen::Vector3d& w = state_.omega_b;
  const Eigen::Vector3d w_dot = nu_dot.tail<3>();
  // Inertial acceleration of the point r_b, in B.
  const Eigen::Vector3d a_cog = nu_dot.head<3>() + w.cross(v);
  const Eigen::Vector3d a_pt = a_cog + w_dot.cross(r_b) + w.cross(w.cross(r_b));
  const Eigen::Vector3d g_b =
      state_.q_w_b.conjugate() * Eigen::Vector3d(0.0, 0.0, -params_.gravity_mps2);
  ImuSample s;
  s.specific_force_b = a_pt - g_b;
  s.omega_b = w;
  s.angular_accel_b = w_dot;
  return s;
}

PadState Usv::pad_state() const {
  const Eigen::Matrix3d R = state_.R_w_b();
  const Eigen::Vector3d& r_pad = params_.pad.position_b;
  PadState s;
  s.p_w_pad = state_.p_w + R * r_pad;
  s.R_w_pad = R;
  s.v_w_pad = R * (state_.v_b + state_.omega_b.cross(r_pad));
  s.omega_b = state_.omega_b;
  s.omega_w = R * state_.omega_b;
  s.euler_state.p_w = s.p_w_pad;
  s.euler_state.euler = math::euler_from_rotation(R);
  s.euler_state.v_w = s.v_w_pad;
  s.euler_state.euler_rate = math::euler_rate_from_body_rate(s.euler_state.euler, state_.omega_b);
  return s;
}

DeckPlane Usv::deck_plane() const {
  const Eigen::Matrix3d R = state_.R_w_b();
  DeckPlane d;
  d.p_w_pad = state_.p_w + R * params_.pad.position_b;
  d.normal_w = R.col(2);
  const double hl = 0.5 * params_.pad.length_m;
  const double hw = 0.5 * params_.pad.width_m;
  const std::array<Eigen::Vector2d, 4> c{Eigen::Vector2d(hl, hw), Eigen::Vector2d(-hl, hw),
                                         Eigen::Vector2d(-hl, -hw), Eigen::Vector2d(hl, -hw)};
  for (std::size_t i = 0; i < 4; ++i) {
    d.corners_w[i] = d.p_w_pad + R * Eigen::Vector3d(c[i].x(), c[i].y(), 0.0);
  }
  return d;
}

double Usv::still_water_energy() const {
  Vector6 nu;
  nu << state_.v_b, state_.omega_b;
  const double kinetic = 0.5 * nu.dot(mass_diag_.cwiseProduct(nu));
  const double g = params_.gravity_mps2;
  double potential = params_.mass_kg * g * state_.p_w.z();
  const Eigen::Matrix3d R = state_.R_w_b();
  const double r = params_.pontoon.radius_m;
  const double strip = params_.water_density_kgpm3 * g * segment_length_m_;
  for (int i = 0; i < num_points_; ++i) {
    const double z = state_.p_w.z() + (R * points_b_[static_cast<std::size_t>(i)]).z();
    potential += strip * segment_area_integral(r, -z + r);
  }
  return kinetic + potential;
}

}  // namespace deckland::usv
