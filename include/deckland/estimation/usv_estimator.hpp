#pragma once
/// @file
/// The USV state estimator that runs on the UAV (paper §5.2, DESIGN.md §8).
///
/// Filter choice: an extended Kalman filter whose PROCESS model is linear (eq. 1-3, see
/// usv_model.hpp), so the prediction step is the exact linear-Gaussian one, and whose
/// measurement models are linearised at the current estimate. The nonlinearity is only
/// mild: it enters through the boat's attitude (lever arms of the GNSS antenna and of the
/// pad, rotation of the gyro and accelerometer into B, the attitude residual on SO(3)),
/// all at roll and pitch of a few degrees. An unscented filter would cost ~2 n = 102
/// sigma-point propagations per step for no measurable gain at those angles; a purely
/// linear KF would have to drop the lever arms or linearise them once. The measurement
/// Jacobians are central differences over the few states each model touches (exact to
/// rounding for the linear parts), which keeps every model in one place.
///
/// Attitude residuals are taken on SO(3): r = Log(R_meas R(e_hat)^T), a left perturbation
/// in W as the sensing module's covariances are defined (sensing/measurements.hpp); yaw
/// residuals are wrapped.
///
/// Latency: a fixed-lag history. The filter steps on a fixed grid of dt (0.01 s by
/// default); it keeps the posterior (mean and covariance) of the last max_delay / dt steps
/// and every measurement of that span, sorted by its time of validity t_meas. A measurement
/// that arrives late is inserted at the grid step nearest its t_meas, and the filter is
/// re-propagated from there, re-applying the later measurements, so the result equals the
/// one it would have had if the measurement had arrived on time (exactly, for the linear
/// part). We chose this over a lag-aware update (Larsen's extrapolation) because the
/// sensors have different, varying latencies (link 50-300 ms, detector 30-100 ms) and
/// arrive out of order; re-propagation handles all of that exactly, and with the
/// block-diagonal process model a step costs ~40k flops. Replay happens once per
/// advance_to(), however many measurements arrived. Time quantisation: a measurement is
/// applied at the nearest grid step, so its time error is at most dt / 2.
///
/// GNSS vertical error: estimated as a Gauss-Markov bias state (with the horizontal ones).
/// Without a visual fix the boat's mean height comes from the heave equilibrium prior
/// and the bias is the difference; with AprilTag or UVDAR both become observable.
///
/// Wave frequencies: identified from the IMU history (roll, pitch and, when sent, the
/// vertical specific force) with WaveFrequencyIdentifier every reidentify_period_s. Each
/// IMU sample carries the boat's estimated position, so that on a moving boat the
/// identification gives each component's intrinsic frequency and direction; the
/// oscillators then run at the encounter frequencies for the boat's mean velocity
/// (WaveEncounterTracker), updated at every advance_to(). A change of more than
/// frequency_change_tol_radps re-discretises the model (a few hundred microseconds) and
/// rescales the oscillators' rate states so that their amplitude and phase carry over.
///
/// Robustness: every measurement is checked (validity flag, finite values, symmetric
/// positive-definite covariance) and gated with a chi-square test on its innovation; the
/// reason of every rejection is counted per channel. If a channel is rejected
/// max_consecutive_rejections times in a row, its next measurement is applied without the
/// gate, after inflating the covariance of the states it observes until its innovation
/// sits on the gate (recovery from a divergence that the gate would otherwise lock in).
/// The gate decides once, on a measurement's first application; re-propagation after a
/// late measurement repeats the decisions.
///
/// Memory: everything is sized at construction (history, measurement buffer); add_*() and
/// advance_to() do not allocate.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <limits>
#include <variant>
#include <vector>

#include "deckland/estimation/usv_model.hpp"
#include "deckland/estimation/wave_encounter.hpp"
#include "deckland/estimation/wave_frequency_identifier.hpp"
#include "deckland/estimation/wave_identification_job.hpp"
#include "deckland/math/euler_state.hpp"
#include "deckland/sensing/measurements.hpp"

namespace deckland::estimation {

using Matrix12 = Eigen::Matrix<double, 12, 12>;

/// Update channels; each is gated and counted on its own.
enum class Channel : int {
  kGnssPosition = 0,
  kGnssVelocity,
  kImuAttitude,
  kImuRate,
  kImuSpecificForce,
  kTagPose,
  kUvdarPosition,
  kUvdarYaw,
  kDeckRange,
  kCount
};
inline constexpr int kNumChannels = static_cast<int>(Channel::kCount);
const char* channel_name(Channel c);

/// What add_*() did with a measurement.
enum class AddResult : std::uint8_t {
  kQueued = 0,      ///< stored; applied at its t_meas by the next advance_to()
  kInvalidFlag,     ///< valid == false (sensor dropout, not visible, ...)
  kNonFinite,       ///< NaN/Inf in the time, value or covariance
  kBadCovariance,   ///< covariance not symmetric positive definite
  kTooOld,          ///< t_meas before the history window (older than max_delay_s)
  kNotInitialized,  ///< the filter has no initial state yet
  kBufferFull,      ///< measurement buffer full
  /// A boat IMU sample equal to the one before it in every value: a hung driver resending
  /// its last sample with fresh stamps, not a measurement (a noisy gyro and accelerometer
  /// never repeat to the last bit).
  kRepeated,
};

/// Per-channel counters. accepted + forced + gated = updates performed (first pass only;
/// re-propagation after a late measurement does not count again).
struct ChannelCounters {
  std::uint64_t accepted = 0;
  std::uint64_t forced = 0;  ///< applied without the gate after a lock-out
  std::uint64_t gated = 0;   ///< rejected by the chi-square gate
  std::uint64_t invalid_flag = 0;
  std::uint64_t nonfinite = 0;
  std::uint64_t bad_covariance = 0;
  std::uint64_t too_old = 0;
  std::uint64_t not_initialized = 0;
  std::uint64_t buffer_full = 0;
  std::uint64_t repeated = 0;
};

struct UsvEstimatorParams {
  UsvModelParams model{};
  /// Oscillator frequencies before the first identification [rad/s] (scenario key
  /// estimator.prior_wave_frequencies_radps). A generic spread, not any scenario's sea: periods
  /// of 4, 6 and 9 s span the seas of Table 2 (Slight to Rough, the comparison's 3-8 s) (issue
  /// 14; it used to be the Moderate sea's own components, a prior no real user has).
  WaveFrequencies initial_frequencies{{1.5708, 1.0472, 0.6981}};
  WaveIdentifierParams identifier{};
  /// The filter's measurement noise relative to what each measurement reports: every R is
  /// the reported covariance times this squared (a standard-deviation factor). 1 trusts the
  /// sensors' own models, which the simulator knows exactly; a real filter does not (issue
  /// 14: the campaigns' noise-mismatch groups run 0.5 and 1.5). Scenario key
  /// estimator.measurement_noise_scale.
  double measurement_noise_scale = 1.0;
  bool identify_frequencies = true;  ///< run the online identification
  /// Run a due identification inside advance_to() (true: the estimator alone, e.g. `deckland
  /// estimate`), or leave it to the host (false: identification_due(),
  /// snapshot_identification(), adopt_identification(); the on-board pilot runs it on a
  /// worker thread, onboard/identification_worker.hpp, issue 15 item 5).
  bool identify_inline = true;
  double reidentify_period_s = 10.0;         ///< [s]
  double frequency_change_tol_radps = 0.01;  ///< re-discretise only for larger changes
  /// Low-pass time constant of the velocity that sets the encounter frequencies [s]
  /// (WaveEncounterParams::velocity_tau_s).
  double encounter_velocity_tau_s = 5.0;

  double dt_s = 0.01;               ///< filter grid step [s]
  double max_delay_s = 0.5;         ///< history span: older measurements are rejected [s]
  int measurement_capacity = 512;   ///< stored measurements (> rate sum * max_delay_s)
  double gate_probability = 0.999;  ///< chi-square gate (per channel, dof = its dimension)
  int max_consecutive_rejections = 20;

  /// Pad centre in B [m] (P is aligned with B). Default: deck top of a WAM-V-sized boat,
  /// 1.3 m high with the CoG near the pontoons' waterline -> ~1 m above the CoG; the
  /// scenario should set the USV model's own value.
  Eigen::Vector3d r_b_pad = Eigen::Vector3d(0.0, 0.0, 1.0);
  /// Extra white noise on the specific force for the unmodelled part of the boat's
  /// acceleration (the model's acceleration has no white part) [m/s^2].
  double specific_force_model_std_mps2 = 0.3;
  double gravity_mps2 = 9.81;
  /// GNSS position noise per axis used INSTEAD of the reported covariance when > 0 [m]. A
  /// receiver's reported accuracy is the total error, bias included (sensing::UsvGnss does
  /// the same); the bias is a state here, so only the white part belongs in R. 0 = use the
  /// reported covariance (conservative: the bias is then counted twice).
  double gnss_white_std_h_m = 0.0;
  double gnss_white_std_v_m = 0.0;
  /// IMU (AHRS) heading noise used INSTEAD of the reported heading variance when > 0
  /// [rad]: the heading bias is a state (UsvModelParams::heading_bias_*), so only the white
  /// part belongs in R. 0 = use the reported covariance.
  double imu_heading_white_std_rad = 0.0;

  /// Start the filter at the first valid GNSS fix after an IMU attitude has arrived
  /// (position from the fix, attitude from the latest IMU sample, everything else at its
  /// prior). Fixes before the first IMU attitude return kNotInitialized.
  bool auto_initialize = true;
  /// Prior mean of the CoG's still-water height in W [m] (z0 state).
  double heave_equilibrium_m = 0.0;
  // Initial standard deviations.
  double init_position_std_m = 3.0;
  double init_velocity_std_mps = 1.0;
  double init_attitude_std_rad = 0.1;
  double init_yaw_std_rad = 0.5;
  double init_rate_std_radps = 0.1;
  double init_heave_equilibrium_std_m = 0.3;
  double init_trim_std_rad = 0.05;
  double init_gyro_bias_std_radps = 0.005;
};

class UsvEstimator {
 public:
  /// @throws std::invalid_argument for invalid parameters (names the field).
  explicit UsvEstimator(const UsvEstimatorParams& params = {});

  /// Starts the filter at time t with the given CoG state and the prior covariance of the
  /// parameters. Clears the history and the stored measurements.
  void initialize(double t, const math::EulerState& cog);
  /// The same, with a full mean and covariance (tests).
  void initialize(double t, const StateVector& x0, const StateMatrix& P0);
  bool initialized() const { return initialized_; }

  AddResult add(const sensing::UsvGnssMeasurement& m);
  AddResult add(const sensing::UsvImuMeasurement& m);
  AddResult add(const sensing::AprilTagMeasurement& m);
  AddResult add(const sensing::UvdarMeasurement& m);
  /// The range finder's hit point on the deck: a measurement of the deck plane's height
  /// there (the plane through the pad centre with the pad's normal).
  AddResult add(const sensing::DeckRangeMeasurement& m);

  /// Propagates to the last grid time <= t_now, re-propagating from the earliest newly
  /// added measurement, and re-identifies the wave frequencies when due.
  void advance_to(double t_now);

  /// The identification off the cycle (identify_inline false; wave_identification_job.hpp).
  /// Due: identification is on, the IMU has sent samples and reidentify_period_s has passed
  /// since the last snapshot (or an invalid result asked for a retry).
  bool identification_due(double t_now) const;
  /// Copies the identifier's samples into `job` and starts the period at t_now.
  void snapshot_identification(double t_now, WaveIdentificationJob& job);
  /// Adopts a job's result as advance_to() does inline: the encounter tracker and the
  /// oscillators take the new frequencies. An invalid result (too little history) makes the
  /// next identification due at once.
  void adopt_identification(const WaveIdResult& r);

  /// Sets the oscillator frequencies (and re-discretises). Newly active oscillators start
  /// at zero with their stationary variance; deactivated ones are zeroed.
  void set_frequencies(const WaveFrequencies& f);

  double time() const { return time_; }  ///< time of the current posterior [s]
  const StateVector& x() const { return x_; }
  const StateMatrix& P() const { return P_; }
  /// The CoG's 12-state (position, Euler, velocity, Euler rates) and its covariance.
  math::EulerState cog_state() const;
  Matrix12 cog_covariance() const;

  const UsvEstimatorParams& params() const { return params_; }
  const WaveFrequencies& frequencies() const { return freq_; }
  const DiscreteModel& discrete_model() const { return model_; }
  const WaveIdResult& last_identification() const { return last_id_; }
  /// The slots' components: intrinsic frequencies and directions (after a directional
  /// identification) and the mean velocity the encounter frequencies are computed for.
  const WaveEncounterTracker& wave_encounter() const { return encounter_; }
  int identifications() const { return identifications_; }
  const ChannelCounters& counters(Channel c) const {
    return counters_[static_cast<std::size_t>(c)];
  }
  /// Normalised innovation squared of the last first-pass update of a channel (NaN if none).
  double last_nis(Channel c) const { return last_nis_[static_cast<std::size_t>(c)]; }

  /// Prior covariance used by initialize(t, cog).
  StateMatrix initial_covariance() const;

 private:
  using Stored = std::variant<sensing::UsvGnssMeasurement, sensing::UsvImuMeasurement,
                              sensing::AprilTagMeasurement, sensing::UvdarMeasurement,
                              sensing::DeckRangeMeasurement>;
  enum class Decision : std::uint8_t { kUndecided, kAccept, kReject, kForce };
  struct Entry {
    double t_meas = 0.0;
    long step = 0;
    std::uint64_t order = 0;
    bool done = false;                   ///< applied once (counted)
    std::array<Decision, 3> decision{};  ///< the gate's first-pass decision per sub-update
    Stored m;
  };
  struct HistoryEntry {
    long step = std::numeric_limits<long>::min();
    StateVector x = StateVector::Zero();
    StateMatrix P = StateMatrix::Zero();
  };

  AddResult admit(double t_meas, Stored m, Channel first_channel, int n_channels);
  AddResult count_reject(AddResult r, Channel first_channel, int n_channels);
  long step_of(double t) const;
  void apply(Entry& e);
  template <int M, class Fn>
  void update(Channel ch, Entry& e, int sub, Fn&& innovation, const int* idx, int n_idx,
              const Eigen::Matrix<double, M, M>& R);
  void store_history(long step);
  void refresh_accel_rows();
  void maybe_identify(double t_now);
  /// Runs the oscillators at f (slot order): re-discretises if a frequency moved by more
  /// than frequency_change_tol_radps, and carries the oscillator states over.
  void apply_frequencies(const WaveFrequencies& f);

  UsvEstimatorParams params_;
  WaveFrequencies freq_{};
  DiscreteModel model_{};
  Eigen::Matrix<double, 3, kNs> accel_rows_ = Eigen::Matrix<double, 3, kNs>::Zero();
  /// The columns where accel_rows_ is not zero (the IMU model's acceleration sums only those).
  std::array<int, kNs> accel_cols_{};
  int n_accel_cols_ = 0;
  WaveFrequencyIdentifier identifier_;
  WaveIdResult last_id_{};
  WaveEncounterTracker encounter_;
  int identifications_ = 0;
  double last_id_time_ = -std::numeric_limits<double>::infinity();
  double last_imu_t_ = std::numeric_limits<double>::quiet_NaN();

  bool initialized_ = false;
  double t0_ = 0.0;
  long step_ = 0;        ///< current grid step
  long first_step_ = 0;  ///< the initialisation step
  double time_ = 0.0;
  StateVector x_ = StateVector::Zero();
  StateMatrix P_ = StateMatrix::Zero();

  std::vector<HistoryEntry> history_;  ///< ring, index step % size
  std::vector<Entry> queue_;           ///< sorted by (step, t_meas, order); fixed capacity
  std::uint64_t next_order_ = 0;
  long replay_from_ = std::numeric_limits<long>::max();

  bool have_imu_attitude_ = false;
  Eigen::Vector3d last_imu_euler_ = Eigen::Vector3d::Zero();
  /// The values of the last IMU sample, to recognise a repeated one (AddResult::kRepeated).
  Eigen::Matrix<double, 9, 1> last_imu_values_ =
      Eigen::Matrix<double, 9, 1>::Constant(std::numeric_limits<double>::quiet_NaN());

  std::array<double, 7> gate_{};  ///< chi-square threshold by dimension 1..6
  std::array<ChannelCounters, kNumChannels> counters_{};
  std::array<int, kNumChannels> consecutive_rejections_{};
  std::array<double, kNumChannels> last_nis_{};
};

}  // namespace deckland::estimation
