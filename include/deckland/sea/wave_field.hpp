#pragma once
/// @file
/// Gerstner (trochoidal) wave field of eq. 27-28 of the paper, parameterised as
/// in VRX (`osrf/vrx`, `vrx_gz/src/Wavefield.cc`), DESIGN.md §7.
///
///   x(x0, t)    = x0 - r(t) sum_i q_i (k_i/|k_i|) A_i sin(theta_i)      (eq. 27)
///   zeta(x0, t) =      r(t) sum_i A_i cos(theta_i)                       (eq. 28)
///   theta_i     = k_i . x0 - w_i t + phi_i
///
/// with deep-water dispersion w_i^2 = g |k_i| and r(t) the start-up ramp. World
/// frame W is ENU with z = 0 the undisturbed surface.
///
/// Component construction (n = i - N/2 with integer division, i = 0..N-1, so
/// n = -1, 0, 1 for N = 3):
/// - CWR ("constant wavelength-amplitude ratio"): A_i = A s^n, |k_i| = k_p / s^n
///   with k_p = w_p^2 / g, w_p = 2 pi / T.
/// - PMS (Pierson-Moskowitz spectrum sampling): w_i = w_p s^n and
///   A_i = gain sqrt(2 S_PM(w_i) dw_i), S_PM(w) = alpha g^2 / w^5 exp(-5/4 (w_p/w)^4),
///   alpha = 0.0081, dw_i the width of the frequency bin around w_i (VRX's three
///   spacings, generalised to N components).
/// - Direction of component i: the mean direction rotated by n * angle.
/// - Steepness (VRX): q_i = min(1, q / (A_i |k_i| N)), so sum_i q_i A_i |k_i| <= q and
///   the map x0 -> x is one-to-one for q < 1.
/// - Phases phi_i: uniform in [0, 2 pi) from std::mt19937_64(phase_seed) (VRX uses
///   one common phase; the paper's eq. 27-28 uses random per-component phases).

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <span>

namespace deckland::sea {

inline constexpr int kMaxWaveComponents = 8;

/// Newton iterations allowed when inverting eq. 27 for x0 (each costs N sin/cos pairs).
inline constexpr int kMaxNewtonIterations = 25;
/// Residual |x(x0, t) - p| below which the inversion counts as converged [m].
inline constexpr double kNewtonTolerance_m = 1e-10;

enum class SpectrumModel {
  kCwr,
  kPms
};  ///< VRX "constant wavelength-amplitude ratio" / Pierson-Moskowitz

/// Scenario-level description, as the paper's experiments give it.
struct WaveParams {
  SpectrumModel model = SpectrumModel::kCwr;
  /// Peak amplitude A (amplitude of the n = 0 component) [m]. Paper §5.4: 0.5 m.
  /// PMS: used to set the gain when gain == 0 (see below).
  double amplitude_m = 0.5;
  double period_s = 5.0;  ///< peak period T (paper §5.4: 5 s) [s]
  int components = 3;     ///< N_w, 3 in the paper §5.1 (PMS needs >= 2)
  /// CWR/PMS scale s (a_i = A s^n, k_i = k_p / s^n). 1.5, as in the VRX wave-field
  /// documentation for the WAM-V worlds (vrx-wiki wavefield_envelope; VRX's later in-code
  /// default is 1.1, the classic asv_wave_sim default 2.0). Chosen because it matches
  /// both height figures the paper gives: A = 0.5 m gives individual heights up to
  /// 2 sum A_i = 3.17 m (measured 2.7-3.1 m over 600 s, paper: 0.6-2.8 m, §5.3) and
  /// A = 0.8 m gives up to 5.07 m (paper: "waves reached 5 m", §5.5). At a fixed point
  /// the heights hardly depend on s in [1.1, 1.5]; 2.0 overshoots (5.6 m for 0.8 m).
  double scale = 1.5;
  double direction_rad = 0.0;  ///< mean direction of travel, from +x toward +y [rad]
  double angle_rad = 0.4;  ///< VRX spread angle between successive components [rad] (VRX default)
  double steepness = 0.0;  ///< VRX steepness q in [0, 1] (0: sinusoids; VRX WAM-V worlds use 0)
  /// PMS only: VRX gain on the sampled spectrum amplitudes. 0 means "derive": the
  /// gain is chosen so that the peak (n = 0) component has amplitude amplitude_m.
  double gain = 0.0;
  double gravity_mps2 = 9.81;  ///< [m/s^2]
  /// Start-up ramp: amplitudes scale by r(t) = smootherstep((t - ramp_start_s) / ramp_s)
  /// (C2, 0 for t <= ramp_start_s, 1 for t >= ramp_start_s + ramp_s). 0 disables the
  /// ramp (r = 1 at all t) [s].
  double ramp_s = 0.0;
  double ramp_start_s = 0.0;     ///< time at which the ramp begins [s]
  std::uint64_t phase_seed = 0;  ///< seed of the random per-component phases
};

/// One Gerstner component.
struct WaveComponent {
  double amplitude_m = 0.0;
  double omega_radps = 0.0;
  double wavenumber_radpm = 0.0;
  Eigen::Vector2d direction = Eigen::Vector2d::UnitX();  ///< unit vector of travel
  double steepness = 0.0;                                ///< q_i
  double phase_rad = 0.0;                                ///< phi_i
};

/// The surface at one horizontal point and time.
struct SurfaceSample {
  double elevation_m = 0.0;                             ///< zeta at (x, y) [m]
  Eigen::Vector3d normal_w = Eigen::Vector3d::UnitZ();  ///< unit upward normal in W
  /// Velocity of the surface point of the parametrisation, d/dt (x, zeta)(x0, t) at the
  /// solved x0 [m/s]. Vertical: the linear-theory orbital velocity; horizontal: q_i times
  /// it (the full Gerstner orbit only for q_i = 1, zero for q = 0).
  Eigen::Vector3d velocity_w = Eigen::Vector3d::Zero();
  int newton_iterations = 0;  ///< Newton updates taken (0 when q = 0: x0 = p exactly)
  /// False if the inversion hit kMaxNewtonIterations or a singular Jacobian (values are
  /// then those of the last iterate), or if the query was not finite (values are then
  /// the still-water surface: 0, +z, 0).
  bool converged = true;
};

/// Immutable wave field: construct once, query from many threads. Queries allocate nothing.
class WaveField {
 public:
  /// @throws std::invalid_argument for a non-finite value, non-positive period, negative
  ///         amplitude, components outside [1, kMaxWaveComponents] (PMS: [2, ...]),
  ///         scale <= 0 (PMS: <= 1), steepness outside [0, 1], negative gain or ramp,
  ///         or non-positive gravity.
  explicit WaveField(const WaveParams& params);

  /// A still sea (every query returns zeta = 0, normal +z, zero velocity).
  static WaveField calm();

  /// Elevation zeta at the horizontal point p_w = (x, y) at time t [m].
  double elevation(const Eigen::Vector2d& p_w, double t) const {
    return sample(p_w, t).elevation_m;
  }

  /// Elevation, normal and particle velocity at (x, y): solves x(x0, t) = p_w for
  /// x0 by Newton iteration (q_i in both the residual and the Jacobian), starting at
  /// x0 = p_w. The normal is T_x0 x T_y0 normalised, T the tangents of the parametric
  /// surface (x, zeta)(x0).
  SurfaceSample sample(const Eigen::Vector2d& p_w, double t) const;

  /// sample() at the n = out.size() points p0_w + k step_w, k = 0 .. n-1 (a pontoon's
  /// buoyancy points). Without steepness the phases advance by a fixed rotation along the
  /// line, so a point costs no sincos; the values agree with sample() to rounding (about
  /// n ulp). With steepness each point is solved by sample().
  void sample_line(const Eigen::Vector2d& p0_w, const Eigen::Vector2d& step_w, double t,
                   std::span<SurfaceSample> out) const;

  /// Displaced surface point (x, y, zeta) of the undisturbed point x0 (eq. 27-28).
  Eigen::Vector3d displaced_point(const Eigen::Vector2d& x0, double t) const;

  /// Ramp factor r(t) in [0, 1] applied to every amplitude.
  double ramp(double t) const;

  /// Standard deviation of the fully ramped elevation at a fixed point for q = 0:
  /// sqrt(sum A_i^2 / 2) [m]. 4 sigma is the spectral significant height H_m0.
  double elevation_std_m() const;

  const WaveParams& params() const { return params_; }
  int num_components() const { return num_components_; }
  const WaveComponent& component(int i) const { return components_[static_cast<std::size_t>(i)]; }

 private:
  WaveParams params_;
  int num_components_ = 0;
  std::array<WaveComponent, kMaxWaveComponents> components_{};
  bool any_steepness_ = false;
};

}  // namespace deckland::sea
