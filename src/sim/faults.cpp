/// @file
/// The injected faults (faults.hpp).
#include "deckland/sim/faults.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace deckland::sim {

namespace {

constexpr std::array<std::string_view, kFaultTypeCount> kNames{
    "gnss_outage",   "gnss_jump",        "link_outage",  "link_latency",
    "tag_occlusion", "visual_occlusion", "tag_outliers", "usv_imu_frozen",
    "usv_imu_nan",   "odometry_jump",    "wind",         "rotor_weak",
    "boat_turn"};

[[noreturn]] void fail(std::string_view key, const std::string& what) {
  throw std::invalid_argument(std::string(key) + "." + what);
}

}  // namespace

std::string_view to_string(FaultType t) {
  return kNames[static_cast<std::size_t>(t)];
}

std::optional<FaultType> fault_type_from_string(std::string_view name) {
  for (std::size_t i = 0; i < kNames.size(); ++i) {
    if (kNames[i] == name) return static_cast<FaultType>(i);
  }
  return std::nullopt;
}

MagnitudeRange magnitude_range(FaultType t) {
  // The defaults are issue #16's: a 5 m multipath step, a 0.5 s latency spike, outliers 2 m
  // off, a 0.5 m odometry reset, 8 m/s of wind, a rotor at 80 %, a 45 deg turn.
  switch (t) {
    case FaultType::kGnssJump:
      return {true, 1e-3, 1000.0, 5.0, "m"};
    case FaultType::kLinkLatency:
      return {true, 1e-3, 60.0, 0.5, "s"};
    case FaultType::kTagOutliers:
      return {true, 1e-3, 100.0, 2.0, "m"};
    case FaultType::kOdometryJump:
      return {true, 1e-3, 100.0, 0.5, "m"};
    case FaultType::kWind:
      return {true, 0.0, 40.0, 8.0, "m/s"};
    case FaultType::kRotorWeak:
      return {true, 0.0, 1.0, 0.8, "of the rotor's thrust"};
    case FaultType::kBoatTurn:
      return {true, -std::numbers::pi, std::numbers::pi, std::numbers::pi / 4.0, "rad"};
    default:
      return {};
  }
}

double FaultSpec::effective_magnitude() const {
  return std::isnan(magnitude) ? magnitude_range(type).default_value : magnitude;
}

void FaultSpec::validate(std::string_view key) const {
  if (!std::isfinite(start_s) || start_s < 0.0) fail(key, "start_s must be finite and >= 0");
  if (!(duration_s > 0.0)) fail(key, "duration_s must be > 0 (infinite: to the end)");
  const MagnitudeRange r = magnitude_range(type);
  if (!std::isnan(magnitude)) {
    if (!r.used) {
      fail(key, "magnitude: " + std::string(to_string(type)) + " has no magnitude");
    }
    if (!(magnitude >= r.lo && magnitude <= r.hi)) {
      fail(key, "magnitude: expected a number in [" + std::to_string(r.lo) + ", " +
                    std::to_string(r.hi) + "] " + r.unit + ", got " + std::to_string(magnitude));
    }
  }
  if (!(probability >= 0.0 && probability <= 1.0)) fail(key, "probability must be in [0, 1]");
  if (!std::isnan(direction_rad) && !std::isfinite(direction_rad)) {
    fail(key, "direction must be finite");
  }
  if (!(gust_std_mps >= 0.0 && gust_std_mps <= 20.0)) fail(key, "gust_std_mps must be in [0, 20]");
  if (rotor < 0 || rotor > 3) fail(key, "rotor must be 0, 1, 2 or 3");
}

FaultInjector::FaultInjector(const std::vector<FaultSpec>& specs, std::uint64_t seed)
    : specs_(specs), rng_(seed) {
  if (specs_.size() > static_cast<std::size_t>(kMaxFaults)) {
    throw std::invalid_argument("faults: at most " + std::to_string(kMaxFaults) + " faults, got " +
                                std::to_string(specs_.size()));
  }
  records_.resize(specs_.size());
  direction_w_.resize(specs_.size());
  turn_done_.assign(specs_.size(), false);
  winds_.reserve(specs_.size());
  for (std::size_t i = 0; i < specs_.size(); ++i) {
    const FaultSpec& f = specs_[i];
    f.validate("faults[" + std::to_string(i) + "]");
    FaultRecord& r = records_[i];
    r.type = f.type;
    if (!f.on_state) {
      r.started = true;
      r.t_start_s = f.start_s;
      r.t_end_s = f.start_s + f.duration_s;
    }
    // Drawn for every fault, in order, whether it uses them or not: a fault's randomness
    // does not depend on the types before it.
    const double drawn = 2.0 * std::numbers::pi * rng_.uniform();
    const double a = std::isnan(f.direction_rad) ? drawn : f.direction_rad;
    direction_w_[i] = Eigen::Vector3d(std::cos(a), std::sin(a), 0.0);
    WindParams w;
    w.enabled = f.type == FaultType::kWind;
    w.mean_w = f.effective_magnitude() * direction_w_[i];
    w.gust_std_mps = Eigen::Vector3d(f.gust_std_mps, f.gust_std_mps, f.gust_std_mps / 3.0);
    if (!w.enabled) w.mean_w.setZero();
    winds_.emplace_back(w, seed + 0x5851F42D4C957F2DULL * (i + 1));
  }
}

void FaultInjector::update(double t_s, mission::State state) {
  if (last_state_ && *last_state_ == state) return;
  last_state_ = state;
  for (std::size_t i = 0; i < specs_.size(); ++i) {
    const FaultSpec& f = specs_[i];
    FaultRecord& r = records_[i];
    if (r.started || !f.on_state || *f.on_state != state) continue;
    r.started = true;
    r.t_start_s = t_s + f.start_s;
    r.t_end_s = r.t_start_s + f.duration_s;
  }
}

bool FaultInjector::is_active(std::size_t i, double t_s) const {
  const FaultRecord& r = records_[i];
  return r.started && t_s >= r.t_start_s && t_s < r.t_end_s;
}

bool FaultInjector::any_active(FaultType type, double t_s) const {
  for (std::size_t i = 0; i < specs_.size(); ++i) {
    if (specs_[i].type == type && is_active(i, t_s)) return true;
  }
  return false;
}

FaultMask FaultInjector::active(double t_s) const {
  FaultMask m = 0;
  for (std::size_t i = 0; i < specs_.size(); ++i) {
    if (is_active(i, t_s)) m |= FaultMask{1} << i;
  }
  return m;
}

Eigen::Vector3d FaultInjector::offset(FaultType type, double t_s) const {
  Eigen::Vector3d d = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < specs_.size(); ++i) {
    if (specs_[i].type == type && is_active(i, t_s)) {
      d += specs_[i].effective_magnitude() * direction_w_[i];
    }
  }
  return d;
}

bool FaultInjector::apply(sensing::UsvGnssMeasurement& m) {
  if (specs_.empty()) return true;
  if (any_active(FaultType::kGnssOutage, m.t_meas)) return false;
  m.p_w_antenna += offset(FaultType::kGnssJump, m.t_meas);
  return true;
}

bool FaultInjector::apply(sensing::UsvImuMeasurement& m) {
  if (specs_.empty()) return true;
  if (any_active(FaultType::kUsvImuFrozen, m.t_meas)) {
    if (!have_imu_last_) return false;  // frozen before its first sample: nothing to repeat
    const double t_meas = m.t_meas, t_arrival = m.t_arrival;
    const std::uint32_t seq = m.seq;
    m = imu_last_;
    m.t_meas = t_meas;
    m.t_arrival = t_arrival;
    m.seq = seq;
    return true;
  }
  imu_last_ = m;
  have_imu_last_ = true;
  if (any_active(FaultType::kUsvImuNan, m.t_meas)) {
    const double nan = kFaultNaN;
    m.euler_w_b.setConstant(nan);
    m.q_w_b = Eigen::Quaterniond(nan, nan, nan, nan);
    m.omega_b.setConstant(nan);
    m.f_b.setConstant(nan);
  }
  return true;
}

bool FaultInjector::link_down(double t_send_s) const {
  return !specs_.empty() && any_active(FaultType::kLinkOutage, t_send_s);
}

double FaultInjector::extra_latency_s(double t_send_s) const {
  double extra = 0.0;
  for (std::size_t i = 0; i < specs_.size(); ++i) {
    if (specs_[i].type == FaultType::kLinkLatency && is_active(i, t_send_s)) {
      extra += specs_[i].effective_magnitude();
    }
  }
  return extra;
}

std::optional<double> FaultInjector::boat_turn_due(double t_boat_s) {
  for (std::size_t i = 0; i < specs_.size(); ++i) {
    if (specs_[i].type != FaultType::kBoatTurn || turn_done_[i]) continue;
    const FaultRecord& r = records_[i];
    if (r.started && t_boat_s >= r.t_start_s) {
      turn_done_[i] = true;
      return specs_[i].effective_magnitude();
    }
  }
  return std::nullopt;
}

void FaultInjector::apply(sensing::UavOdometry& m) const {
  if (specs_.empty() || !m.valid) return;
  m.p_w_c += offset(FaultType::kOdometryJump, m.t_meas);
}

bool FaultInjector::apply(sensing::AprilTagMeasurement& m) {
  if (specs_.empty()) return true;
  if (any_active(FaultType::kTagOcclusion, m.t_meas) ||
      any_active(FaultType::kVisualOcclusion, m.t_meas)) {
    return false;
  }
  for (std::size_t i = 0; i < specs_.size(); ++i) {
    const FaultSpec& f = specs_[i];
    if (f.type != FaultType::kTagOutliers || !is_active(i, m.t_meas)) continue;
    const double u = rng_.uniform();  // drawn for every detection: the stream stays aligned
    const double a = 2.0 * std::numbers::pi * rng_.uniform();
    if (u >= f.probability) continue;
    // A false detection (another tag-like pattern, a reflection) `magnitude` m off in a
    // random horizontal direction: the pose in K moves with it, so the composed W pose and
    // the camera-frame pose stay one detection.
    const Eigen::Vector3d d_w =
        f.effective_magnitude() * Eigen::Vector3d(std::cos(a), std::sin(a), 0);
    const Eigen::Matrix3d R_w_k = m.R_w_pad * m.R_k_pad.transpose();
    m.p_w_pad += d_w;
    m.p_k_pad += R_w_k.transpose() * d_w;
  }
  return true;
}

bool FaultInjector::apply(sensing::UvdarMeasurement& m) const {
  return specs_.empty() || !any_active(FaultType::kVisualOcclusion, m.t_meas);
}

Eigen::Vector3d FaultInjector::step_wind(double t_s, double dt_s) {
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < specs_.size(); ++i) {
    if (specs_[i].type != FaultType::kWind || !is_active(i, t_s)) continue;
    winds_[i].step(dt_s);
    v += winds_[i].velocity_w();
  }
  return v;
}

Eigen::Vector4d FaultInjector::rotor_thrust_scale(double t_s) const {
  Eigen::Vector4d s = Eigen::Vector4d::Ones();
  for (std::size_t i = 0; i < specs_.size(); ++i) {
    if (specs_[i].type == FaultType::kRotorWeak && is_active(i, t_s)) {
      s[specs_[i].rotor] *= specs_[i].effective_magnitude();
    }
  }
  return s;
}

}  // namespace deckland::sim
