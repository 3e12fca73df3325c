#include "deckland/sea/wave_field.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

namespace deckland::sea {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

/// Pierson-Moskowitz Phillips constant (Pierson & Moskowitz 1964; VRX Wavefield.cc).
constexpr double kPmAlpha = 0.0081;

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("WaveParams: " + what);
}

void validate(const WaveParams& p) {
  require(std::isfinite(p.amplitude_m) && p.amplitude_m >= 0.0,
          "amplitude_m must be finite and >= 0, got " + std::to_string(p.amplitude_m));
  require(std::isfinite(p.period_s) && p.period_s > 0.0,
          "period_s must be finite and > 0, got " + std::to_string(p.period_s));
  const int min_components = p.model == SpectrumModel::kPms ? 2 : 1;
  require(p.components >= min_components && p.components <= kMaxWaveComponents,
          "components must be in [" + std::to_string(min_components) + ", " +
              std::to_string(kMaxWaveComponents) + "], got " + std::to_string(p.components));
  require(std::isfinite(p.scale) && p.scale > 0.0,
          "scale must be finite and > 0, got " + std::to_string(p.scale));
  require(p.model != SpectrumModel::kPms || p.scale > 1.0,
          "PMS needs scale > 1 (frequency bins of zero width otherwise), got " +
              std::to_string(p.scale));
  require(std::isfinite(p.direction_rad), "direction_rad must be finite");
  require(std::isfinite(p.angle_rad), "angle_rad must be finite");
  require(std::isfinite(p.steepness) && p.steepness >= 0.0 && p.steepness <= 1.0,
          "steepness must be in [0, 1], got " + std::to_string(p.steepness));
  require(std::isfinite(p.gain) && p.gain >= 0.0,
          "gain must be finite and >= 0, got " + std::to_string(p.gain));
  require(std::isfinite(p.gravity_mps2) && p.gravity_mps2 > 0.0,
          "gravity_mps2 must be finite and > 0, got " + std::to_string(p.gravity_mps2));
  require(std::isfinite(p.ramp_s) && p.ramp_s >= 0.0,
          "ramp_s must be finite and >= 0, got " + std::to_string(p.ramp_s));
  require(std::isfinite(p.ramp_start_s),
          "ramp_start_s must be finite, got " + std::to_string(p.ramp_start_s));
}

double pierson_moskowitz(double omega, double omega_p, double g) {
  const double r = omega_p / omega;
  return kPmAlpha * g * g / std::pow(omega, 5.0) * std::exp(-1.25 * r * r * r * r);
}

/// Uniform phase in [0, 2 pi) from the top 53 bits of one draw (portable, unlike
/// std::uniform_real_distribution whose algorithm is implementation-defined).
double draw_phase(std::mt19937_64& rng) {
  const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
  return kTwoPi * u;
}

/// Sums of one evaluation of eq. 27-28 at x0 (without the ramp factor).
struct Terms {
  Eigen::Vector2d disp = Eigen::Vector2d::Zero();       ///< sum q a d sin
  Eigen::Matrix2d disp_grad = Eigen::Matrix2d::Zero();  ///< d(disp)/dx0 = sum q a k cos d d^T
  double zeta = 0.0;                                    ///< sum a cos
  Eigen::Vector2d zeta_grad = Eigen::Vector2d::Zero();  ///< d(zeta)/dx0 = -sum a k sin d
  Eigen::Vector2d disp_rate = Eigen::Vector2d::Zero();  ///< d(disp)/dt = -sum q a w cos d
  double zeta_rate = 0.0;                               ///< d(zeta)/dt = sum a w sin
};

}  // namespace

WaveField::WaveField(const WaveParams& params) : params_(params) {
  validate(params_);
  const WaveParams& p = params_;
  const int N = p.components;
  num_components_ = N;
  const double g = p.gravity_mps2;
  const double omega_p = kTwoPi / p.period_s;
  const double k_p = omega_p * omega_p / g;
  const Eigen::Vector2d mean_dir(std::cos(p.direction_rad), std::sin(p.direction_rad));

  // PMS frequencies and bin widths (VRX: w_p (1 - 1/s), w_p (s - 1/s) / 2, w_p (s - 1)
  // for N = 3, i.e. the distance to the neighbour at the ends and half the span of
  // the two neighbours inside).
  std::array<double, kMaxWaveComponents> omega{};
  for (int i = 0; i < N; ++i)
    omega[static_cast<std::size_t>(i)] = omega_p * std::pow(p.scale, i - N / 2);
  double pms_gain = p.gain;
  if (p.model == SpectrumModel::kPms && pms_gain == 0.0) {
    // Unit-gain amplitude of the n = 0 component (i = N/2), which sits at w_p.
    const auto c = static_cast<std::size_t>(N / 2);
    const double dw = c + 1 < static_cast<std::size_t>(N) ? 0.5 * (omega[c + 1] - omega[c - 1])
                                                          : omega[c] - omega[c - 1];
    pms_gain = p.amplitude_m / std::sqrt(2.0 * pierson_moskowitz(omega[c], omega_p, g) * dw);
  }

  std::mt19937_64 rng(p.phase_seed);
  for (int i = 0; i < N; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const int n = i - N / 2;
    WaveComponent& c = components_[ui];
    if (p.model == SpectrumModel::kCwr) {
      const double s_n = std::pow(p.scale, n);
      c.amplitude_m = p.amplitude_m * s_n;
      c.wavenumber_radpm = k_p / s_n;
      c.omega_radps = std::sqrt(g * c.wavenumber_radpm);
    } else {
      double dw = 0.0;
      if (i == 0) {
        dw = omega[1] - omega[0];
      } else if (i == N - 1) {
        dw = omega[ui] - omega[ui - 1];
      } else {
        dw = 0.5 * (omega[ui + 1] - omega[ui - 1]);
      }
      c.omega_radps = omega[ui];
      c.wavenumber_radpm = c.omega_radps * c.omega_radps / g;
      c.amplitude_m = pms_gain * std::sqrt(2.0 * pierson_moskowitz(c.omega_radps, omega_p, g) * dw);
    }
    const double ca = std::cos(n * p.angle_rad), sa = std::sin(n * p.angle_rad);
    c.direction = Eigen::Vector2d(ca * mean_dir.x() - sa * mean_dir.y(),
                                  sa * mean_dir.x() + ca * mean_dir.y());
    c.steepness = c.amplitude_m > 0.0
                      ? std::min(1.0, p.steepness / (c.amplitude_m * c.wavenumber_radpm * N))
                      : 0.0;
    c.phase_rad = draw_phase(rng);
    any_steepness_ = any_steepness_ || c.steepness > 0.0;
  }
}

WaveField WaveField::calm() {
  WaveParams p;
  p.amplitude_m = 0.0;
  p.components = 1;
  return WaveField(p);
}

double WaveField::ramp(double t) const {
  if (params_.ramp_s <= 0.0) return 1.0;
  const double tr = t - params_.ramp_start_s;
  if (!(tr > 0.0)) return 0.0;
  const double u = tr / params_.ramp_s;
  if (u >= 1.0) return 1.0;
  return u * u * u * (10.0 + u * (-15.0 + 6.0 * u));
}

double WaveField::elevation_std_m() const {
  double var = 0.0;
  for (int i = 0; i < num_components_; ++i) {
    const double a = components_[static_cast<std::size_t>(i)].amplitude_m;
    var += 0.5 * a * a;
  }
  return std::sqrt(var);
}

namespace {

/// d r / d t of the smootherstep ramp.
double ramp_rate(double t, double ramp_s) {
  if (ramp_s <= 0.0 || !(t > 0.0) || t >= ramp_s) return 0.0;
  const double u = t / ramp_s;
  const double w = u * (1.0 - u);
  return 30.0 * w * w / ramp_s;
}

/// Adds component c's terms at phase theta, given sin(theta) and cos(theta).
void accumulate(const WaveComponent& c, double s, double co, Terms& out) {
  const double a = c.amplitude_m, k = c.wavenumber_radpm, w = c.omega_radps, q = c.steepness;
  out.disp += (q * a * s) * c.direction;
  out.disp_grad += (q * a * k * co) * (c.direction * c.direction.transpose());
  out.zeta += a * co;
  out.zeta_grad -= (a * k * s) * c.direction;
  out.disp_rate -= (q * a * w * co) * c.direction;
  out.zeta_rate += a * w * s;
}

/// Phase of component c at the undisturbed point x0 and time t (eq. 27-28).
double phase(const WaveComponent& c, const Eigen::Vector2d& x0, double t) {
  return c.wavenumber_radpm * c.direction.dot(x0) - c.omega_radps * t + c.phase_rad;
}

template <typename Components>
void evaluate(const Components& comps, int n, const Eigen::Vector2d& x0, double t, Terms& out) {
  out = Terms{};
  for (int i = 0; i < n; ++i) {
    const WaveComponent& c = comps[static_cast<std::size_t>(i)];
    const double theta = phase(c, x0, t);
    accumulate(c, std::sin(theta), std::cos(theta), out);
  }
}

/// The sample of the surface from the terms at the solved x0, J = d x / d x0, ramp r and
/// its rate r_dot.
SurfaceSample surface_of(const Terms& terms, const Eigen::Matrix2d& J, double r, double r_dot,
                         SurfaceSample out) {
  out.elevation_m = r * terms.zeta;
  // Tangents of the parametric surface P(x0) = (x(x0), zeta(x0)):
  //   T_x0 = (J(0,0), J(1,0), r dzeta/dx0), T_y0 = (J(0,1), J(1,1), r dzeta/dy0).
  const Eigen::Vector3d tx(J(0, 0), J(1, 0), r * terms.zeta_grad.x());
  const Eigen::Vector3d ty(J(0, 1), J(1, 1), r * terms.zeta_grad.y());
  const Eigen::Vector3d n = tx.cross(ty);
  const double n_norm = n.norm();
  out.normal_w =
      n.z() > 0.0 && n_norm > 0.0 ? Eigen::Vector3d(n / n_norm) : Eigen::Vector3d::UnitZ();
  // d/dt at fixed x0, including the ramp: x = x0 - r disp, zeta = r zeta.
  const Eigen::Vector2d v_h = -(r * terms.disp_rate + r_dot * terms.disp);
  out.velocity_w = Eigen::Vector3d(v_h.x(), v_h.y(), r * terms.zeta_rate + r_dot * terms.zeta);
  return out;
}

}  // namespace

Eigen::Vector3d WaveField::displaced_point(const Eigen::Vector2d& x0, double t) const {
  Terms terms;
  evaluate(components_, num_components_, x0, t, terms);
  const double r = ramp(t);
  const Eigen::Vector2d x = x0 - r * terms.disp;
  return {x.x(), x.y(), r * terms.zeta};
}

SurfaceSample WaveField::sample(const Eigen::Vector2d& p_w, double t) const {
  SurfaceSample out;
  if (!p_w.allFinite() || !std::isfinite(t)) {
    out.converged = false;
    return out;
  }
  const double r = ramp(t);
  const double r_dot = ramp_rate(t - params_.ramp_start_s, params_.ramp_s);
  if (r == 0.0 && r_dot == 0.0) return out;  // before the ramp starts: still water

  Eigen::Vector2d x0 = p_w;
  Terms terms;
  Eigen::Matrix2d J;  // d x / d x0 = I - r * disp_grad (eq. 27)
  while (true) {
    evaluate(components_, num_components_, x0, t, terms);
    J = Eigen::Matrix2d::Identity() - r * terms.disp_grad;
    if (!any_steepness_) break;  // x = x0 exactly
    const Eigen::Vector2d F = x0 - r * terms.disp - p_w;
    if (F.norm() <= kNewtonTolerance_m) break;
    const double det = J(0, 0) * J(1, 1) - J(0, 1) * J(1, 0);
    if (out.newton_iterations >= kMaxNewtonIterations || !(det > 1e-12)) {
      out.converged = false;
      break;
    }
    // x0 <- x0 - J^-1 F with the 2x2 adjugate (J is symmetric).
    const Eigen::Vector2d step(J(1, 1) * F.x() - J(0, 1) * F.y(),
                               -J(1, 0) * F.x() + J(0, 0) * F.y());
    x0 -= step / det;
    ++out.newton_iterations;
  }

  return surface_of(terms, J, r, r_dot, out);
}

void WaveField::sample_line(const Eigen::Vector2d& p0_w, const Eigen::Vector2d& step_w, double t,
                            std::span<SurfaceSample> out) const {
  const double r = ramp(t);
  const double r_dot = ramp_rate(t - params_.ramp_start_s, params_.ramp_s);
  if (any_steepness_ || !p0_w.allFinite() || !step_w.allFinite() || !std::isfinite(t) ||
      (r == 0.0 && r_dot == 0.0)) {
    for (std::size_t k = 0; k < out.size(); ++k) {
      out[k] = sample(p0_w + static_cast<double>(k) * step_w, t);
    }
    return;
  }
  // Without steepness x0 = p, so component i's phase is theta_i + k dtheta_i along the
  // line: (cos, sin) advance by a rotation of dtheta_i, one multiply per point instead of a
  // sincos (the rounding grows by about one ulp per point).
  const int n_c = num_components_;
  std::array<double, kMaxWaveComponents> co{}, si{}, dco{}, dsi{};
  for (int i = 0; i < n_c; ++i) {
    const auto u = static_cast<std::size_t>(i);
    const WaveComponent& c = components_[u];
    const double theta = phase(c, p0_w, t);
    const double dtheta = c.wavenumber_radpm * c.direction.dot(step_w);
    co[u] = std::cos(theta);
    si[u] = std::sin(theta);
    dco[u] = std::cos(dtheta);
    dsi[u] = std::sin(dtheta);
  }
  const Eigen::Matrix2d J = Eigen::Matrix2d::Identity();
  for (SurfaceSample& o : out) {
    Terms terms;
    for (int i = 0; i < n_c; ++i) {
      const auto u = static_cast<std::size_t>(i);
      accumulate(components_[u], si[u], co[u], terms);
      const double c_next = co[u] * dco[u] - si[u] * dsi[u];
      si[u] = si[u] * dco[u] + co[u] * dsi[u];
      co[u] = c_next;
    }
    o = surface_of(terms, J, r, r_dot, SurfaceSample{});
  }
}

}  // namespace deckland::sea
