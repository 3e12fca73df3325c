#pragma once
/// @file
/// The USV motion model that the UAV runs onboard (paper §3, eq. 1-3), as a linear
/// state-space model in the world frame W, and its zero-order-hold discretisation.
///
/// Paper, eq. 1-3 (vessel-parallel frame):
///   eta_dot   = nu
///   nu_dot    = -M^-1 (D nu + G eta) + C_wave x_wave
///   x_wave_dot = A_wave x_wave
///
/// Here each degree of freedom is decoupled (diagonal M, D, G, as Fossen's linear
/// seakeeping model for a symmetric catamaran at small angles) and written per DOF j:
///   eta_j_ddot = -omega_n,j^2 (eta_j - eta0_j) - d_j eta_j_dot + sum_k xi_jk + w_j
///   xi_jk_ddot = -omega_k^2 xi_jk - 2 zeta_w omega_k xi_jk_dot + w_jk        (eq. 3)
/// with omega_n,j^2 = G_jj / M_jj and d_j = D_jj / M_jj. xi_jk is the k-th wave-oscillator
/// "force" per unit inertia, so C_wave = 1 (its gain is absorbed in the state). eta0_j is
/// the equilibrium (draft, trim, list), a slow random walk; surge and sway have no
/// restoring force (omega_n = 0, no eta0 state): they are the slowly varying motion of a
/// drifting or sailing boat, a velocity random walk plus wave oscillators.
/// Yaw is a yaw-rate random walk (waves barely excite it).
///
/// Frames and angles (DESIGN.md §2): positions and velocities of the CoG in W (ENU);
/// attitude as ZYX Euler [roll, pitch, yaw] with Euler-angle RATES as states, so the
/// predictor hands the MPC exactly what it needs. The "vessel-parallel" horizontal
/// coordinates of the paper are replaced by world ones: the wave field's direction is
/// fixed in W, and a rotating frame would make the model nonlinear in yaw.
///
/// Extra states beside eq. 1-3: the GNSS bias (a first-order Gauss-Markov process,
/// DESIGN.md §8: the vertical error drifts by metres), the gyro bias (random walk) and
/// the AHRS heading bias (Gauss-Markov: a GPS-aided AHRS heading wanders ~1 deg over a
/// minute; as white noise at 50 Hz it would be trusted far beyond its worth).

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <numbers>

namespace deckland::estimation {

inline constexpr int kMaxOscillators = 3;  ///< wave oscillators per DOF (VRX uses 3 components)
inline constexpr int kOscStates = 2 * kMaxOscillators;

/// The DOFs that waves excite, in state order.
enum class WaveDof : int { kSurge = 0, kSway = 1, kHeave = 2, kRoll = 3, kPitch = 4 };
inline constexpr int kNumWaveDofs = 5;

// ---- State layout --------------------------------------------------------------------
// Horizontal DOF blocks (x, y in W):   [p, v, xi_1, xi_1_dot, ..., xi_3, xi_3_dot, a]     9
// Restoring DOF blocks (z, roll, pitch): [eta, eta_dot, eta0, xi_1, xi_1_dot, ...]        9
// Rest block: [yaw, yaw_rate, b_gnss_x, b_gnss_y, b_gnss_z, b_gyro_x, b_gyro_y, b_gyro_z,
//              b_heading]                                                                 9
inline constexpr int kHorizontalBlock = 3 + kOscStates;
inline constexpr int kRestoringBlock = 3 + kOscStates;
inline constexpr int kRestBlock = 9;
inline constexpr int kNs = 2 * kHorizontalBlock + 3 * kRestoringBlock + kRestBlock;  ///< 54

using StateVector = Eigen::Matrix<double, kNs, 1>;
using StateMatrix = Eigen::Matrix<double, kNs, kNs>;

/// Indices into a StateVector.
namespace sidx {
inline constexpr int kX = 0, kVx = 1, kOscX = 2, kAx = kX + kHorizontalBlock - 1;
inline constexpr int kY = kHorizontalBlock, kVy = kY + 1, kOscY = kY + 2,
                     kAy = kY + kHorizontalBlock - 1;
inline constexpr int kZ = 2 * kHorizontalBlock, kVz = kZ + 1, kZ0 = kZ + 2, kOscZ = kZ + 3;
inline constexpr int kRoll = kZ + kRestoringBlock, kRollRate = kRoll + 1, kRoll0 = kRoll + 2,
                     kOscRoll = kRoll + 3;
inline constexpr int kPitch = kRoll + kRestoringBlock, kPitchRate = kPitch + 1,
                     kPitch0 = kPitch + 2, kOscPitch = kPitch + 3;
inline constexpr int kRest = kPitch + kRestoringBlock;
inline constexpr int kYaw = kRest, kYawRate = kRest + 1;
inline constexpr int kGnssBias = kRest + 2;     ///< 3 states, W frame
inline constexpr int kGyroBias = kRest + 5;     ///< 3 states, B frame
inline constexpr int kHeadingBias = kRest + 8;  ///< AHRS heading error about W's z [rad]
static_assert(kHeadingBias + 1 == kNs);
}  // namespace sidx

/// First state (eta) of a wave DOF's block, its block size and its first oscillator state.
constexpr int dof_offset(WaveDof d) {
  constexpr std::array<int, kNumWaveDofs> off{sidx::kX, sidx::kY, sidx::kZ, sidx::kRoll,
                                              sidx::kPitch};
  return off[static_cast<std::size_t>(d)];
}
constexpr bool dof_has_restoring(WaveDof d) {
  return static_cast<int>(d) >= 2;
}
constexpr int dof_block_size(WaveDof d) {
  return dof_has_restoring(d) ? kRestoringBlock : kHorizontalBlock;
}
constexpr int dof_osc_offset(WaveDof d) {
  return dof_offset(d) + (dof_has_restoring(d) ? 3 : 2);
}

/// Linear model of one wave-excited DOF (units: m for surge/sway/heave, rad for roll/pitch).
struct DofModelParams {
  /// Natural frequency sqrt(G/M) [rad/s]; must be 0 for surge and sway (no restoring).
  double omega_n_radps = 0.0;
  /// Linear damping per unit inertia D/M [1/s]; 0 = no damping (constant-velocity drift).
  double damping_1ps = 0.0;
  /// White acceleration noise PSD, unmodelled forces [unit^2/s^3].
  double accel_noise_psd = 0.0;
  /// Expected standard deviation of the wave-induced motion of this DOF [unit]; sets the
  /// oscillators' process noise (each oscillator gets an equal share of the variance).
  double wave_std = 0.0;
  /// Random-walk PSD of the equilibrium eta0 (restoring DOFs only) [unit^2/s].
  double equilibrium_rw_psd = 0.0;
  /// Surge and sway only: the boat's slowly varying acceleration besides the waves (thrust,
  /// turns, wind, current), a first-order Gauss-Markov state a (the Singer model: Singer,
  /// IEEE Trans. AES-6, 1970): a' = -a / tau + w with stationary std drift_accel_std
  /// [unit/s^2] and correlation time drift_accel_tau_s [s]. Its spectrum 2 sigma^2 tau /
  /// (1 + (2 pi f tau)^2) carries a turn's acceleration at low frequency and falls as f^-2
  /// above 1 / (2 pi tau), where white acceleration noise stays flat. 0 std = no such state.
  double drift_accel_std = 0.0;
  double drift_accel_tau_s = 0.0;

  bool operator==(const DofModelParams&) const = default;
};

/// Parameters of the model. Defaults: the paper's boat (WAM-V, DESIGN.md §7) in a
/// Moderate sea (paper Table 2, A = 0.5 m, T = 5 s).
struct UsvModelParams {
  /// Surge (x in W). Drifting/sailing boat: no restoring, no damping. Its acceleration
  /// besides the waves is the Singer state (drift_accel_*), 0.1 m/s^2 rms over 5 s: the
  /// square path's turns (0.3 m/s^2 for ~5 s of each ~25 s leg at 2 m/s) have an rms of about
  /// 0.13. Its spectrum at 1 Hz, 2 sigma^2 tau / (1 + (2 pi tau)^2) = 1e-4 m^2/s^3, stays under
  /// what the recorded VRX WAM-V deck (data/vrx_wamv_deck_states.csv) has there in all its
  /// horizontal acceleration, waves included: 4.4e-4 (m/s^2)^2/Hz. The white part is that
  /// record's floor above the wave band (1.4e-4 at 1.5 Hz, 6e-6 at 2 Hz). sigma and tau were
  /// chosen among 0.05/0.1/0.2 m/s^2 and 2/5/10 s on the square path at campaign seed 77
  /// (30 runs: position mean 0.164/0.151/0.155 m for 0.05/0.1/0.2 at 5 s) and on the calm sea
  /// at seeds 11-16 (Descent tilt std), seeds that no judging campaign uses.
  /// The model before 2026-12 had white acceleration of 0.05 m^2/s^3 instead, 100x the record
  /// at 1 Hz: each GNSS velocity fix (0.1 m/s noise, 5 Hz) moved the velocity estimate by
  /// 8.5 cm/s rms and the pad's predicted path 2 s ahead by 20 cm rms (calm sea, seed 1), and
  /// the 50 Hz planner tilted the UAV to follow (the Descent wobble of issue 15).
  /// Wave-induced horizontal motion: the orbital motion of the Moderate sea's components
  /// (amplitudes 0.33/0.5/0.75 m) is partly followed by the hull; 0.3 m std is a prior, not a
  /// measurement.
  DofModelParams surge{0.0, 0.0, 1e-4, 0.3, 0.0, 0.1, 5.0};
  DofModelParams sway{0.0, 0.0, 1e-4, 0.3, 0.0, 0.1, 5.0};
  /// Heave. Hydrostatic stiffness of the WAM-V (DESIGN.md §7: two pontoons r = 0.213 m,
  /// ~4.9 m long, 180 kg -> draft ~6 cm, waterline beam ~0.32 m each, Awp ~ 3.1 m^2):
  /// rho g Awp ~ 31 kN/m over ~250 kg with added mass -> omega_n ~ 11 rad/s, far above
  /// the wave band (1-1.5 rad/s): the boat follows the surface. We take 10 rad/s with a
  /// damping ratio of 0.5 (d = 10 1/s). Wave std: the Moderate CWR sea (A = 0.5 m, s =
  /// 1.5, 3 components) has an elevation std sqrt(sum A_i^2 / 2) ~ 0.68 m.
  DofModelParams heave{10.0, 10.0, 0.05, 0.6, 1e-4};
  /// Roll: waterplane inertia 2 Awp/2 (1.03 m)^2 ~ 3.3 m^4 -> 33 kN m/rad over
  /// ~150 kg m^2 (120 + added) -> omega_n ~ 15 rad/s; we take 12 rad/s, damping ratio 0.5.
  /// Wave std: the component slopes A k are ~0.08 rad each; the hull averages part of it.
  DofModelParams roll{12.0, 12.0, 0.01, 0.06, 1e-6};
  /// Pitch: waterplane inertia ~6.3 m^4 -> 63 kN m/rad over ~450 kg m^2 -> ~12 rad/s.
  DofModelParams pitch{12.0, 12.0, 0.01, 0.06, 1e-6};
  /// Damping ratio of the wave oscillators (eq. 3). Small = long memory of a nearly pure
  /// sinusoid (the VRX sea is 3 fixed sinusoids); larger tolerates frequency errors.
  double wave_damping_ratio = 0.05;
  /// Yaw-rate random walk PSD [rad^2/s^3] (square path: 90 deg turns in ~10 s).
  double yaw_rate_rw_psd = 1e-3;
  /// GNSS bias: first-order Gauss-Markov per axis of W with correlation time tau and
  /// stationary standard deviation sigma. Standalone (no RTK) receivers: horizontal ~1 m
  /// over ~2 min, vertical ~2.5 m over ~5 min (u-blox ZED-F9P 1.5 m CEP; vertical typically
  /// 1.5-2.5x horizontal; DESIGN.md §8 "several metres, drifting").
  double gnss_bias_tau_h_s = 120.0;
  double gnss_bias_tau_v_s = 300.0;
  double gnss_bias_std_h_m = 1.0;
  double gnss_bias_std_v_m = 2.5;
  /// Gyro bias random walk PSD [rad^2/s^3]: (4e-5 rad/s/sqrt(s))^2, an in-run bias
  /// stability of order 10 deg/h (MEMS AHRS, e.g. Moog Crossbow NAV440 datasheet).
  double gyro_bias_rw_psd = 1.6e-9;
  /// AHRS heading bias: Gauss-Markov, 1.5 deg over 60 s (Moog Crossbow NAV440: 0.75-1.0
  /// deg rms heading; the sensor model's sensing::UsvImuParams::att_yaw_bias).
  double heading_bias_std_rad = 1.5 * std::numbers::pi / 180.0;
  double heading_bias_tau_s = 60.0;

  bool operator==(const UsvModelParams&) const = default;
};

/// The wave frequencies used by the oscillators; a frequency <= 0 disables its oscillator.
struct WaveFrequencies {
  std::array<double, kMaxOscillators> omega_radps{0.0, 0.0, 0.0};
  int active() const;
  bool operator==(const WaveFrequencies&) const = default;
};

/// The continuous model of one DOF block (size N = dof_block_size), eq. 1-3.
/// A is the system matrix, Qc the diagonal white-noise PSD on each state.
template <int N>
struct BlockModel {
  Eigen::Matrix<double, N, N> A = Eigen::Matrix<double, N, N>::Zero();
  Eigen::Matrix<double, N, N> Qc = Eigen::Matrix<double, N, N>::Zero();
};

/// Every diagonal block of the model has the same size (the covariance step relies on it).
inline constexpr int kBlock = kRestBlock;
static_assert(kHorizontalBlock == kBlock && kRestoringBlock == kBlock);
inline constexpr int kNumBlocks = kNs / kBlock;

/// The nonzero entries of one block of F, row by row in increasing column order. The
/// blocks are mostly zero: a wave oscillator's two rows touch only that oscillator, the
/// biases and the equilibria only themselves, so about 30 of a block's 81 entries are
/// nonzero (10 in the rest block), and the covariance step skips the rest.
struct SparseBlock {
  std::array<std::uint8_t, kBlock + 1>
      row_begin{};  ///< row r: entries [row_begin[r], row_begin[r + 1])
  std::array<std::uint8_t, kBlock * kBlock> col{};
  std::array<double, kBlock * kBlock> value{};

  static SparseBlock of(const Eigen::Matrix<double, kBlock, kBlock>& F);
};

/// The discrete model over one step: x_{k+1} = F x_k + w, w ~ N(0, Qd), stored per block
/// (F is block diagonal; the blocks are the DOFs and the rest block).
struct DiscreteModel {
  double dt_s = 0.0;
  std::array<Eigen::Matrix<double, kHorizontalBlock, kHorizontalBlock>, 2> F_h{};
  std::array<Eigen::Matrix<double, kHorizontalBlock, kHorizontalBlock>, 2> Q_h{};
  std::array<Eigen::Matrix<double, kRestoringBlock, kRestoringBlock>, 3> F_r{};
  std::array<Eigen::Matrix<double, kRestoringBlock, kRestoringBlock>, 3> Q_r{};
  Eigen::Matrix<double, kRestBlock, kRestBlock> F_rest{};
  Eigen::Matrix<double, kRestBlock, kRestBlock> Q_rest{};
  /// The nonzeros of the six F blocks in state order (surge, sway, heave, roll, pitch,
  /// rest): set by discretize(), and by index_nonzeros() after F is edited by hand.
  std::array<SparseBlock, kNumBlocks> F_nonzeros{};

  /// Indexes the nonzeros of the F blocks for propagate_covariance().
  void index_nonzeros();
  /// x <- F x.
  void propagate_mean(StateVector& x) const;
  /// P <- F P F^T + Qd, block pair by block pair (F_i P_ij F_j^T over the upper blocks,
  /// over the nonzeros of F only, mirrored): reads the upper triangle of P and leaves P
  /// exactly symmetric.
  void propagate_covariance(StateMatrix& P) const;
  /// The dense F and Qd (tests, diagnostics).
  StateMatrix dense_F() const;
  StateMatrix dense_Q() const;
};

/// Process-noise PSD of oscillator k such that the DOF's response at omega_k has standard
/// deviation dof.wave_std / sqrt(active): xi stationary variance q / (4 zeta omega^3), DOF
/// response |H(j omega)| = 1 / |omega_n^2 - omega^2 + j d omega|.
double oscillator_noise_psd(const DofModelParams& dof, double omega_radps, double zeta,
                            int active_oscillators);

/// Stationary variance of an oscillator's xi for a given PSD (for the initial covariance).
double oscillator_stationary_variance(double psd, double omega_radps, double zeta);

/// Continuous block models of eq. 1-3 for the given wave frequencies.
BlockModel<kHorizontalBlock> horizontal_block(const DofModelParams& dof,
                                              const WaveFrequencies& freq, double zeta);
BlockModel<kRestoringBlock> restoring_block(const DofModelParams& dof, const WaveFrequencies& freq,
                                            double zeta);
BlockModel<kRestBlock> rest_block(const UsvModelParams& p);

/// Zero-order-hold discretisation of the whole model over dt (Van Loan's method per block:
/// exp([[-A, Qc], [0, A^T]] dt) = [[., F^-1 Qd], [0, F^T]]).
/// @throws std::invalid_argument if dt is not positive and finite.
DiscreteModel discretize(const UsvModelParams& p, const WaveFrequencies& freq, double dt_s);

/// The continuous system matrix (dense, for the specific-force model and tests).
StateMatrix continuous_A(const UsvModelParams& p, const WaveFrequencies& freq);

/// Checks the parameters. @throws std::invalid_argument naming the offending field.
void validate(const UsvModelParams& p);

}  // namespace deckland::estimation
