#pragma once
/// @file
/// Measurement types produced by the sensor models (DESIGN.md §8, paper §5.2) and
/// consumed by the USV estimator. Plain structs with fixed-size Eigen members.
///
/// Frames (DESIGN.md §2): W world ENU z up; B the USV body (FLU) at its CoG;
/// P the landing pad (FLU, fixed in B at the deck centre; the 1 m AprilTag is
/// centred on it with its axes aligned to P); C the UAV body (FLU); K a camera
/// optical frame (x right, y down, z along the optical axis, as OpenCV/AprilTag).
///
/// Common fields of every measurement:
///  - t_meas:    time of validity of the value (when the photons/samples were taken) [s]
///  - t_arrival: time the value is available to the UAV's estimator (after sensor
///               processing latency and, for USV data, the radio link) [s]
///  - valid:     false when the sensor produced a sample slot but no usable value
///               (dropout, target not visible, NaN input); the value fields are then NaN
///  - status:    why (kOk when valid)
///  - seq:       per-sensor sample counter, increments for every due sample (valid or not)
///  - cov_*:     the NOMINAL covariance, what a real driver would report, not the realised
///               error. GNSS reports its total accuracy (white + steady-state bias, like a
///               receiver's hAcc/vAcc); the visual detectors report their noise model and do not
///               know their own calibration errors; see each model's parameters for the split.
///
/// Rotation-error convention for every covariance over a rotation: the measured rotation
/// is R_meas = Exp(dtheta) * R_true (a LEFT perturbation, dtheta expressed in the frame
/// named first, e.g. W for R_w_pad, K for R_k_pad). Pose covariances are 6x6 over
/// [dp; dtheta] in that order.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <limits>

namespace deckland::sensing {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

using Matrix6d = Eigen::Matrix<double, 6, 6>;

/// Why a due sample is (in)valid.
enum class MeasurementStatus : std::uint8_t {
  kOk = 0,
  kDropout,       ///< random or burst loss inside the sensor / detector
  kInvalidInput,  ///< ground truth (or UAV odometry) contained NaN/Inf
  kOutOfFov,      ///< target (whole tag / LED constellation) not inside the field of view
  kOutOfRange,    ///< target closer than the minimum or farther than the maximum range
  kTooSmall,      ///< target's image too small (or too oblique) to be detected
};

/// USV GNSS fix (receiver on the boat), sent to the UAV over the link.
struct UsvGnssMeasurement {
  double t_meas = kNaN;     ///< [s]
  double t_arrival = kNaN;  ///< [s]
  bool valid = false;
  MeasurementStatus status = MeasurementStatus::kInvalidInput;
  std::uint32_t seq = 0;

  Eigen::Vector3d p_w_antenna = Eigen::Vector3d::Constant(kNaN);  ///< antenna position in W [m]
  Eigen::Matrix3d cov_p_w = Eigen::Matrix3d::Constant(kNaN);      ///< nominal covariance [m^2]
  /// Antenna position in B (lever arm, from the mechanical design; zero = antenna at the CoG).
  /// p_w_antenna = p_w_b + R_w_b * r_b_antenna (+ noise and bias).
  Eigen::Vector3d r_b_antenna = Eigen::Vector3d::Zero();  ///< [m]

  bool has_velocity = false;                                      ///< Doppler velocity present
  Eigen::Vector3d v_w_antenna = Eigen::Vector3d::Constant(kNaN);  ///< antenna velocity in W [m/s]
  Eigen::Matrix3d cov_v_w = Eigen::Matrix3d::Constant(kNaN);      ///< nominal covariance [m^2/s^2]
};

/// USV IMU / AHRS sample (on the boat), sent to the UAV over the link.
struct UsvImuMeasurement {
  double t_meas = kNaN;     ///< [s]
  double t_arrival = kNaN;  ///< [s]
  bool valid = false;
  MeasurementStatus status = MeasurementStatus::kInvalidInput;
  std::uint32_t seq = 0;

  /// AHRS attitude of B in W as ZYX Euler [roll, pitch, yaw] [rad].
  Eigen::Vector3d euler_w_b = Eigen::Vector3d::Constant(kNaN);
  /// The same attitude as a quaternion (consistent with euler_w_b).
  Eigen::Quaterniond q_w_b = Eigen::Quaterniond(kNaN, kNaN, kNaN, kNaN);
  /// Nominal covariance of the attitude error dtheta_w (left perturbation in W) [rad^2].
  /// To first order, roll/pitch/yaw variances are its diagonal for small tilts.
  Eigen::Matrix3d cov_att_w = Eigen::Matrix3d::Constant(kNaN);

  Eigen::Vector3d omega_b = Eigen::Vector3d::Constant(kNaN);      ///< gyro body rate in B [rad/s]
  Eigen::Matrix3d cov_omega_b = Eigen::Matrix3d::Constant(kNaN);  ///< white part only [rad^2/s^2]

  bool has_specific_force = false;
  Eigen::Vector3d f_b = Eigen::Vector3d::Constant(kNaN);  ///< accelerometer f = R^T (a - g) [m/s^2]
  Eigen::Matrix3d cov_f_b = Eigen::Matrix3d::Constant(kNaN);  ///< [m^2/s^4]
};

/// AprilTag detection of the pad's 1 m tag by the UAV's downward camera.
struct AprilTagMeasurement {
  double t_meas = kNaN;     ///< image exposure time [s]
  double t_arrival = kNaN;  ///< after detector processing latency [s]
  bool valid = false;
  MeasurementStatus status = MeasurementStatus::kInvalidInput;
  std::uint32_t seq = 0;

  /// Pose of the pad P relative to the camera K (what the detector outputs).
  Eigen::Vector3d p_k_pad = Eigen::Vector3d::Constant(kNaN);  ///< [m]
  Eigen::Matrix3d R_k_pad = Eigen::Matrix3d::Constant(kNaN);
  Matrix6d cov_k = Matrix6d::Constant(kNaN);  ///< over [dp_k; dtheta_k] [m^2, rad^2]

  /// The pad's pose in W, composed with the UAV odometry at t_meas:
  ///   T_w_pad = T_w_c(odom) * T_c_k * T_k_pad.
  Eigen::Vector3d p_w_pad = Eigen::Vector3d::Constant(kNaN);  ///< [m]
  Eigen::Matrix3d R_w_pad = Eigen::Matrix3d::Constant(kNaN);
  Eigen::Vector3d euler_w_pad = Eigen::Vector3d::Constant(kNaN);  ///< [roll, pitch, yaw] of R_w_pad
  /// Over [dp_w; dtheta_w]: the detector covariance rotated to W plus the UAV odometry's
  /// pose covariance propagated through the lever arm.
  Matrix6d cov_w = Matrix6d::Constant(kNaN);

  double range_m = kNaN;  ///< |p_k_pad| (true geometry at t_meas), for diagnostics [m]
};

/// UVDAR relative localisation of the USV (UV LED markers on the deck, Walter et al. 2019).
struct UvdarMeasurement {
  double t_meas = kNaN;     ///< [s]
  double t_arrival = kNaN;  ///< [s]
  bool valid = false;
  MeasurementStatus status = MeasurementStatus::kInvalidInput;
  std::uint32_t seq = 0;

  /// Pad-centre position in the UVDAR camera frame K [m] and its covariance [m^2].
  Eigen::Vector3d p_k_pad = Eigen::Vector3d::Constant(kNaN);
  Eigen::Matrix3d cov_p_k = Eigen::Matrix3d::Constant(kNaN);

  /// Pad-centre position in W, composed with the UAV odometry at t_meas [m], covariance [m^2].
  Eigen::Vector3d p_w_pad = Eigen::Vector3d::Constant(kNaN);
  Eigen::Matrix3d cov_p_w = Eigen::Matrix3d::Constant(kNaN);

  /// Coarse heading of the USV in W from the LED constellation, when enough LEDs are seen.
  bool has_yaw = false;
  double yaw_w_pad = kNaN;  ///< [rad]
  double var_yaw = kNaN;    ///< [rad^2]

  double range_m = kNaN;  ///< true range at t_meas, for diagnostics [m]
};

/// A return of the UAV's downward range finder from the deck, placed in W with the UAV
/// odometry: the point where the beam met the deck. Below ~1.3 m the 1 m tag no longer
/// fits in the camera and UVDAR's LEDs blur together under 1 m, but the range finder
/// (Garmin LIDAR-Lite v3 class, +-2.5 cm) still sees the deck: it is the relative height
/// of the last metre.
struct DeckRangeMeasurement {
  double t_meas = kNaN;     ///< [s]
  double t_arrival = kNaN;  ///< [s]
  bool valid = false;
  Eigen::Vector3d p_w_hit = Eigen::Vector3d::Constant(kNaN);  ///< beam's hit point in W [m]
  double var_z_m2 = kNaN;  ///< variance of the hit point's height [m^2]
};

/// The UAV's own state estimate (the MRS odometry), with realistic error.
struct UavOdometry {
  double t_meas = kNaN;     ///< [s]
  double t_arrival = kNaN;  ///< [s]
  bool valid = false;
  MeasurementStatus status = MeasurementStatus::kInvalidInput;
  std::uint32_t seq = 0;

  Eigen::Vector3d p_w_c = Eigen::Vector3d::Constant(kNaN);      ///< UAV position in W [m]
  Eigen::Matrix3d R_w_c = Eigen::Matrix3d::Constant(kNaN);      ///< UAV attitude
  Eigen::Vector3d euler_w_c = Eigen::Vector3d::Constant(kNaN);  ///< [roll, pitch, yaw] [rad]
  Eigen::Vector3d v_w_c = Eigen::Vector3d::Constant(kNaN);      ///< UAV velocity in W [m/s]
  Eigen::Vector3d omega_c = Eigen::Vector3d::Constant(kNaN);    ///< body rate in C [rad/s]
  Matrix6d cov_pose_w = Matrix6d::Constant(kNaN);  ///< over [dp_w; dtheta_w] [m^2, rad^2]
  /// The part of cov_pose_w that is not common to everything the UAV places in its own
  /// odometry frame: the white position noise and the whole attitude error (which rotates
  /// the relative vectors the cameras measure). The slowly drifting position error moves the
  /// UAV and a pad it measures together, so a relative measurement placed in the odometry
  /// frame does not carry it. NaN: use cov_pose_w.
  Matrix6d cov_pose_frame_w = Matrix6d::Constant(kNaN);
  Eigen::Matrix3d cov_v_w = Eigen::Matrix3d::Constant(kNaN);  ///< [m^2/s^2]
};

}  // namespace deckland::sensing
