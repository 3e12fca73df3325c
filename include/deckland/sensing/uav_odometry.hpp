#pragma once
/// @file
/// The UAV's own state estimate (the MRS/PX4 odometry used by its controller and to place the
/// relative visual measurements in W), with realistic error (DESIGN.md §8).
///
/// Error model: slowly varying Gauss-Markov drift (second order by default: smooth) + white
/// noise on position, velocity and attitude (left perturbation in W), white noise on the body
/// rate; the velocity error includes the position drift's rate. The constant absolute
/// offset of a GNSS-aided estimator (metres, common to everything the UAV does in its own
/// odometry frame) is not modelled by default: what matters for landing is the part that varies
/// over the seconds-minutes of an approach. Set pos_bias_* with a long tau to include it.

#include <cstdint>
#include <optional>
#include <random>

#include "deckland/sensing/measurements.hpp"
#include "deckland/sensing/noise.hpp"
#include "deckland/sensing/truth.hpp"
#include "deckland/sensing/usv_sensors.hpp"

namespace deckland::sensing {

struct UavOdometryParams {
  double rate_hz = 100.0;  ///< MRS UAV state estimation publishes odometry at 100 Hz
  /// Position: drift 0.15 m horizontal / 0.10 m vertical (tau 30 s). For scale: PX4 EKF2
  /// floors the GNSS position noise at EKF2_GPS_P_NOISE = 0.5 m (0.2 m with the F9P RTK the MRS
  /// docs recommend) and the barometer at EKF2_BARO_NOISE = 3.5 m; the wandering part over tens
  /// of seconds of a GNSS+IMU+rangefinder fusion is a fraction of that (estimate).
  ///
  /// No white part by default (it was 2 cm until 2026-12-25). An INS-aided estimate's output
  /// position is the integral of its output velocity: PX4 EKF2 propagates its output with the
  /// IMU from the fusion horizon to the present and blends the corrections in through a
  /// complementary filter of EKF2_TAU_POS = EKF2_TAU_VEL = 0.25 s (PX4 user guide, "ECL EKF").
  /// Its error then moves from one 10 ms sample to the next by the velocity error times 10 ms:
  /// 0.3 mm with the 3 cm/s below. A white 2 cm per sample moved it 2.8 cm (2.8 m/s as a
  /// velocity), and the UAV's position loop and the pad it places in its own frame (the tags)
  /// chased that roughness at 1 Hz (README "The Descent wobble").
  double sigma_pos_white_m = 0.0;
  BiasParams pos_bias_h = BiasParams::gauss_markov(0.15, 30.0);
  BiasParams pos_bias_v = BiasParams::gauss_markov(0.10, 30.0);
  /// Velocity: white 3 cm/s + drift 3 cm/s (tau 5 s) (estimate; EKF2_GPS_V_NOISE floor 0.3 m/s
  /// non-RTK, 0.2 m/s RTK, fused with the IMU at 250 Hz).
  double sigma_vel_white_mps = 0.03;
  BiasParams vel_bias = BiasParams::gauss_markov(0.03, 5.0);
  /// Attitude: white 0.1 deg, tilt drift 0.5 deg (tau 10 s), yaw drift 1.0 deg (tau 30 s): the
  /// same MEMS AHRS class as the USV's (NAV440: < 0.4 deg attitude, < 0.75-1 deg heading).
  double sigma_att_white_rad = 0.1 * kDegToRad;
  BiasParams tilt_bias = BiasParams::gauss_markov(0.5 * kDegToRad, 10.0);
  BiasParams yaw_bias = BiasParams::gauss_markov(1.0 * kDegToRad, 30.0);
  /// Body rate: filtered gyro, white 0.005 rad/s (BMI055 density 0.014 deg/s/sqrt(Hz) at a
  /// 100 Hz output is 0.0024 rad/s; doubled for vibration).
  double sigma_rate_white_radps = 0.005;
  /// Order of the drifts above (position, velocity, attitude), with the same sigma and tau
  /// either way. 2 (default): second-order Gauss-Markov (noise.hpp, SmoothGaussMarkov), whose
  /// path is smooth as the output of an estimator that integrates the IMU is, and the
  /// position drift's rate is part of the velocity error (the odometry's position and
  /// velocity then agree, as an INS-aided estimate's do). 1: first-order, the model before
  /// 2026-12: its drift moves as a random walk at short lags (0.15 m over 30 s moves 3.9 mm
  /// per 10 ms sample, as if the position had a white 0.39 m/s velocity error, 9x the
  /// 0.042 m/s velocity error it reports), and the UAV's position loop chased that roughness at 1
  /// Hz.
  int drift_order = 2;
  LatencyParams latency{0.005, 0.010, 0.003};    ///< estimator output latency (estimate)
  BurstLossParams dropout{0.0, 1.0, kInf, 0.0};  ///< none by default
};

class UavOdometryModel {
 public:
  /// @throws std::invalid_argument on invalid parameters.
  UavOdometryModel(const UavOdometryParams& params, std::uint64_t seed, double t0_s = 0.0);

  /// `uav` is the truth of the UAV body frame C.
  std::optional<UavOdometry> step(double t_s, const BodyTruth& uav);

  const UavOdometryParams& params() const { return params_; }

 private:
  UavOdometryParams params_;
  std::mt19937_64 rng_;
  SampleClock clock_;
  BurstLossProcess dropout_;
  Drift pos_bias_[3];
  Drift vel_bias_[3];
  Drift att_bias_[3];
  double t_last_s_;
  std::uint32_t seq_ = 0;
  std::normal_distribution<double> n01_{0.0, 1.0};
};

}  // namespace deckland::sensing
