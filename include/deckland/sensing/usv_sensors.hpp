#pragma once
/// @file
/// Sensors on the USV (DESIGN.md §8, paper §5.2): its GNSS receiver and its IMU/AHRS. Their
/// samples are sent to the UAV over the RadioLink (comm_link.hpp); t_arrival here is the time
/// the boat's computer has the sample (receiver/AHRS output latency), the link adds its own.
///
/// Usage: call step(t, truth) every simulation step; it returns a measurement when one is due
/// (valid or not, see MeasurementStatus) and nullopt otherwise. Deterministic given the seed.

#include <cstdint>
#include <optional>
#include <random>

#include "deckland/sensing/measurements.hpp"
#include "deckland/sensing/noise.hpp"
#include "deckland/sensing/truth.hpp"

namespace deckland::sensing {

inline constexpr double kDegToRad = 0.017453292519943295;

/// GNSS on the USV. Default: a u-blox ZED-F9P-class receiver in standalone (no RTK) mode.
/// Error = slowly varying Gauss-Markov bias (atmosphere, multipath, orbit/clock errors) + white
/// noise, per axis of W. The reported covariance is the total (white + steady-state bias), as a
/// receiver's hAcc/vAcc estimate reports total accuracy; the split is in these parameters.
struct UsvGnssParams {
  /// 5 Hz. u-blox M8 max navigation rate is 10 Hz with GPS+GLONASS (MAX/NEO-M8 datasheets,
  /// UBX-15031086); 5 Hz is a common multi-constellation setting.
  double rate_hz = 5.0;
  /// Horizontal: total per-axis std sqrt(0.4^2 + 1.0^2) = 1.08 m, i.e. CEP = 1.1774 sigma =
  /// 1.27 m, matching the ZED-F9P standalone PVT spec of 1.5 m CEP (u-blox ZED-F9P data sheet,
  /// UBX-17051259); a NEO-M8N is worse (2.5 m CEP, UBX-15031086).
  double sigma_white_h_m = 0.4;  ///< white part, per horizontal axis [m]
  BiasParams bias_h = BiasParams::gauss_markov(1.0, 120.0);  ///< slow part, per axis [m], [s]
  /// Vertical: total std sqrt(0.8^2 + 2.5^2) = 2.6 m with a 300 s correlation time. Receivers do
  /// not specify vertical accuracy; it is typically 1.5-2.5x the horizontal (VDOP > HDOP). The
  /// paper (§2) notes GNSS "is not sufficient ... mainly for the altitude estimation".
  double sigma_white_v_m = 0.8;
  BiasParams bias_v = BiasParams::gauss_markov(2.5, 300.0);
  /// Doppler velocity: 0.05 m/s is the u-blox M8 datasheet velocity accuracy (50 % @ 30 m/s);
  /// we use 0.1 m/s horizontal, 0.15 m/s vertical (1-sigma, on a rocking boat).
  bool output_velocity = true;
  double sigma_vel_h_mps = 0.1;
  double sigma_vel_v_mps = 0.15;
  /// Antenna position in B (lever arm) [m]; zero puts it at the CoG.
  Eigen::Vector3d r_b_antenna = Eigen::Vector3d::Zero();
  /// Receiver output latency (measurement epoch -> message on the boat's computer): u-blox
  /// NAV-PVT is output some tens of ms after the epoch. Min 20, mean 50, std 10 ms (estimate).
  LatencyParams latency{0.020, 0.050, 0.010};
  /// Fix loss: 1 % random plus outages of mean 2 s every 300 s (estimate).
  BurstLossParams dropout{0.01, 1.0, 300.0, 2.0};
};

class UsvGnss {
 public:
  /// @throws std::invalid_argument on invalid parameters.
  UsvGnss(const UsvGnssParams& params, std::uint64_t seed, double t0_s = 0.0);

  /// `usv` is the truth of frame B (p_w = CoG, R_w_x = R_w_b, v_w, omega_x = omega_b).
  std::optional<UsvGnssMeasurement> step(double t_s, const BodyTruth& usv);
  /// Whether step(t_s, .) takes a sample (the caller may skip computing the truth otherwise).
  bool due(double t_s) const { return clock_.is_due(t_s); }

  const UsvGnssParams& params() const { return params_; }
  /// Current bias in W [m] (for tests and diagnostics; the estimator must not use it).
  Eigen::Vector3d bias_w() const;

 private:
  UsvGnssParams params_;
  std::mt19937_64 rng_;
  SampleClock clock_;
  BurstLossProcess dropout_;
  GaussMarkov bias_[3];
  double t_last_s_;
  double t0_s_;
  std::uint32_t seq_ = 0;
  std::normal_distribution<double> n01_{0.0, 1.0};
};

/// IMU / AHRS on the USV: attitude (the AHRS filter output), body rate and specific force.
/// Default: a Pixhawk-class MEMS IMU (Bosch BMI055 / TDK ICM-206xx) running an AHRS filter.
struct UsvImuParams {
  /// 50 Hz output over the link (VN-100/Pixhawk IMUs run at 100s of Hz; the boat unit
  /// decimates for the Wi-Fi link; brief: 50-100 Hz).
  double rate_hz = 50.0;
  /// Attitude error, left perturbation in W: slowly varying part (AHRS filter error driven by
  /// wave-induced accelerations and magnetic disturbance) + white part.
  /// Roll/pitch 0.5 deg, yaw 1.5 deg steady state: a MEMS GPS-aided AHRS is specified at
  /// < 0.4 deg attitude and < 0.75-1.0 deg rms heading (Moog Crossbow NAV440 datasheet); on a
  /// small boat with motors and steel nearby the dynamic error is larger.
  double sigma_att_white_rad = 0.1 * kDegToRad;
  BiasParams att_tilt_bias = BiasParams::gauss_markov(0.5 * kDegToRad, 20.0);
  BiasParams att_yaw_bias = BiasParams::gauss_markov(1.5 * kDegToRad, 60.0);
  /// Gyro white noise density 0.014 deg/s/sqrt(Hz) (Bosch BMI055, a Pixhawk 4 IMU; the
  /// ICM-20602 is 0.004). Discrete std = density * sqrt(rate) (sample = average over 1/rate).
  double gyro_noise_density = 0.014 * kDegToRad;  ///< [rad/s/sqrt(Hz)]
  /// Gyro bias after the AHRS's online calibration: turn-on residual 1e-3 rad/s (0.06 deg/s;
  /// the raw zero-rate offset is +-1 deg/s typ, BMI055) and random walk 4e-5 rad/s/sqrt(s)
  /// (in-run bias stability of order 10 deg/h, NAV440 datasheet).
  BiasParams gyro_bias = BiasParams::random_walk(1e-3, 4e-5);
  /// Accelerometer: 150 ug/sqrt(Hz) (BMI055/BMI160), bias residual 0.05 m/s^2 plus random walk.
  bool output_specific_force = true;
  double accel_noise_density = 150e-6 * 9.81;  ///< [m/s^2/sqrt(Hz)]
  BiasParams accel_bias = BiasParams::random_walk(0.05, 1e-3);
  double gravity_mps2 = 9.81;
  /// AHRS output latency: min 2, mean 5, std 2 ms (estimate for a serial AHRS).
  LatencyParams latency{0.002, 0.005, 0.002};
  /// 0.1 % random sample loss (serial framing errors), no bursts (estimate).
  BurstLossParams dropout{0.001, 1.0, kInf, 0.0};
};

class UsvImu {
 public:
  /// @throws std::invalid_argument on invalid parameters.
  UsvImu(const UsvImuParams& params, std::uint64_t seed, double t0_s = 0.0);

  /// `usv` is the truth of frame B. a_w optional: NaN gives has_specific_force = false.
  std::optional<UsvImuMeasurement> step(double t_s, const BodyTruth& usv);
  /// Whether step(t_s, .) takes a sample (the caller may skip computing the truth otherwise).
  bool due(double t_s) const { return clock_.is_due(t_s); }

  const UsvImuParams& params() const { return params_; }
  Eigen::Vector3d gyro_bias_b() const;  ///< current gyro bias (diagnostics/tests)
  Eigen::Vector3d attitude_bias_w() const;

 private:
  UsvImuParams params_;
  std::mt19937_64 rng_;
  SampleClock clock_;
  BurstLossProcess dropout_;
  GaussMarkov att_bias_[3];
  GaussMarkov gyro_bias_[3];
  GaussMarkov accel_bias_[3];
  double t_last_s_;
  std::uint32_t seq_ = 0;
  std::normal_distribution<double> n01_{0.0, 1.0};
};

}  // namespace deckland::sensing
