/// @file
/// The ros_messages entry point (fuzz_entries.hpp): ROS-shaped messages decoded from the
/// input, fed to a ros_facade::Stack the way deckland_node feeds it (stamps through ROS's
/// integer seconds and nanoseconds, the node's clock at arrival, a cycle per timer tick), and
/// through the conversions of src/ros_facade/convert.hpp in both directions.
///
/// The input (every read past its end gives zeros, so any byte string decodes):
///   byte 0         the configuration: % 3 the method (the default scenario as it is,
///                  method=mpc-nofaa, method=mpc-ne from FOLLOW), / 3 % 3 the geodetic
///                  origin of W, / 9 % 2 the time origin (0, sim time; 1.7e9 s, wall time)
///   then records   a kind byte (% 10: 0 odometry, 1 GNSS fix, 2 GNSS velocity, 3 USV IMU,
///                  4 AprilTag, 5 UVDAR, 6 range, 7 UAV IMU, 8 thrust, 9 cycle) and a mask
///                  byte: bit i set decodes the message's i-th field group from the input,
///                  clear keeps its nominal value (a UAV hovering 4 m above the pad of a boat
///                  at rest at W's origin, consistent across the sensors). A cycle's mask
///                  byte: bit 0 landing not requested, bit 1 not armed, bits 2-3 the tick
///                  (0 one period, 1 a period plus any double, 2 a raw ROS time, 3 a
///                  signed millisecond step).
/// Values decode through value(): the nominal, a perturbation of it, fixed-point integers,
/// raw float or double bits (NaN payloads, infinities, subnormals) or a table of edge values.
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "convert.hpp"  // src/ros_facade/: the conversions and their checks
#include "deckland/app/scenario_loader.hpp"
#include "deckland/math/rotation.hpp"
#include "deckland/ros_facade/facade.hpp"
#include "facade_support.hpp"  // src/ros_facade/: detail::context
#include "fuzz_entries.hpp"

namespace deckland::fuzz {
namespace {

namespace rf = ros_facade;
using rf::Verdict;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kMax = std::numeric_limits<double>::max();

/// Bounds the work of one input: a cycle runs the estimator and the MPC, and the estimator
/// propagates through the time since the last cycle at its 100 Hz grid (up to the Stack's
/// max_clock_jump_s per cycle, beyond which the Stack restarts).
constexpr int kMaxCycles = 48;
constexpr int kMaxMessages = 512;
constexpr double kMaxClockTravelS = 60.0;

/// value()'s table of edge values (make_ros_messages_corpus.py names some by index).
// clang-format off
constexpr std::array<double, 36> kEdgeValues = {
    0.0, -0.0, 1.0, -1.0, kNaN, -kNaN, kInf, -kInf, kMax, -kMax,
    std::numeric_limits<double>::min(), std::numeric_limits<double>::denorm_min(),
    1e-300, 1e300, -1e300, 1e15, -1e15, 4e9, -4e9, 9.3e18, -9.3e18, 1e-9, 0.5, 2.0,
    9.81, -9.81, 1.0 + 1e-3, 1.0 - 1e-3, 1.0011, 0.9989,  // about the unit quaternion's 1e-3
    90.0, -90.0, 180.0, 90.0000001, -180.0000001, 3.141592653589793};
// clang-format on

/// The input as a stream; reads past its end give zeros.
class Input {
 public:
  explicit Input(std::string_view s) : s_(s) {}
  bool done() const { return pos_ >= s_.size(); }
  std::uint8_t byte() { return done() ? 0 : static_cast<std::uint8_t>(s_[pos_++]); }
  template <class T>
  T raw() {
    std::array<unsigned char, sizeof(T)> b{};
    for (unsigned char& c : b) c = byte();
    T v;
    std::memcpy(&v, b.data(), sizeof(T));
    return v;
  }
  /// Up to 64 bytes, its length first.
  std::string text() {
    const std::size_t n = byte() % 65u;
    std::string t;
    for (std::size_t i = 0; i < n && !done(); ++i) t.push_back(static_cast<char>(byte()));
    return t;
  }

 private:
  std::string_view s_;
  std::size_t pos_ = 0;
};

double value(Input& in, double nominal) {
  switch (in.byte() % 8u) {
    case 0:
      return nominal;
    case 1:
      return nominal + static_cast<double>(in.raw<std::int16_t>()) * 1e-3;
    case 2:
      return nominal * static_cast<double>(in.raw<std::int16_t>()) * 1e-2;
    case 3:
      return static_cast<double>(in.raw<std::int32_t>()) * 1e-6;
    case 4:
      return static_cast<double>(in.raw<std::int32_t>()) * 1e-2;
    case 5:
      return static_cast<double>(in.raw<float>());
    case 6:
      return in.raw<double>();
    default:
      return kEdgeValues[in.byte() % kEdgeValues.size()];
  }
}

/// A float32 field of a ROS message (sensor_msgs/Range): the value rounded to float, beyond
/// float's range infinite.
float single(Input& in, float nominal) {
  const double v = value(in, static_cast<double>(nominal));
  if (std::isnan(v)) return std::numeric_limits<float>::quiet_NaN();
  if (std::abs(v) > static_cast<double>(std::numeric_limits<float>::max())) {
    return v > 0.0 ? std::numeric_limits<float>::infinity()
                   : -std::numeric_limits<float>::infinity();
  }
  return static_cast<float>(v);
}

rf::Vec3 vec3(Input& in, const rf::Vec3& n) {
  switch (in.byte() % 3u) {
    case 0:
      return {value(in, n.x), value(in, n.y), value(in, n.z)};
    case 1: {
      rf::Vec3 v = n;
      double* c[3] = {&v.x, &v.y, &v.z};
      double& x = *c[in.byte() % 3u];
      x = value(in, x);
      return v;
    }
    default: {
      const double k = value(in, 1.0);
      return {n.x * k, n.y * k, n.z * k};
    }
  }
}

rf::Quat quat(Input& in, const rf::Quat& n) {
  switch (in.byte() % 4u) {
    case 0:  // ZYX Euler angles, through the facade's own conversion
      return rf::quaternion_from_euler(vec3(in, rf::euler_from_quaternion(n)));
    case 1:
      return {value(in, n.x), value(in, n.y), value(in, n.z), value(in, n.w)};
    case 2: {  // off the unit sphere
      const double k = value(in, 1.0);
      return {n.x * k, n.y * k, n.z * k, n.w * k};
    }
    default: {
      rf::Quat q = n;
      double* c[4] = {&q.x, &q.y, &q.z, &q.w};
      double& x = *c[in.byte() % 4u];
      x = value(in, x);
      return q;
    }
  }
}

template <std::size_t N>
std::array<double, N * N> covariance(Input& in, const std::array<double, N * N>& n) {
  std::array<double, N* N> c = n;
  switch (in.byte() % 6u) {
    case 0:
      for (double& x : c) x = value(in, x);
      break;
    case 1: {  // one element (not symmetric unless on the diagonal)
      double& x = c[in.byte() % (N * N)];
      x = value(in, x);
      break;
    }
    case 2: {  // a symmetric pair
      const std::size_t r = in.byte() % N, k = in.byte() % N;
      c[r * N + k] = c[k * N + r] = value(in, c[r * N + k]);
      break;
    }
    case 3: {
      const double k = value(in, 1.0);
      for (double& x : c) x *= k;
      break;
    }
    case 4:  // "not provided" (REP 145)
      c.fill(0.0);
      c[0] = -1.0;
      break;
    default: {
      c.fill(0.0);
      const double d = value(in, 0.01);
      for (std::size_t i = 0; i < N; ++i) c[i * N + i] = d;
      break;
    }
  }
  return c;
}

/// Library seconds as deckland_node receives them: ROS's (sec, nsec) as unsigned 32-bit
/// integers (ros::Time), 0 where a time cannot be one (ros_convert.hpp's stamp()), and back.
double through_ros(const rf::TimeBase& tb, double t_s) {
  std::int64_t sec = 0, nsec = 0;
  if (!tb.to_ros(t_s, sec, nsec)) sec = nsec = 0;
  return tb.to_library(static_cast<std::uint32_t>(sec), static_cast<std::uint32_t>(nsec));
}

struct Variant {
  rf::Config config;
  rf::TimeBase time_base;
  std::optional<rf::detail::Context> context;  ///< the Stack's own (detail::context)
  /// The nominal messages (stamps set per message).
  rf::Odometry odometry;
  rf::NavSatFix fix;
  rf::TwistWithCovariance fix_velocity;
  rf::Imu usv_imu;
  rf::PoseWithCovariance apriltag;
  rf::PoseWithCovariance uvdar;
  rf::Range range;
  rf::Imu uav_imu;
  double hover_thrust_n = 0.0;
};

/// The configuration of byte 0 and its nominal world: the UAV hovering at (0, 0, 5) m, level,
/// facing east; the boat at rest at W's origin, level; the pad at the estimator's lever arm.
std::unique_ptr<Variant> make_variant(std::uint8_t b) {
  auto v = std::make_unique<Variant>();
  rf::Config& c = v->config;
  c.scenario_path = std::string(DECKLAND_SOURCE_DIR) + "/scenarios/default.yaml";
  // MPC-NE cannot approach (it sees the boat only through the tag): it starts in FOLLOW.
  if (b % 3u == 1) c.overrides = {"method=mpc-nofaa"};
  if (b % 3u == 2) c.overrides = {"method=mpc-ne", "start_phase=follow"};
  constexpr std::array<std::array<double, 3>, 3> kOrigins = {
      {{50.0764, 14.4185, 0.0}, {0.0, 0.0, 0.0}, {-89.9, 179.9, 3000.0}}};
  const std::array<double, 3>& o = kOrigins[(b / 3u) % 3u];
  c.origin_latitude_deg = o[0];
  c.origin_longitude_deg = o[1];
  c.origin_altitude_m = o[2];
  v->time_base.origin_s = (b / 9u) % 2u == 0 ? 0 : 1700000000;

  const app::LoadedScenario loaded = app::load_scenario_file(c.scenario_path, c.overrides);
  const sim::Scenario& s = loaded.scenario;
  v->context.emplace(rf::detail::context(c, s));
  const rf::detail::Context& ctx = *v->context;

  const Eigen::Vector3d p_w_c(0.0, 0.0, 5.0);
  const Eigen::Matrix3d R_w_c = Eigen::Matrix3d::Identity();
  const Eigen::Vector3d p_w_pad = s.estimator.r_b_pad;  // the boat at the origin, level
  const Eigen::Matrix3d R_w_pad = Eigen::Matrix3d::Identity();

  sensing::UavOdometry odom;
  odom.t_meas = 0.0;
  odom.p_w_c = p_w_c;
  odom.R_w_c = R_w_c;
  odom.v_w_c.setZero();
  odom.omega_c.setZero();
  odom.cov_pose_w = sensing::Matrix6d::Identity() * 1e-4;
  odom.cov_v_w = Eigen::Matrix3d::Identity() * 1e-4;
  v->odometry = rf::detail::to_message(ctx, odom);

  sensing::UsvGnssMeasurement g;
  g.t_meas = 0.0;
  g.p_w_antenna = s.usv_gnss.r_b_antenna;
  g.cov_p_w = Eigen::Vector3d(0.16, 0.16, 0.64).asDiagonal();
  g.v_w_antenna.setZero();
  g.cov_v_w = Eigen::Matrix3d::Identity() * 0.01;
  v->fix = rf::detail::to_message(ctx, g);
  v->fix.status = 0;
  v->fix_velocity = rf::detail::velocity_message(ctx, g);

  sensing::UsvImuMeasurement imu;
  imu.t_meas = 0.0;
  imu.q_w_b = Eigen::Quaterniond::Identity();
  imu.cov_att_w = Eigen::Matrix3d::Identity() * 1e-4;
  imu.omega_b.setZero();
  imu.cov_omega_b = Eigen::Matrix3d::Identity() * 1e-6;
  imu.has_specific_force = true;
  imu.f_b = Eigen::Vector3d(0.0, 0.0, 9.81);
  imu.cov_f_b = Eigen::Matrix3d::Identity() * 1e-3;
  v->usv_imu = rf::detail::to_message(ctx, imu);

  // The pad in the camera frame K: p_w_pad = p_w_c + R_w_c (p_c_k + R_c_k p_k_pad).
  const sensing::CameraMount& mount = ctx.apriltag_mount;
  sensing::AprilTagMeasurement tag;
  tag.t_meas = 0.0;
  tag.p_k_pad = mount.R_c_k.transpose() * (R_w_c.transpose() * (p_w_pad - p_w_c) - mount.p_c_k);
  tag.R_k_pad = mount.R_c_k.transpose() * R_w_c.transpose() * R_w_pad;
  tag.cov_k = sensing::Matrix6d::Identity() * 1e-4;
  v->apriltag = rf::detail::to_message(ctx, tag);

  sensing::UvdarMeasurement uv;
  uv.t_meas = 0.0;
  uv.p_w_pad = p_w_pad;
  uv.cov_p_w = Eigen::Matrix3d::Identity() * 0.01;
  uv.has_yaw = true;
  uv.yaw_w_pad = 0.0;
  uv.var_yaw = 0.01;
  v->uvdar = rf::detail::to_message(ctx, uv);

  onboard::RangeReturn r;
  r.t_s = 0.0;
  r.valid = true;
  r.distance_m = p_w_c.z() - p_w_pad.z();
  v->range = rf::detail::to_message(ctx, r, 0.05, 40.0);

  v->uav_imu = rf::detail::uav_imu_message(ctx, 0.0, 9.81);
  v->hover_thrust_n = s.uav.mass_kg * 9.81;
  return v;
}

const Variant& variant(std::uint8_t b) {
  static std::array<std::unique_ptr<Variant>, 18> cache;
  std::unique_ptr<Variant>& v = cache[b % cache.size()];
  if (!v) v = make_variant(static_cast<std::uint8_t>(b % cache.size()));
  return *v;
}

bool finite(const rf::Vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

[[noreturn]] void fail(const std::string& what) {
  throw std::logic_error("ros_messages: " + what);
}

void check_defined(Verdict v, const char* what) {
  if (static_cast<int>(v) >= rf::kVerdictCount ||
      std::string_view(rf::to_string(v)) == std::string_view("unknown")) {
    fail(std::string(what) + ": verdict " + std::to_string(static_cast<int>(v)) +
         " is none of the defined ones");
  }
}

/// The message of a library measurement, converted back: a defined verdict, and the stamp
/// and frames it came with.
template <class M>
void check_round_trip(const M& back, const rf::Header& original, const std::string& frame,
                      Verdict v, const char* what) {
  check_defined(v, what);
  if (back.header.frame_id != frame) fail(std::string(what) + ": round trip changed the frame");
  if (!(back.header.stamp_s == original.stamp_s)) {
    fail(std::string(what) + ": round trip changed the stamp");
  }
}

/// One input's run: the Stack, the node's clock, and the conversions beside it.
class Run {
 public:
  Run(const Variant& v, Outcome& out)
      : v_(v),
        ctx_(*v.context),
        stack_(v.config),
        out_(out),
        period_(1.0 / stack_.cycle_rate_hz()) {
    clock_ = through_ros(v_.time_base, 1.0);
  }

  void record(Input& in) {
    const std::uint8_t kind = in.byte() % 10u;
    const std::uint8_t mask = in.byte();
    if (kind == 9) {
      cycle(in, mask);
      return;
    }
    ++messages_;
    now_ = through_ros(v_.time_base, clock_ + 0.5 * period_);
    switch (kind) {
      case 0:
        odometry(in, mask);
        break;
      case 1:
        fix(in, mask);
        break;
      case 2:
        fix_velocity(in, mask);
        break;
      case 3:
        usv_imu(in, mask);
        break;
      case 4:
        apriltag(in, mask);
        break;
      case 5:
        uvdar(in, mask);
        break;
      case 6:
        range(in, mask);
        break;
      case 7:
        uav_imu(in, mask);
        break;
      default:
        thrust(in, mask);
        break;
    }
  }
  int cycles() const { return cycles_; }
  double clock_travel_s() const { return travelled_; }
  /// For DECKLAND_FUZZ_VERBOSE: what the input made of the Stack.
  void print_summary() const {
    const std::array<long, rf::kVerdictCount> counts = stack_.verdict_counts();
    std::string verdicts;
    for (std::size_t i = 0; i < counts.size(); ++i) {
      if (counts[i] == 0) continue;
      verdicts += std::string(verdicts.empty() ? "" : ", ") +
                  rf::to_string(static_cast<Verdict>(i)) + " " + std::to_string(counts[i]);
    }
    std::fprintf(stderr,
                 "ros_messages: %s, %d messages (%s), %d cycles, the last %s in %s/%s, %ld "
                 "plans, %ld restarts\n",
                 stack_.method().c_str(), messages_, verdicts.c_str(), cycles_,
                 last_status_.c_str(), last_state_.c_str(), last_phase_.c_str(), plans_, restarts_);
  }
  int messages() const { return messages_; }

  /// The verdict counts against the messages: every message counted once at arrival, and
  /// each accepted one at most once more at a cycle (kUnused, kRejected, kNoOdometry).
  void check_counts() const {
    const std::array<long, rf::kVerdictCount> counts = stack_.verdict_counts();
    long total = 0, later = 0;
    for (std::size_t i = 0; i < counts.size(); ++i) {
      if (counts[i] < 0) fail("negative verdict count");
      const auto v = static_cast<Verdict>(i);
      const bool at_cycle =
          v == Verdict::kUnused || v == Verdict::kRejected || v == Verdict::kNoOdometry;
      (at_cycle ? later : total) += counts[i];
    }
    if (total != messages_) {
      fail("verdict counts at arrival " + std::to_string(total) + " for " +
           std::to_string(messages_) + " messages");
    }
    if (later > counts[static_cast<std::size_t>(Verdict::kAccepted)]) {
      fail("more verdicts at the cycles than messages accepted");
    }
  }

 private:
  rf::Header header(Input& in, bool fuzzed, const std::string& frame, double latency_s) {
    const double nominal = now_ - latency_s;
    rf::Header h{through_ros(v_.time_base, nominal), frame};
    if (!fuzzed) return h;
    switch (in.byte() % 4u) {
      case 0:
        h.stamp_s =
            through_ros(v_.time_base, nominal + static_cast<double>(in.raw<std::int16_t>()) * 1e-3);
        break;
      case 1:  // a raw ROS time
        h.stamp_s = v_.time_base.to_library(in.raw<std::uint32_t>(), in.raw<std::uint32_t>());
        break;
      case 2:  // any double (the facade's API, not only the node's)
        h.stamp_s = value(in, nominal);
        break;
      default:
        h.stamp_s = through_ros(v_.time_base, nominal + value(in, 0.0));
        break;
    }
    h.frame_id = frame_id(in, frame);
    return h;
  }
  std::string frame_id(Input& in, const std::string& nominal) {
    const rf::Frames& f = ctx_.frames;
    switch (in.byte() % 8u) {
      case 0:
        return nominal;
      case 1:
        return f.world;
      case 2:
        return f.uav_body;
      case 3:
        return f.camera;
      case 4:
        return f.usv_body;
      case 5:
        return f.pad;
      case 6:
        return "";
      default:
        return in.text();
    }
  }
  static bool bit(std::uint8_t mask, int i) { return (mask >> i) & 1u; }

  Verdict note(Verdict v, const char* what) {
    check_defined(v, what);
    if (v != Verdict::kAccepted && out_.accepted) {
      out_.accepted = false;
      out_.error = std::string("message ") + std::to_string(messages_) + " (" + what +
                   "): " + rf::to_string(v);
    }
    return v;
  }
  void same(Verdict stack, Verdict direct, const char* what) {
    if (stack != direct) {
      fail(std::string(what) + ": the Stack's verdict " + rf::to_string(stack) +
           " differs from the conversion's " + rf::to_string(direct));
    }
  }

  void odometry(Input& in, std::uint8_t mask) {
    rf::Odometry m = v_.odometry;
    m.header = header(in, bit(mask, 0), m.header.frame_id, 0.005);
    if (bit(mask, 1)) m.child_frame_id = frame_id(in, m.child_frame_id);
    if (bit(mask, 2)) m.position = vec3(in, m.position);
    if (bit(mask, 3)) m.orientation = quat(in, m.orientation);
    if (bit(mask, 4)) m.pose_covariance = covariance<6>(in, m.pose_covariance);
    if (bit(mask, 5)) m.linear_velocity = vec3(in, m.linear_velocity);
    if (bit(mask, 6)) m.angular_velocity = vec3(in, m.angular_velocity);
    if (bit(mask, 7)) m.twist_covariance = covariance<6>(in, m.twist_covariance);
    const Verdict v = note(stack_.add_uav_odometry(m, now_), "odometry");
    sensing::UavOdometry o;
    same(v, rf::detail::to_library(ctx_, m, now_, o), "odometry");
    if (v != Verdict::kAccepted) return;
    last_odometry_ = o;
    const rf::Odometry back = rf::detail::to_message(ctx_, o);
    sensing::UavOdometry o2;
    check_round_trip(back, m.header, ctx_.frames.world,
                     rf::detail::to_library(ctx_, back, now_, o2), "odometry");
    if (back.child_frame_id != ctx_.frames.uav_body) fail("odometry: round trip child frame");
  }

  void fix(Input& in, std::uint8_t mask) {
    rf::NavSatFix m = v_.fix;
    m.header = header(in, bit(mask, 0), m.header.frame_id, 0.05);
    if (bit(mask, 1)) m.status = static_cast<std::int8_t>(in.byte());  // NavSatStatus: int8
    if (bit(mask, 2)) m.latitude_deg = value(in, m.latitude_deg);
    if (bit(mask, 3)) m.longitude_deg = value(in, m.longitude_deg);
    if (bit(mask, 4)) m.altitude_m = value(in, m.altitude_m);
    if (bit(mask, 5)) m.position_covariance = covariance<3>(in, m.position_covariance);
    if (bit(mask, 6)) m.position_covariance_type = in.byte();  // uint8
    const Verdict v = note(stack_.add_usv_gnss(m, now_), "gnss fix");
    sensing::UsvGnssMeasurement g;
    same(v, rf::detail::to_library(ctx_, m, nullptr, now_, g), "gnss fix");
    if (v != Verdict::kAccepted) return;
    // The velocity of the same stamp, and back to messages (the simulator node's side).
    rf::TwistWithCovariance vel = v_.fix_velocity;
    vel.header.stamp_s = m.header.stamp_s;
    if (rf::detail::check_gnss_velocity(ctx_, vel, now_) == Verdict::kAccepted) {
      rf::detail::set_velocity(vel, g);
    }
    const rf::NavSatFix back = rf::detail::to_message(ctx_, g);
    sensing::UsvGnssMeasurement g2;
    check_round_trip(back, m.header, ctx_.frames.usv_body,
                     rf::detail::to_library(ctx_, back, nullptr, now_, g2), "gnss fix");
    if (g.has_velocity) {
      const rf::TwistWithCovariance vback = rf::detail::velocity_message(ctx_, g);
      check_round_trip(vback, m.header, ctx_.frames.world,
                       rf::detail::check_gnss_velocity(ctx_, vback, now_), "gnss velocity");
    }
  }

  void fix_velocity(Input& in, std::uint8_t mask) {
    rf::TwistWithCovariance m = v_.fix_velocity;
    m.header = header(in, bit(mask, 0), m.header.frame_id, 0.05);
    if (bit(mask, 1)) m.linear = vec3(in, m.linear);
    if (bit(mask, 2)) m.angular = vec3(in, m.angular);
    if (bit(mask, 3)) m.covariance = covariance<6>(in, m.covariance);
    const Verdict v = note(stack_.add_usv_gnss_velocity(m, now_), "gnss velocity");
    same(v, rf::detail::check_gnss_velocity(ctx_, m, now_), "gnss velocity");
  }

  void usv_imu(Input& in, std::uint8_t mask) {
    rf::Imu m = v_.usv_imu;
    m.header = header(in, bit(mask, 0), m.header.frame_id, 0.01);
    if (bit(mask, 1)) m.orientation = quat(in, m.orientation);
    if (bit(mask, 2)) m.orientation_covariance = covariance<3>(in, m.orientation_covariance);
    if (bit(mask, 3)) m.angular_velocity = vec3(in, m.angular_velocity);
    if (bit(mask, 4)) {
      m.angular_velocity_covariance = covariance<3>(in, m.angular_velocity_covariance);
    }
    if (bit(mask, 5)) m.linear_acceleration = vec3(in, m.linear_acceleration);
    if (bit(mask, 6)) {
      m.linear_acceleration_covariance = covariance<3>(in, m.linear_acceleration_covariance);
    }
    const Verdict v = note(stack_.add_usv_imu(m, now_), "usv imu");
    sensing::UsvImuMeasurement i;
    same(v, rf::detail::to_library(ctx_, m, now_, i), "usv imu");
    if (v != Verdict::kAccepted) return;
    const rf::Imu back = rf::detail::to_message(ctx_, i);
    sensing::UsvImuMeasurement i2;
    check_round_trip(back, m.header, ctx_.frames.usv_body,
                     rf::detail::to_library(ctx_, back, now_, i2), "usv imu");
  }

  rf::PoseWithCovariance pose(Input& in, std::uint8_t mask, rf::PoseWithCovariance m,
                              double latency_s) {
    m.header = header(in, bit(mask, 0), m.header.frame_id, latency_s);
    if (bit(mask, 1)) m.position = vec3(in, m.position);
    if (bit(mask, 2)) m.orientation = quat(in, m.orientation);
    if (bit(mask, 3)) m.covariance = covariance<6>(in, m.covariance);
    return m;
  }

  void apriltag(Input& in, std::uint8_t mask) {
    const rf::PoseWithCovariance m = pose(in, mask, v_.apriltag, 0.06);
    const Verdict v = note(stack_.add_apriltag(m, now_), "apriltag");
    same(v, rf::detail::check_apriltag(ctx_, m, now_), "apriltag");
    if (v != Verdict::kAccepted || !last_odometry_) return;
    // Placed in W with the newest odometry, as the Stack does at the next cycle.
    sensing::AprilTagMeasurement t;
    const Verdict placed = rf::detail::to_library(ctx_, m, *last_odometry_, now_, t);
    check_defined(placed, "apriltag in W");
    if (placed != Verdict::kAccepted) return;
    const rf::PoseWithCovariance back = rf::detail::to_message(ctx_, t);
    check_round_trip(back, m.header, ctx_.frames.camera,
                     rf::detail::check_apriltag(ctx_, back, now_), "apriltag");
  }

  void uvdar(Input& in, std::uint8_t mask) {
    const rf::PoseWithCovariance m = pose(in, mask, v_.uvdar, 0.04);
    const Verdict v = note(stack_.add_uvdar(m, now_), "uvdar");
    sensing::UvdarMeasurement u;
    same(v, rf::detail::to_library(ctx_, m, now_, u), "uvdar");
    if (v != Verdict::kAccepted) return;
    const rf::PoseWithCovariance back = rf::detail::to_message(ctx_, u);
    sensing::UvdarMeasurement u2;
    check_round_trip(back, m.header, ctx_.frames.world,
                     rf::detail::to_library(ctx_, back, now_, u2), "uvdar");
  }

  void range(Input& in, std::uint8_t mask) {
    rf::Range m = v_.range;
    m.header = header(in, bit(mask, 0), m.header.frame_id, 0.005);
    // sensor_msgs/Range's fields are float32.
    if (bit(mask, 1))
      m.min_range_m = static_cast<double>(single(in, static_cast<float>(m.min_range_m)));
    if (bit(mask, 2))
      m.max_range_m = static_cast<double>(single(in, static_cast<float>(m.max_range_m)));
    if (bit(mask, 3)) m.range_m = static_cast<double>(single(in, static_cast<float>(m.range_m)));
    const Verdict v = note(stack_.add_range(m, now_), "range");
    onboard::RangeReturn r;
    same(v, rf::detail::to_library(ctx_, m, now_, r), "range");
    if (v != Verdict::kAccepted) return;
    const rf::Range back = rf::detail::to_message(ctx_, r, m.min_range_m, m.max_range_m);
    onboard::RangeReturn r2;
    check_round_trip(back, m.header, ctx_.frames.uav_body,
                     rf::detail::to_library(ctx_, back, now_, r2), "range");
  }

  void uav_imu(Input& in, std::uint8_t mask) {
    rf::Imu m = v_.uav_imu;
    m.header = header(in, bit(mask, 0), m.header.frame_id, 0.002);
    if (bit(mask, 1)) m.orientation = quat(in, m.orientation);
    if (bit(mask, 2)) m.orientation_covariance = covariance<3>(in, m.orientation_covariance);
    if (bit(mask, 3)) m.angular_velocity = vec3(in, m.angular_velocity);
    if (bit(mask, 4)) {
      m.angular_velocity_covariance = covariance<3>(in, m.angular_velocity_covariance);
    }
    if (bit(mask, 5)) m.linear_acceleration = vec3(in, m.linear_acceleration);
    if (bit(mask, 6)) {
      m.linear_acceleration_covariance = covariance<3>(in, m.linear_acceleration_covariance);
    }
    const Verdict v = note(stack_.add_uav_imu(m, now_), "uav imu");
    same(v, rf::detail::check_uav_imu(ctx_, m, now_), "uav imu");
    if (v != Verdict::kAccepted) return;
    const rf::Imu back =
        rf::detail::uav_imu_message(ctx_, m.header.stamp_s, m.linear_acceleration.z);
    check_round_trip(back, m.header, ctx_.frames.uav_body,
                     rf::detail::check_uav_imu(ctx_, back, now_), "uav imu");
  }

  void thrust(Input& in, std::uint8_t mask) {
    const rf::Header h = header(in, bit(mask, 0), "", 0.002);
    const double f = bit(mask, 1) ? value(in, v_.hover_thrust_n) : v_.hover_thrust_n;
    note(stack_.add_thrust(h.stamp_s, f, now_), "thrust");
  }

  void cycle(Input& in, std::uint8_t mask) {
    ++cycles_;
    const bool landing_requested = !bit(mask, 0);
    const bool armed = !bit(mask, 1);
    double t = clock_ + period_;
    switch ((mask >> 2) % 4u) {
      case 0:
        break;
      case 1:  // any double, also NaN or backwards (the facade's API)
        t = clock_ + value(in, period_);
        break;
      case 2:  // a raw ROS time
        t = v_.time_base.to_library(in.raw<std::uint32_t>(), in.raw<std::uint32_t>());
        break;
      default:
        t = clock_ + static_cast<double>(in.raw<std::int8_t>()) * 1e-3;
        break;
    }
    // The node's clock is a ROS time; a time that cannot be one goes to the cycle as it is,
    // and the clock stays.
    std::int64_t sec = 0, nsec = 0;
    if (v_.time_base.to_ros(t, sec, nsec) && sec <= std::numeric_limits<std::uint32_t>::max()) {
      t = through_ros(v_.time_base, t);
      // Beyond max_clock_jump_s the Stack restarts instead of propagating.
      travelled_ += std::min(std::abs(t - clock_), v_.config.max_clock_jump_s);
      clock_ = t;
    }
    const rf::CycleResult& r = stack_.cycle(t, landing_requested, armed);
    if (r.status.empty() || r.state.empty() || r.phase.empty()) fail("cycle without a status");
    if (r.new_plan) {
      if (r.plan.empty()) fail("a new plan without samples");
      for (const rf::PlanPoint& p : r.plan) {
        if (!std::isfinite(p.t_s) || !finite(p.position) || !finite(p.velocity) ||
            !finite(p.acceleration) || !finite(p.euler) || !std::isfinite(p.heading)) {
          fail("a new plan with non-finite samples");
        }
      }
    }
    last_status_ = r.status;
    last_state_ = r.state;
    last_phase_ = r.phase;
    plans_ = r.plans;
    restarts_ = r.restarts;
    check_counts();
  }

  const Variant& v_;
  const rf::detail::Context& ctx_;
  rf::Stack stack_;
  Outcome& out_;
  double period_;
  double clock_ = 0.0;
  double now_ = 0.0;
  double travelled_ = 0.0;  ///< the clock's steps so far, either way, each up to the limit [s]
  int cycles_ = 0;
  int messages_ = 0;
  std::optional<sensing::UavOdometry> last_odometry_;
  std::string last_status_ = "none", last_state_ = "none", last_phase_ = "none";
  long plans_ = 0, restarts_ = 0;
};

}  // namespace

Outcome ros_messages(std::string_view input) {
  Input in(input);
  Outcome out{true, ""};
  Run run(variant(in.byte()), out);
  while (!in.done() && run.cycles() < kMaxCycles && run.messages() < kMaxMessages &&
         run.clock_travel_s() <= kMaxClockTravelS) {
    run.record(in);
  }
  run.check_counts();
  static const bool verbose = std::getenv("DECKLAND_FUZZ_VERBOSE") != nullptr;
  if (verbose) run.print_summary();
  return out;
}

}  // namespace deckland::fuzz
