#include "deckland/sim/uav_flight_sim.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace deckland::sim {
namespace {

void require(bool ok, const std::string& what) {
  if (!ok) {
    throw std::invalid_argument("FlightSimParams: " + what);
  }
}

void check_material(const ContactMaterial& m, const std::string& name) {
  require(std::isfinite(m.stiffness_npm) && m.stiffness_npm > 0.0,
          name + ".stiffness_npm must be > 0");
  require(std::isfinite(m.damping_nspm) && m.damping_nspm >= 0.0,
          name + ".damping_nspm must be >= 0");
  require(std::isfinite(m.friction_coefficient) && m.friction_coefficient >= 0.0,
          name + ".friction_coefficient must be >= 0");
  require(std::isfinite(m.friction_velocity_mps) && m.friction_velocity_mps > 0.0,
          name + ".friction_velocity_mps must be > 0");
  require(std::isfinite(m.max_penetration_m) && m.max_penetration_m > 0.0,
          name + ".max_penetration_m must be > 0");
}

// Rotor sign rows (rotor order FR, RR, RL, FL), eq. 16 of the paper.
constexpr double kRoll[4] = {-1.0, -1.0, 1.0, 1.0};
constexpr double kPitch[4] = {-1.0, 1.0, 1.0, -1.0};
constexpr double kYaw[4] = {-1.0, 1.0, -1.0, 1.0};

// Deck first; water only when the deck does not hold the foot.
FootForce foot_force(const ContactParams& cp, const ContactSurfaces& surfaces,
                     const Eigen::Vector3d& p_f, const Eigen::Vector3d& v_f, SurfaceKind& kind,
                     SurfaceSample& sample) {
  sample = surfaces.deck(p_f);
  FootForce f = foot_contact_force(cp.deck, sample, p_f, v_f);
  if (f.in_contact) {
    kind = SurfaceKind::kDeck;
    return f;
  }
  sample = surfaces.water(p_f);
  f = foot_contact_force(cp.water, sample, p_f, v_f);
  kind = f.in_contact ? SurfaceKind::kWater : SurfaceKind::kNone;
  return f;
}

}  // namespace

UavFlightSim::UavFlightSim(const FlightSimParams& p, std::uint64_t seed)
    : params_(p), wind_(p.wind, seed), seed_(seed) {
  const uav::UavParams& u = p.uav;
  require(std::isfinite(p.dt_s) && p.dt_s > 0.0 && p.dt_s <= 0.01,
          "dt_s must be in (0, 0.01], got " + std::to_string(p.dt_s));
  require(std::isfinite(u.mass_kg) && u.mass_kg > 0.0, "uav.mass_kg must be > 0");
  require(u.inertia_kgm2.allFinite() && (u.inertia_kgm2.array() > 0.0).all(),
          "uav.inertia_kgm2 must be > 0");
  require(std::isfinite(u.k_thrust) && u.k_thrust > 0.0, "uav.k_thrust must be > 0");
  require(std::isfinite(u.c_moment_m) && u.c_moment_m >= 0.0, "uav.c_moment_m must be >= 0");
  require(std::isfinite(u.arm_length_m) && u.arm_length_m > 0.0, "uav.arm_length_m must be > 0");
  require(std::isfinite(u.motor_time_constant_s) && u.motor_time_constant_s > 0.0,
          "uav.motor_time_constant_s must be > 0");
  require(std::isfinite(u.omega_min_radps) && std::isfinite(u.omega_max_radps) &&
              u.omega_min_radps >= 0.0 && u.omega_max_radps > u.omega_min_radps,
          "need 0 <= uav.omega_min_radps < uav.omega_max_radps");
  require(std::isfinite(u.drag_quadratic) && u.drag_quadratic >= 0.0,
          "uav.drag_quadratic must be >= 0");
  require(std::isfinite(u.gravity_mps2) && u.gravity_mps2 >= 0.0, "uav.gravity_mps2 must be >= 0");
  require(std::isfinite(u.landing_gear_height_m) && u.landing_gear_height_m > 0.0 &&
              std::isfinite(u.foot_half_span_m) && u.foot_half_span_m > 0.0,
          "uav.landing_gear_height_m and uav.foot_half_span_m must be > 0");
  check_material(p.contact.deck, "contact.deck");
  check_material(p.contact.water, "contact.water");
  feet_c_ = foot_positions_c(u.landing_gear_height_m, u.foot_half_span_m);
  hover_omega_ = std::sqrt(u.mass_kg * u.gravity_mps2 / (4.0 * u.k_thrust));
  reset(UavBodyState{}, 0.0);
}

UavFlightSim::StateVector UavFlightSim::pack(const UavBodyState& s) {
  StateVector x;
  x << s.p_w, s.v_w, s.q_w_b.w(), s.q_w_b.x(), s.q_w_b.y(), s.q_w_b.z(), s.omega_b,
      s.rotor_omega_radps;
  return x;
}

UavBodyState UavFlightSim::unpack(const StateVector& x) {
  UavBodyState s;
  s.p_w = x.segment<3>(0);
  s.v_w = x.segment<3>(3);
  s.q_w_b = Eigen::Quaterniond(x[6], x[7], x[8], x[9]);
  s.omega_b = x.segment<3>(10);
  s.rotor_omega_radps = x.segment<4>(13);
  return s;
}

void UavFlightSim::reset(const UavBodyState& state, double t_s) {
  state_ = state;
  state_.q_w_b.normalize();
  t_s_ = t_s;
  target_radps_ = state.rotor_omega_radps;
  last_command_ = RotorCommand{state.rotor_omega_radps, true};
  contact_ = ContactReport{};
  specific_force_b_.setZero();
  wind_.reset(seed_);
}

UavBodyState UavFlightSim::hover_state(const Eigen::Vector3d& p_w, double yaw_rad) const {
  UavBodyState s;
  s.p_w = p_w;
  s.q_w_b = Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()));
  s.rotor_omega_radps.setConstant(hover_omega_);
  return s;
}

void UavFlightSim::derivative(const StateVector& x, const ContactSurfaces& surfaces,
                              Eval& out) const {
  const uav::UavParams& u = params_.uav;
  const Eigen::Vector3d v = x.segment<3>(3);
  const Eigen::Quaterniond q = Eigen::Quaterniond(x[6], x[7], x[8], x[9]).normalized();
  const Eigen::Matrix3d R = q.toRotationMatrix();
  const Eigen::Vector3d w = x.segment<3>(10);
  const Eigen::Vector4d rotor = x.segment<4>(13);

  // Rotors (eq. 7, 16).
  const double d = u.moment_arm_m();
  Eigen::Vector3d tau = Eigen::Vector3d::Zero();
  double thrust = 0.0;
  for (int i = 0; i < 4; ++i) {
    const double f = thrust_scale_[i] * u.k_thrust * rotor[i] * std::abs(rotor[i]);
    thrust += f;
    tau.x() += kRoll[i] * d * f;
    tau.y() += kPitch[i] * d * f;
    tau.z() += kYaw[i] * u.c_moment_m * f;
  }
  Eigen::Vector3d force_w = R.col(2) * thrust;
  // Quadratic air drag on the airspeed.
  const Eigen::Vector3d v_air = v - wind_w();
  force_w -= u.drag_quadratic * v_air.norm() * v_air;
  // Landing feet.
  Eigen::Vector3d contact_force_w = Eigen::Vector3d::Zero();
  Eigen::Vector3d contact_torque_b = Eigen::Vector3d::Zero();
  const Eigen::Vector3d p = x.segment<3>(0);
  int n_contact = 0;
  for (std::size_t i = 0; i < 4; ++i) {
    const Eigen::Vector3d& r_c = feet_c_[i];
    const Eigen::Vector3d p_f = p + R * r_c;
    const Eigen::Vector3d v_f = v + R * w.cross(r_c);
    SurfaceKind kind = SurfaceKind::kNone;
    SurfaceSample sample;
    const FootForce f = foot_force(params_.contact, surfaces, p_f, v_f, kind, sample);
    if (f.in_contact) {
      contact_force_w += f.force_w;
      contact_torque_b += r_c.cross(R.transpose() * f.force_w);
      ++n_contact;
    }
    if (out.report != nullptr) {
      FootContact& fc = out.report->feet[i];
      fc.surface = kind;
      fc.penetration_m = f.penetration_m;
      fc.normal_force_n = f.normal_force_n;
      fc.force_w = f.force_w;
    }
  }
  if (out.report != nullptr) {
    out.report->feet_in_contact = n_contact;
    out.report->force_w = contact_force_w;
    out.report->torque_b = contact_torque_b;
  }
  force_w += contact_force_w;
  tau += contact_torque_b;

  const Eigen::Vector3d J = u.inertia_kgm2;
  const Eigen::Vector3d Jw = J.cwiseProduct(w);
  const Eigen::Quaterniond qd = q * Eigen::Quaterniond(0.0, w.x(), w.y(), w.z());
  out.dx.segment<3>(0) = v;
  out.dx.segment<3>(3) = force_w / u.mass_kg - Eigen::Vector3d(0.0, 0.0, u.gravity_mps2);
  out.dx[6] = 0.5 * qd.w();
  out.dx[7] = 0.5 * qd.x();
  out.dx[8] = 0.5 * qd.y();
  out.dx[9] = 0.5 * qd.z();
  out.dx.segment<3>(10) = (tau - w.cross(Jw)).cwiseQuotient(J);
  out.dx.segment<4>(13) = (target_radps_ - rotor) / u.motor_time_constant_s;
  out.specific_force_b = R.transpose() * force_w / u.mass_kg;
}

FlightStepStatus UavFlightSim::step(const RotorCommand& command, const ContactSurfaces& surfaces) {
  FlightStepStatus status = FlightStepStatus::kOk;
  RotorCommand cmd = command;
  if (!cmd.omega_radps.allFinite()) {
    cmd = last_command_;
    status = FlightStepStatus::kInvalidCommand;
  }
  last_command_ = cmd;
  const uav::UavParams& u = params_.uav;
  if (cmd.armed) {
    target_radps_ = cmd.omega_radps.cwiseMax(u.omega_min_radps).cwiseMin(u.omega_max_radps);
  } else {
    target_radps_.setZero();
  }

  const double h = params_.dt_s;
  const UavBodyState before = state_;
  const StateVector x0 = pack(state_);
  Eval k1{StateVector::Zero(), Eigen::Vector3d::Zero(), nullptr};
  Eval k2 = k1, k3 = k1, k4 = k1;
  derivative(x0, surfaces, k1);
  derivative(x0 + 0.5 * h * k1.dx, surfaces, k2);
  derivative(x0 + 0.5 * h * k2.dx, surfaces, k3);
  derivative(x0 + h * k3.dx, surfaces, k4);
  StateVector x1 = x0 + (h / 6.0) * (k1.dx + 2.0 * k2.dx + 2.0 * k3.dx + k4.dx);
  x1.segment<4>(6).normalize();
  if (!x1.allFinite()) {
    return FlightStepStatus::kDiverged;
  }
  state_ = unpack(x1);
  t_s_ += h;
  wind_.step(h);

  // Contact state and specific force at the new state.
  std::array<FootContact, 4> previous = contact_.feet;
  Eval end{StateVector::Zero(), Eigen::Vector3d::Zero(), &contact_};
  derivative(x1, surfaces, end);
  specific_force_b_ = end.specific_force_b;
  const Eigen::Matrix3d R = state_.R_w_b();
  for (std::size_t i = 0; i < 4; ++i) {
    FootContact& fc = contact_.feet[i];
    fc.first_contact_time_s = previous[i].first_contact_time_s;
    fc.first_contact_surface = previous[i].first_contact_surface;
    if (fc.surface != SurfaceKind::kNone && fc.first_contact_time_s < 0.0) {
      fc.first_contact_time_s = t_s_;
      fc.first_contact_surface = fc.surface;
      if (contact_.first_contact_time_s < 0.0) {
        contact_.first_contact_time_s = t_s_;
        contact_.first_contact_foot = static_cast<int>(i);
        contact_.first_contact_surface = fc.surface;
        contact_.state_at_first_contact = before;
        const Eigen::Vector3d p_f = state_.p_w + R * feet_c_[i];
        contact_.surface_at_first_contact =
            fc.surface == SurfaceKind::kDeck ? surfaces.deck(p_f) : surfaces.water(p_f);
      }
    }
  }
  return status;
}

std::array<Eigen::Vector3d, 4> UavFlightSim::foot_positions_w() const {
  const Eigen::Matrix3d R = state_.R_w_b();
  std::array<Eigen::Vector3d, 4> p;
  for (std::size_t i = 0; i < 4; ++i) {
    p[i] = state_.p_w + R * feet_c_[i];
  }
  return p;
}

double UavFlightSim::mechanical_energy_j(const ContactSurfaces& surfaces) const {
  const uav::UavParams& u = params_.uav;
  double e = 0.5 * u.mass_kg * state_.v_w.squaredNorm() +
             0.5 * state_.omega_b.dot(u.inertia_kgm2.cwiseProduct(state_.omega_b)) +
             u.mass_kg * u.gravity_mps2 * state_.p_w.z();
  const Eigen::Matrix3d R = state_.R_w_b();
  for (std::size_t i = 0; i < 4; ++i) {
    const Eigen::Vector3d p_f = state_.p_w + R * feet_c_[i];
    const Eigen::Vector3d v_f = state_.v_w + R * state_.omega_b.cross(feet_c_[i]);
    SurfaceKind kind = SurfaceKind::kNone;
    SurfaceSample sample;
    const FootForce f = foot_force(params_.contact, surfaces, p_f, v_f, kind, sample);
    if (f.in_contact) {
      const double k = kind == SurfaceKind::kDeck ? params_.contact.deck.stiffness_npm
                                                  : params_.contact.water.stiffness_npm;
      e += 0.5 * k * f.penetration_m * f.penetration_m;
    }
  }
  return e;
}

}  // namespace deckland::sim
