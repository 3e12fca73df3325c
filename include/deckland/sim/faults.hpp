#pragma once
/// @file
/// Injected faults (the scenario's `faults:` list): what the world itself does wrong on a
/// real boat deck, applied by the simulator between its sensor models and the UAV, and to
/// the UAV's and the boat's physics. The on-board stack is not told: it meets each fault as
/// a real one would meet it (missing, late, frozen, NaN or wrong measurements; a gust; a
/// weak rotor; a boat that turns).
///
/// Each fault starts at a time (t_s from the mission start, t = 0) or at the first entry
/// of the mission into a state (`on: descent`, plus an optional delay), and lasts
/// duration_s (infinite: to the end of the run). Faults are deterministic per run seed:
/// their random parts (a jump's direction, the outliers, the gusts) come from a stream of
/// their own (Stream::kFaults), so a scenario without faults runs exactly as before.
///
/// No I/O, no globals, no allocation after construction.

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <string_view>
#include <vector>

#include "deckland/mission/state.hpp"
#include "deckland/sensing/measurements.hpp"
#include "deckland/sim/uav_random.hpp"
#include "deckland/sim/uav_wind.hpp"

namespace deckland::sim {

enum class FaultType : std::uint8_t {
  kGnssOutage,       ///< the boat's GNSS gives no fix (sky view blocked, receiver reset)
  kGnssJump,         ///< the boat's GNSS position steps by `magnitude` m (multipath), then back
  kLinkOutage,       ///< the USV -> UAV radio passes nothing (GNSS and IMU packets lost)
  kLinkLatency,      ///< the radio delays every packet by `magnitude` s more (buffering, in order)
  kTagOcclusion,     ///< the AprilTag is hidden (spray on the tag, the lens)
  kVisualOcclusion,  ///< the AprilTag and the UVDAR markers are both hidden (spray, fog)
  kTagOutliers,      ///< a fraction `probability` of tag detections is `magnitude` m off
  kUsvImuFrozen,     ///< the boat's IMU repeats its last sample (a hung driver), fresh stamps
  kUsvImuNan,        ///< the boat's IMU sends NaN values (a broken driver)
  kOdometryJump,     ///< the UAV's odometry steps by `magnitude` m (an estimator reset)
  kWind,             ///< wind of `magnitude` m/s mean with gusts of gust_std_mps on the UAV
  kRotorWeak,        ///< rotor `rotor` gives `magnitude` of its thrust (a damaged propeller)
  kBoatTurn,         ///< the boat turns by `magnitude` rad (heading hold, thrusters on)
};
inline constexpr int kFaultTypeCount = 13;

/// "gnss_outage", "gnss_jump", "link_outage", "link_latency", "tag_occlusion",
/// "visual_occlusion", "tag_outliers", "usv_imu_frozen", "usv_imu_nan", "odometry_jump",
/// "wind", "rotor_weak", "boat_turn".
std::string_view to_string(FaultType t);
/// The inverse of to_string (nullopt for an unknown name).
std::optional<FaultType> fault_type_from_string(std::string_view name);
/// Whether `magnitude` means something for this type (and its unit and valid range, for the
/// loader's messages): gnss_jump [m] (0, 1000], link_latency [s] (0, 60], tag_outliers [m]
/// (0, 100], odometry_jump [m] (0, 100], wind [m/s] [0, 40], rotor_weak [-] [0, 1],
/// boat_turn [rad] [-pi, pi].
struct MagnitudeRange {
  bool used = false;
  double lo = 0.0, hi = 0.0;
  double default_value = 0.0;
  const char* unit = "";
};
MagnitudeRange magnitude_range(FaultType t);

inline constexpr double kFaultNaN = std::numeric_limits<double>::quiet_NaN();
inline constexpr double kFaultInf = std::numeric_limits<double>::infinity();

struct FaultSpec {
  FaultType type = FaultType::kGnssOutage;
  /// Starts at the first entry into `on_state` (plus start_s) when set, else at t = start_s.
  std::optional<mission::State> on_state;
  double start_s = 0.0;  ///< [s]
  double duration_s = kFaultInf;
  /// The type's magnitude (magnitude_range; NaN: the type's default).
  double magnitude = kFaultNaN;
  /// kTagOutliers: the fraction of detections that are outliers [-]. The 1 %.
  double probability = 0.01;
  /// kGnssJump, kOdometryJump, kWind: the direction in W (ENU, from +x toward +y) [rad];
  /// NaN: drawn uniformly per run from the faults' stream.
  double direction_rad = kFaultNaN;
  /// kWind: stationary gust std per axis [m/s] (the vertical one a third of it, as
  /// WindParams' defaults) and their correlation times (WindParams' MIL-F-8785C scales).
  double gust_std_mps = 3.0;
  /// kRotorWeak: which rotor (0-3, uav_params.hpp's numbering).
  int rotor = 0;

  /// The magnitude in use (the default when NaN).
  double effective_magnitude() const;
  /// @throws std::invalid_argument naming `key` (e.g. "faults[2]") and the field.
  void validate(std::string_view key) const;
};

/// What a run reports of one fault (run.json "faults").
struct FaultRecord {
  FaultType type = FaultType::kGnssOutage;
  bool started = false;
  double t_start_s = kFaultNaN;  ///< NaN: never started (its state was never entered)
  double t_end_s = kFaultNaN;    ///< planned end (infinity: to the end of the run)
};

/// A bit per fault index (at most kMaxFaults).
using FaultMask = std::uint32_t;
inline constexpr int kMaxFaults = 32;

/// The faults of one run, applied by the world (world.cpp, world_uav.cpp).
class FaultInjector {
 public:
  /// @throws std::invalid_argument for an invalid spec, or more than kMaxFaults.
  FaultInjector(const std::vector<FaultSpec>& specs, std::uint64_t seed);

  bool empty() const { return specs_.empty(); }
  /// Starts the state-triggered faults on their state's first entry (call every tick,
  /// with the mission's state now).
  void update(double t_s, mission::State state);
  /// The faults active at t (a bit per index).
  FaultMask active(double t_s) const;
  const std::vector<FaultRecord>& records() const { return records_; }

  // --- the boat's sensors and the radio (at the boat's time t_meas) --------------------
  /// False: the fix is not sent (outage). Otherwise adds a jump's offset.
  bool apply(sensing::UsvGnssMeasurement& m);
  /// False: not sent. A frozen IMU repeats the last sample it took before freezing; a NaN
  /// stream replaces the values with NaN (the sample is still sent, as a broken driver would).
  bool apply(sensing::UsvImuMeasurement& m);
  /// Packets sent at t_send are lost (outage).
  bool link_down(double t_send_s) const;
  /// Extra latency of packets sent at t_send [s] (0 without a spike).
  double extra_latency_s(double t_send_s) const;
  /// A boat turn that starts at or before t_boat, once: the heading change [rad].
  std::optional<double> boat_turn_due(double t_boat_s);

  // --- the UAV's sensors and physics (at the UAV's time) --------------------------------
  /// Adds an odometry jump's offset to the odometry (before the cameras compose with it).
  void apply(sensing::UavOdometry& m) const;
  /// False: hidden. Otherwise maybe an outlier.
  bool apply(sensing::AprilTagMeasurement& m);
  bool apply(sensing::UvdarMeasurement& m) const;
  /// The fault wind at t after one physics step dt [m/s] (zero when none is active).
  Eigen::Vector3d step_wind(double t_s, double dt_s);
  /// Each rotor's thrust factor at t [-].
  Eigen::Vector4d rotor_thrust_scale(double t_s) const;

 private:
  bool is_active(std::size_t i, double t_s) const;
  bool any_active(FaultType type, double t_s) const;
  Eigen::Vector3d offset(FaultType type, double t_s) const;

  std::vector<FaultSpec> specs_;
  std::vector<FaultRecord> records_;
  std::vector<Eigen::Vector3d> direction_w_;  ///< unit vector per fault (horizontal)
  std::vector<UavWind> winds_;                ///< one per fault (used by kWind)
  std::vector<bool> turn_done_;
  UavRandom rng_;
  std::optional<mission::State> last_state_;
  sensing::UsvImuMeasurement imu_last_{};  ///< the newest sample before a freeze
  bool have_imu_last_ = false;
};

}  // namespace deckland::sim
