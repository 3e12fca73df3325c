/// @file
/// The on-board stack behind deckland_node (facade.hpp): the scenario's pilot, the message
/// queues it is fed from at each cycle, and the cycle's result in plain types.
#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <memory>
#include <stdexcept>
#include <utility>

#include "convert.hpp"
#include "deckland/app/scenario_loader.hpp"
#include "deckland/mpc/landing_mpc.hpp"
#include "deckland/onboard/pilot.hpp"
#include "deckland/sim/pilot_setup.hpp"
#include "facade_support.hpp"

namespace deckland::ros_facade {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

struct Stack::Impl {
  Config config;
  app::LoadedScenario loaded;
  detail::Context context;
  std::unique_ptr<onboard::Pilot> pilot;
  std::array<long, kVerdictCount> counts{};
  CycleResult result;

  // The queues of the next cycle (applied in a fixed order, facade.hpp).
  std::vector<sensing::UavOdometry> odometry;
  std::vector<onboard::RangeReturn> ranges;
  std::vector<Imu> uav_imu;
  std::vector<sensing::UsvGnssMeasurement> fixes;  ///< converted, without their velocity
  std::vector<TwistWithCovariance> velocities;
  std::vector<sensing::UsvImuMeasurement> usv_imu;
  std::vector<std::pair<PoseWithCovariance, double>> tags;  ///< with the clock at arrival
  std::vector<sensing::UvdarMeasurement> uvdar;
  /// The newest odometry samples by stamp (the cameras' exposure times look them up) and
  /// the commanded thrust's history (the touchdown samples pair with it).
  std::deque<sensing::UavOdometry> odometry_history;
  std::deque<std::pair<double, double>> thrust_history;
  static constexpr std::size_t kHistory = 256;

  /// The clock of the last cycle the pilot took (NaN before the first), and the restarts.
  double t_last_cycle = kNaN;
  long restarts = 0;

  explicit Impl(const Config& c)
      : config(c), loaded(detail::load(c)), context(detail::context(c, loaded.scenario)) {
    try {
      pilot = sim::make_pilot(loaded.scenario);
    } catch (const std::exception& e) {
      throw std::runtime_error(c.scenario_path + ": " + e.what());
    }
    result.plan.reserve(mpc::kHorizon);
    result.deck_prediction.reserve(planner::kPredictionSamples);
  }

  /// A fresh pilot (make_pilot took this scenario at construction, so it does not throw
  /// now), empty queues and histories.
  void restart() {
    pilot = sim::make_pilot(loaded.scenario);
    odometry.clear();
    ranges.clear();
    uav_imu.clear();
    fixes.clear();
    velocities.clear();
    usv_imu.clear();
    tags.clear();
    uvdar.clear();
    odometry_history.clear();
    thrust_history.clear();
    t_last_cycle = kNaN;
    ++restarts;
  }

  Verdict count(Verdict v) {
    ++counts[static_cast<std::size_t>(v)];
    return v;
  }
  void count_add(onboard::AddStatus s) {
    if (s == onboard::AddStatus::kRejected) ++counts[static_cast<std::size_t>(Verdict::kRejected)];
    if (s == onboard::AddStatus::kUnused) ++counts[static_cast<std::size_t>(Verdict::kUnused)];
  }

  const sensing::UavOdometry* odometry_at(double t_s) const {
    const sensing::UavOdometry* best = nullptr;
    for (const sensing::UavOdometry& o : odometry_history) {
      if (o.t_meas <= t_s + 1e-9 && (best == nullptr || o.t_meas >= best->t_meas)) best = &o;
    }
    return best;
  }
  double thrust_at(double t_s) const {
    double best_t = -std::numeric_limits<double>::infinity();
    double thrust = kNaN;
    for (const auto& [ts, f] : thrust_history) {
      if (ts <= t_s + 1e-9 && ts >= best_t) {
        best_t = ts;
        thrust = f;
      }
    }
    return thrust;
  }

  void apply_queues() {
    for (const sensing::UavOdometry& o : odometry) {
      count_add(pilot->add(o));
      odometry_history.push_back(o);
      if (odometry_history.size() > kHistory) odometry_history.pop_front();
    }
    odometry.clear();
    // Range returns and IMU samples in stamp order (a range before an IMU sample of the
    // same stamp): each touchdown sample sees the newest range, as on the vehicle.
    std::stable_sort(ranges.begin(), ranges.end(),
                     [](const auto& a, const auto& b) { return a.t_s < b.t_s; });
    std::stable_sort(uav_imu.begin(), uav_imu.end(), [](const Imu& a, const Imu& b) {
      return a.header.stamp_s < b.header.stamp_s;
    });
    std::size_t ir = 0;
    for (const Imu& imu : uav_imu) {
      while (ir < ranges.size() && ranges[ir].t_s <= imu.header.stamp_s + 1e-9) {
        count_add(pilot->add(ranges[ir++]));
      }
      onboard::TouchdownSample s;
      s.t_s = imu.header.stamp_s;
      s.thrust_cmd_n = thrust_at(s.t_s);
      s.specific_force_z_mps2 = imu.linear_acceleration.z;
      if (std::isfinite(s.thrust_cmd_n)) pilot->add(s);
    }
    for (; ir < ranges.size(); ++ir) count_add(pilot->add(ranges[ir]));
    ranges.clear();
    uav_imu.clear();
    for (sensing::UsvGnssMeasurement& m : fixes) {
      for (const TwistWithCovariance& v : velocities) {
        if (std::abs(v.header.stamp_s - m.t_meas) < 1e-6) detail::set_velocity(v, m);
      }
      count_add(pilot->add(m));
    }
    fixes.clear();
    velocities.clear();
    for (const sensing::UsvImuMeasurement& m : usv_imu) count_add(pilot->add(m));
    usv_imu.clear();
    for (const auto& [p, now] : tags) {
      const sensing::UavOdometry* odom = odometry_at(p.header.stamp_s);
      sensing::AprilTagMeasurement m;
      const Verdict v =
          odom != nullptr ? detail::to_library(context, p, *odom, now, m) : Verdict::kNoOdometry;
      if (v == Verdict::kAccepted) {
        count_add(pilot->add(m));
      } else {
        count(v);
      }
    }
    tags.clear();
    for (const sensing::UvdarMeasurement& m : uvdar) count_add(pilot->add(m));
    uvdar.clear();
  }
};

Stack::Stack(const Config& config) : impl_(std::make_unique<Impl>(config)) {}
Stack::~Stack() = default;

Verdict Stack::add_uav_odometry(const Odometry& m, double now_s) {
  sensing::UavOdometry o;
  const Verdict v = impl_->count(detail::to_library(impl_->context, m, now_s, o));
  if (v == Verdict::kAccepted) impl_->odometry.push_back(o);
  return v;
}

Verdict Stack::add_usv_gnss(const NavSatFix& m, double now_s) {
  sensing::UsvGnssMeasurement g;
  const Verdict v = impl_->count(detail::to_library(impl_->context, m, nullptr, now_s, g));
  if (v == Verdict::kAccepted) impl_->fixes.push_back(g);
  return v;
}

Verdict Stack::add_usv_gnss_velocity(const TwistWithCovariance& m, double now_s) {
  const Verdict v = impl_->count(detail::check_gnss_velocity(impl_->context, m, now_s));
  if (v == Verdict::kAccepted) impl_->velocities.push_back(m);
  return v;
}

Verdict Stack::add_usv_imu(const Imu& m, double now_s) {
  sensing::UsvImuMeasurement i;
  const Verdict v = impl_->count(detail::to_library(impl_->context, m, now_s, i));
  if (v == Verdict::kAccepted) impl_->usv_imu.push_back(i);
  return v;
}

Verdict Stack::add_apriltag(const PoseWithCovariance& m, double now_s) {
  const Verdict v = impl_->count(detail::check_apriltag(impl_->context, m, now_s));
  if (v == Verdict::kAccepted) impl_->tags.emplace_back(m, now_s);
  return v;
}

Verdict Stack::add_uvdar(const PoseWithCovariance& m, double now_s) {
  sensing::UvdarMeasurement u;
  const Verdict v = impl_->count(detail::to_library(impl_->context, m, now_s, u));
  if (v == Verdict::kAccepted) impl_->uvdar.push_back(u);
  return v;
}

Verdict Stack::add_range(const Range& m, double now_s) {
  onboard::RangeReturn r;
  const Verdict v = impl_->count(detail::to_library(impl_->context, m, now_s, r));
  if (v == Verdict::kAccepted) impl_->ranges.push_back(r);
  return v;
}

Verdict Stack::add_uav_imu(const Imu& m, double now_s) {
  const Verdict v = impl_->count(detail::check_uav_imu(impl_->context, m, now_s));
  if (v == Verdict::kAccepted) impl_->uav_imu.push_back(m);
  return v;
}

Verdict Stack::add_thrust(double stamp_s, double thrust_n, double now_s) {
  Verdict v = detail::check_stamp(impl_->context, stamp_s, now_s);
  if (v == Verdict::kAccepted && !(std::isfinite(thrust_n) && thrust_n >= 0.0)) {
    v = std::isfinite(thrust_n) ? Verdict::kInvalid : Verdict::kNonFinite;
  }
  impl_->count(v);
  if (v == Verdict::kAccepted) {
    impl_->thrust_history.emplace_back(stamp_s, thrust_n);
    if (impl_->thrust_history.size() > Impl::kHistory) impl_->thrust_history.pop_front();
  }
  return v;
}

const CycleResult& Stack::cycle(double t_s, bool landing_requested, bool armed) {
  Impl& s = *impl_;
  const bool restart = std::isfinite(t_s) && std::isfinite(s.t_last_cycle) &&
                       std::abs(t_s - s.t_last_cycle) > s.config.max_clock_jump_s;
  if (restart) s.restart();
  // As the pilot takes a time: finite and not before its last.
  if (std::isfinite(t_s) && !(t_s < s.t_last_cycle)) s.t_last_cycle = t_s;
  s.apply_queues();
  onboard::CycleInput in;
  in.t_s = t_s;
  in.landing_requested = landing_requested;
  in.armed = armed;
  const onboard::CycleOutput& out = s.pilot->cycle(in);
  detail::fill(*s.pilot, out, s.result);
  s.result.restarted = restart;
  s.result.restarts = s.restarts;
  return s.result;
}

double Stack::cycle_rate_hz() const {
  return impl_->pilot->params().cycle_rate_hz;
}
std::string Stack::method() const {
  return std::string(sim::to_string(impl_->loaded.scenario.method));
}
const Frames& Stack::frames() const {
  return impl_->context.frames;
}
std::array<long, kVerdictCount> Stack::verdict_counts() const {
  return impl_->counts;
}

}  // namespace deckland::ros_facade
