// The UAV's attitude during Descent on a calm sea (issue 15, the Descent wobble). With the
// deck flat and nearly still, the UAV's tilt in Descent is what the loop adds by itself: the
// estimate's noise through the 50 Hz planner, and the odometry's through the SE(3) loop.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "deckland/sim/world.hpp"

namespace deckland::sim {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

/// Roll and pitch of the UAV in Descent, from 2 s after it starts (the first seconds are
/// the hand-over from Tracking's 7 m hold, a deliberate manoeuvre).
class DescentTilt final : public TraceSink {
 public:
  void row(const TraceRow& r) override {
    if (r.state != mission::State::kDescent) return;
    if (std::isnan(t_start_)) t_start_ = r.t_s;
    if (r.t_s < t_start_ + 2.0) return;
    roll_.push_back(r.uav.euler.x() * kRadToDeg);
    pitch_.push_back(r.uav.euler.y() * kRadToDeg);
  }
  static double stddev(const std::vector<double>& v) {
    double m = 0.0;
    for (double x : v) m += x;
    m /= static_cast<double>(v.size());
    double s = 0.0;
    for (double x : v) s += (x - m) * (x - m);
    return std::sqrt(s / static_cast<double>(v.size()));
  }
  double roll_std() const { return stddev(roll_); }
  double pitch_std() const { return stddev(pitch_); }
  std::size_t samples() const { return roll_.size(); }

 private:
  double t_start_ = std::nan("");
  std::vector<double> roll_, pitch_;
};

/// The paper's drift scenario on a flat sea (A = 0.01 m).
Scenario calm_drift() {
  Scenario s;
  s.waves.amplitude_m = 0.01;
  return s;
}

/// The models before issue 15: first-order odometry drift with a white 2 cm position part,
/// white boat acceleration.
Scenario calm_drift_old_models() {
  Scenario s = calm_drift();
  s.uav_odometry.drift_order = 1;
  s.uav_odometry.sigma_pos_white_m = 0.02;
  for (estimation::DofModelParams* d : {&s.estimator.model.surge, &s.estimator.model.sway}) {
    d->accel_noise_psd = 0.05;
    d->drift_accel_std = 0.0;
  }
  return s;
}

struct Tilt {
  double roll = 0.0, pitch = 0.0;
};

Tilt descent_tilt(const Scenario& s, std::uint64_t seed) {
  DescentTilt sink;
  const RunResult r = run_landing(s, seed, &sink);
  EXPECT_TRUE(r.success) << "seed " << seed << ": " << to_string(r.outcome);
  EXPECT_GT(sink.samples(), 100u) << "seed " << seed << ": too short a Descent";
  return {sink.roll_std(), sink.pitch_std()};
}

// Seeds 21-23: not those the estimator's drift acceleration was chosen on (11-16).
TEST(DescentAttitude, CalmSeaTiltIsBelowTheOldModels) {
  double now_sum = 0.0, old_sum = 0.0;
  for (std::uint64_t seed : {21u, 22u, 23u}) {
    const Tilt now = descent_tilt(calm_drift(), seed);
    const Tilt old = descent_tilt(calm_drift_old_models(), seed);
    std::printf("seed %llu: Descent tilt std roll/pitch %.2f/%.2f deg (old models %.2f/%.2f)\n",
                static_cast<unsigned long long>(seed), now.roll, now.pitch, old.roll, old.pitch);
    // Measured 2026-12-25, with the Descent's horizontal weight 3 + 27 e^(-2 d): 0.68/0.94,
    // 0.68/0.76, 0.96/0.87 deg (old models 1.58/1.80, 1.57/1.92, 1.75/1.91). With it at 30 and
    // no white odometry position part: 1.03/1.63, 1.14/1.29, 1.57/1.33; on 2026-12-22, with it:
    // 1.59/1.53, 1.77/1.25, 2.06/1.85. The bound is the measured worst with margin, a
    // regression bound, not the 0.5 deg target, which this does not reach yet.
    EXPECT_LT(now.roll, 1.3);
    EXPECT_LT(now.pitch, 1.3);
    now_sum += now.roll + now.pitch;
    old_sum += old.roll + old.pitch;
  }
  EXPECT_LT(now_sum, 0.65 * old_sum);  // measured 0.46
}

}  // namespace
}  // namespace deckland::sim
