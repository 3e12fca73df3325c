#pragma once
/// @file
/// The C++17 facade between ROS 1 and deckland (README "Flying deckland on a UAV").
///
/// ROS 1's generated message headers do not compile as C++20, and deckland is C++20. The ROS
/// packages under ros/ are C++17 and see deckland only through this header, which includes
/// nothing but the standard library. The structs below mirror the ROS messages field for field
/// (nav_msgs/Odometry, sensor_msgs/NavSatFix, Imu, Range, geometry_msgs/
/// PoseWithCovarianceStamped, TwistWithCovarianceStamped); the ROS side copies its messages
/// into them and back, and all the checking, the frame conventions and the on-board logic live
/// in the library behind it.
///
/// Frames (REP 103/105, as in the library): the world frame W is ENU and is the UAV's
/// odometry frame; body frames are FLU. Odometry poses are in W, their twists in the body
/// frame (child_frame_id). AprilTag detections are the pad's pose in the camera frame;
/// UVDAR poses are the USV's pose in W (the UVDAR filter's output). GNSS fixes are
/// geodetic, converted to W by a local ENU tangent plane at a configured origin.
///
/// Two objects:
///  - Stack: the on-board stack (onboard::FaaPilot or NePilot) of deckland_node.
///  - SimHost: the deckland world of deckland_sim_node, whose on-board stack is in another
///    process: it hands out the measurements as messages and takes the plans back.

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#define DECKLAND_ROS_API __attribute__((visibility("default")))

namespace deckland::ros_facade {

struct Vec3 {
  double x = 0.0, y = 0.0, z = 0.0;
};
struct Quat {
  double x = 0.0, y = 0.0, z = 0.0, w = 1.0;
};
using Cov36 = std::array<double, 36>;  ///< row-major 6x6 over [x y z rot_x rot_y rot_z]
using Cov9 = std::array<double, 9>;    ///< row-major 3x3

struct Header {
  double stamp_s = 0.0;  ///< the measurement's time (exposure, sample) [s]
  std::string frame_id;
};

/// nav_msgs/Odometry: pose in header.frame_id (W), twist in child_frame_id (the body).
struct Odometry {
  Header header;
  std::string child_frame_id;
  Vec3 position;
  Quat orientation;
  Cov36 pose_covariance{};
  Vec3 linear_velocity;   ///< in the body frame [m/s]
  Vec3 angular_velocity;  ///< in the body frame [rad/s]
  Cov36 twist_covariance{};
};

/// sensor_msgs/NavSatFix (status: -1 no fix ... 2 GBAS fix).
struct NavSatFix {
  Header header;
  int status = 0;
  double latitude_deg = 0.0, longitude_deg = 0.0, altitude_m = 0.0;
  Cov9 position_covariance{};  ///< ENU [m^2]
  int position_covariance_type = 0;
};

/// geometry_msgs/TwistWithCovarianceStamped: the GNSS receiver's velocity in W (ENU).
struct TwistWithCovariance {
  Header header;
  Vec3 linear;
  Vec3 angular;
  Cov36 covariance{};
};

/// sensor_msgs/Imu. A covariance whose first element is -1 means "not provided".
struct Imu {
  Header header;
  Quat orientation;  ///< body in W
  Cov9 orientation_covariance{};
  Vec3 angular_velocity;  ///< body [rad/s]
  Cov9 angular_velocity_covariance{};
  Vec3 linear_acceleration;  ///< specific force in the body (+g up at rest) [m/s^2]
  Cov9 linear_acceleration_covariance{};
};

/// geometry_msgs/PoseWithCovarianceStamped.
struct PoseWithCovariance {
  Header header;
  Vec3 position;
  Quat orientation;
  Cov36 covariance{};
};

/// sensor_msgs/Range.
struct Range {
  Header header;
  double min_range_m = 0.0, max_range_m = 0.0, range_m = 0.0;
};

/// The library's clock against ROS time. ROS time is integer seconds and nanoseconds, from
/// 0 (sim time) or the Unix epoch (wall time, ~1.7e9 s, where a double keeps only 0.2 us);
/// the library computes in seconds since `origin_s`, so its times stay small and exact to
/// the nanosecond. The simulator's world starts its boat history before 0: its ROS clock is
/// the world's time plus origin_s.
struct TimeBase {
  std::int64_t origin_s = 0;
  /// ROS (sec, nsec) -> library seconds.
  double to_library(std::int64_t sec, std::int64_t nsec) const {
    return static_cast<double>(sec - origin_s) + static_cast<double>(nsec) * 1e-9;
  }
  /// Library seconds -> ROS (sec, nsec), rounded to the nanosecond; false if negative.
  bool to_ros(double t_s, std::int64_t& sec, std::int64_t& nsec) const {
    if (!(t_s == t_s) || t_s > 4.0e9 || t_s < -4.0e9) return false;
    const double whole = static_cast<double>(static_cast<std::int64_t>(t_s < 0 ? t_s - 1.0 : t_s));
    std::int64_t s = static_cast<std::int64_t>(whole);
    std::int64_t n = static_cast<std::int64_t>((t_s - whole) * 1e9 + 0.5);
    if (n >= 1000000000) {
      n -= 1000000000;
      ++s;
    }
    sec = s + origin_s;
    nsec = n;
    return sec >= 0;
  }
};

/// The quaternion of ZYX Euler angles [roll, pitch, yaw] (math::rotation_from_euler).
DECKLAND_ROS_API Quat quaternion_from_euler(const Vec3& euler);
/// ZYX Euler angles [roll, pitch, yaw] of a quaternion (math::euler_from_rotation).
DECKLAND_ROS_API Vec3 euler_from_quaternion(const Quat& q);

/// What the facade did with a message (the node counts each and warns, throttled). Two
/// stages: at arrival a message is kAccepted or refused by one of the checks; at the next
/// cycle an accepted one may still count as kUnused (the method has no use for it) or
/// kRejected (the estimator refused it), so those two are part of the kAccepted count.
enum class Verdict : std::uint8_t {
  kAccepted,
  kUnused,         ///< this method does not use it (MPC-NE: GNSS, IMU, UVDAR)
  kNonFinite,      ///< NaN or infinite values
  kWrongFrame,     ///< frame_id (or child_frame_id) is not the configured one
  kFromFuture,     ///< stamped later than now + max_future_s
  kTooOld,         ///< stamped earlier than now - max_age_s
  kBadCovariance,  ///< zero, negative or non-symmetric covariance
  kInvalid,        ///< no fix, a non-unit quaternion, a range out of its limits, ...
  kNoOdometry,     ///< a camera-frame detection without UAV odometry at its exposure time
  kRejected,       ///< the estimator refused it
};
inline constexpr int kVerdictCount = 10;
DECKLAND_ROS_API const char* to_string(Verdict v);

/// The names of the frames messages must carry.
struct Frames {
  std::string world = "deckland/world";    ///< W (ENU), the UAV's odometry frame
  std::string uav_body = "deckland/uav";   ///< the UAV's FLU body frame C
  std::string camera = "deckland/camera";  ///< the downward camera K (AprilTag)
  std::string usv_body = "deckland/usv";   ///< the USV's FLU body frame B (its IMU)
  std::string pad = "deckland/pad";        ///< the pad estimate's tf child frame
};

/// Where a Stack or a SimHost takes its parameters from: the scenario YAML (one schema and
/// one loader with `deckland simulate`, so errors read `file:line: key: expected ..., got
/// ...`) and `key=value` overrides as `--set` takes them.
struct Config {
  std::string scenario_path;
  std::vector<std::string> overrides;
  Frames frames;
  /// The geodetic origin of W's local ENU plane (the USV GNSS fixes).
  double origin_latitude_deg = 50.0764;
  double origin_longitude_deg = 14.4185;
  double origin_altitude_m = 0.0;
  /// Messages stamped further from now than these are refused [s].
  double max_age_s = 1.0;
  double max_future_s = 0.1;
  /// A cycle further than this from the previous one (the node's clock jumped: a wall clock
  /// set by NTP or GNSS, a restarted or looped sim clock) restarts the Stack's on-board
  /// stack, as a new node would start, and drops the messages queued before it: everything
  /// it held is stale, and its estimator would otherwise propagate through the whole gap
  /// step by step before the cycle returns (hours for a jump of days) [s].
  double max_clock_jump_s = 5.0;
};

/// One sample of a plan: the MPC's state at t (mpc::TrajectorySample).
struct PlanPoint {
  double t_s = 0.0;
  Vec3 position, velocity, acceleration;
  Vec3 euler, euler_rate;  ///< ZYX [roll, pitch, yaw] [rad], their rates [rad/s]
  double heading = 0.0;
};

/// The pad over the prediction horizon (planner::DeckPrediction).
struct PadPoint {
  double t_s = 0.0;
  Vec3 position;
  Vec3 euler;
  Vec3 velocity;
  Vec3 euler_rate;
  double position_cov_trace_m2 = 0.0;
};

/// A mission transition.
struct Transition {
  double t_s = 0.0;
  std::string from, to, reason;
  int from_id = 0, to_id = 0, reason_id = 0;  ///< mission::State, mission::Reason
};

/// What one cycle of the on-board stack gives the host.
struct CycleResult {
  std::string status;  ///< onboard::CycleStatus: ok, no_odometry, invalid_time, ...
  std::string state, phase;
  int state_id = 0;  ///< mission::State as a number
  bool transitioned = false;
  Transition transition;
  bool new_plan = false;
  std::vector<PlanPoint> plan;  ///< the new plan (empty without one)
  /// The external acceleration on the UAV the plan assumes, in W [m/s^2] (offset-free MPC):
  /// the tracker subtracts it from the plan's acceleration in its thrust feed-forward.
  Vec3 disturbance_accel{0.0, 0.0, 0.0};
  std::string plan_status, mpc_status;
  int plan_status_id = 0, mpc_status_id = 0;  ///< planner::PlanStatus, mpc::MpcStatus
  int qp_iterations = 0;
  double solve_us = 0.0;  ///< NaN without a new plan
  double d_to_deck_m = 0.0;
  bool deck_prediction_valid = false;
  std::vector<PadPoint> deck_prediction;
  bool touchdown = false;
  double touchdown_time_s = 0.0;  ///< NaN before a touchdown
  int aborted_landings = 0;
  double t_last_visual_s = 0.0, t_last_link_s = 0.0;  ///< NaN before the first
  long plans = 0, plan_fallbacks = 0;
  /// This cycle restarted the on-board stack (Config::max_clock_jump_s); restarts so far.
  bool restarted = false;
  long restarts = 0;
};

/// The on-board stack of deckland_node. Not thread-safe: one thread adds and cycles.
class DECKLAND_ROS_API Stack {
 public:
  /// Loads the scenario (its method and every on-board parameter).
  /// @throws std::runtime_error with the loader's message for invalid parameters.
  explicit Stack(const Config& config);
  ~Stack();
  Stack(const Stack&) = delete;
  Stack& operator=(const Stack&) = delete;

  /// Each checks the message, converts it and queues it for the next cycle, which applies
  /// the queue in a fixed order (odometry; range and UAV IMU merged by stamp; GNSS; USV
  /// IMU; AprilTag; UVDAR), so a cycle does not depend on the order of the callbacks.
  /// `now_s` is the node's clock at arrival.
  Verdict add_uav_odometry(const Odometry& m, double now_s);
  Verdict add_usv_gnss(const NavSatFix& m, double now_s);
  /// The receiver's velocity; used with the fix of the same stamp.
  Verdict add_usv_gnss_velocity(const TwistWithCovariance& m, double now_s);
  Verdict add_usv_imu(const Imu& m, double now_s);
  Verdict add_apriltag(const PoseWithCovariance& m, double now_s);
  Verdict add_uvdar(const PoseWithCovariance& m, double now_s);
  Verdict add_range(const Range& m, double now_s);
  /// The UAV IMU (touchdown detector) and the commanded collective thrust [N].
  Verdict add_uav_imu(const Imu& m, double now_s);
  Verdict add_thrust(double stamp_s, double thrust_n, double now_s);

  /// One mission cycle at the node's clock. Never throws. A clock that jumped by more than
  /// Config::max_clock_jump_s (either way) restarts the on-board stack first.
  const CycleResult& cycle(double t_s, bool landing_requested, bool armed);

  /// The mission rate the node's timer runs at (§5.3, Table 3) [Hz].
  double cycle_rate_hz() const;
  /// "mpc-faa", "mpc-nofaa" or "mpc-ne".
  std::string method() const;
  const Frames& frames() const;
  /// Messages counted per Verdict since the start.
  std::array<long, kVerdictCount> verdict_counts() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// What the simulated world hands to the on-board stack between two cycles, as messages,
/// in the order the world produced them within each topic.
struct DECKLAND_ROS_API Outbox {
  std::vector<Odometry> uav_odometry;
  std::vector<NavSatFix> usv_gnss;
  std::vector<TwistWithCovariance> usv_gnss_velocity;
  std::vector<Imu> usv_imu;
  std::vector<PoseWithCovariance> apriltag;
  std::vector<PoseWithCovariance> uvdar;
  std::vector<Range> range;
  std::vector<Imu> uav_imu;
  std::vector<std::pair<double, double>> thrust;  ///< (stamp, N)
  void clear();
  std::size_t size() const;
};

/// The ground truth of a moment, for the bag and rviz.
struct Truth {
  double t_s = 0.0;
  Vec3 uav_position;
  Quat uav_orientation;
  Vec3 pad_position;
  Quat pad_orientation;
};

/// One landing's result, as `deckland simulate` reports it.
struct RunSummary {
  bool success = false;
  std::string outcome;
  bool touchdown = false;
  double position_error_m = 0.0;
  double roll_error_deg = 0.0, pitch_error_deg = 0.0;
  double vertical_impact_mps = 0.0;
  double landing_duration_s = 0.0;
  double end_time_s = 0.0;
  std::string run_json;  ///< run.json (deckland.run.v1)
};

/// The in-process run of the same scenario and seed (`deckland simulate`), to compare with.
DECKLAND_ROS_API RunSummary simulate_in_process(const Config& config, std::uint64_t seed);

/// The deckland world of deckland_sim_node. run() steps it; at every mission cycle (and at
/// the mission rate through the boat's history) it calls `exchange` with the cycle's time
/// and the messages since the last one; `exchange` delivers them to the on-board stack,
/// lets it cycle at that time, and returns its result, whose plan the world's tracker flies.
/// The host's side of a cycle, as the simulated flight stack gives it.
struct CycleRequest {
  double t_s = 0.0;
  bool landing_requested = false;  ///< false through the boat's history, true from t = 0
  bool armed = false;
};

class DECKLAND_ROS_API SimHost {
 public:
  using Exchange = std::function<CycleResult(const CycleRequest& request, const Outbox& outbox)>;
  using Observer = std::function<void(const Truth& truth)>;

  /// Every time in and out (stamps, the request, the plans) is the world's time plus
  /// `time_offset_s`: ROS time cannot be negative, and the boat's history starts before 0.
  /// @throws std::runtime_error with the loader's message for invalid parameters.
  SimHost(const Config& config, std::uint64_t seed, double time_offset_s);
  ~SimHost();
  SimHost(const SimHost&) = delete;
  SimHost& operator=(const SimHost&) = delete;

  /// The time the boat's history starts at (the first exchange), with the offset [s].
  double start_time_s() const;
  double time_offset_s() const;
  /// The cycle rate [Hz].
  double cycle_rate_hz() const;
  /// Runs the landing to its end. `observe` (optional) sees the truth at every cycle.
  /// Exceptions thrown by `exchange` end the run and propagate.
  RunSummary run(const Exchange& exchange, const Observer& observe = nullptr);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace deckland::ros_facade
