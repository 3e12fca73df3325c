#pragma once
/// @file
/// AprilTag detection of the pad's 1 m tag (paper §5.1: the 2.5 x 1.7 m platform "is covered
/// with the AprilTag with a side length of 1 m") by the UAV's downward camera (paper §5.6: an
/// Intel RealSense D435; we model its RGB imager). DESIGN.md §8.
///
/// Validity (else status says why): the range is within [min, max]; all four tag corners
/// project inside the image (with a margin); the camera sees the tag's front face within
/// max_view_angle of its normal; the tag's shortest projected edge is >= min_tag_px.
///
/// Noise (per detection, in the camera frame K), from corner noise sigma_px through the
/// pinhole geometry, with d the range, f the focal length [px], s the tag side, alpha the angle
/// between the tag normal and the line of sight:
///   lateral (perpendicular to the line of sight)  sigma = sigma_px d / (2 f)
///   along the line of sight (depth)              sigma = k_depth sigma_px d^2 / (f s) / cos(alpha)
///   tilt (about the two in-plane tag axes)       sigma = k_tilt 2 sigma_px d / (f s) / cos(alpha)
///   rotation about the tag normal                sigma = sqrt(2) sigma_px d / (f s)
/// so the position error grows with d^2 and with the viewing angle, as measured by Abbas et al.
/// ("Analysis and improvements in AprilTag based state estimation", Sensors 2019, which finds
/// distance and viewing angle the main error drivers) and Wang & Olson (AprilTag 2, IROS 2016).
/// On top: a per-run camera calibration error (extrinsic rotation, focal scale), drawn once
/// from the seed and NOT in the reported covariance, and rare outliers (pose ambiguity).

#include <cstdint>
#include <optional>
#include <random>

#include "deckland/sensing/camera.hpp"
#include "deckland/sensing/measurements.hpp"
#include "deckland/sensing/noise.hpp"
#include "deckland/sensing/truth.hpp"
#include "deckland/sensing/usv_sensors.hpp"

namespace deckland::sensing {

struct AprilTagParams {
  CameraMount mount{};
  /// RealSense D435 RGB imager: 69 x 42 deg FOV (Intel D400 datasheet; Clearpath D435 spec
  /// page), streamed at 1280 x 720 (f = 932 px).
  PinholeCamera camera{1280, 720, 69.0 * kDegToRad, 42.0 * kDegToRad};
  double tag_size_m = 1.0;    ///< paper §5.1
  double rate_hz = 15.0;      ///< detector output on the on-board NUC (30 fps camera; estimate)
  double min_range_m = 0.3;   ///< D435 RGB near limit (estimate; the FOV limit binds first)
  double max_range_m = 15.0;  ///< hard cap; the pixel limit below binds first for a 1 m tag
  /// Smallest detectable tag edge: 80 px = 8 modules (tag36h11 with its black border) x 5 px
  /// per module (Optitag's detection rule of thumb) x quad_decimate 2 (apriltag_ros default).
  /// For a 1 m tag at f = 932 px this is 11.6 m.
  double min_tag_px = 80.0;
  double border_margin_px = 4.0;                 ///< corners this close to the edge are lost
  double max_view_angle_rad = 70.0 * kDegToRad;  ///< beyond this the quad is rejected
  /// Effective corner noise 1.5 px: sub-pixel corner refinement is ~0.1-0.5 px on a still
  /// image; rolling shutter (the D435 RGB sensor), motion blur and the UAV's vibration make it
  /// worse in flight (estimate).
  double sigma_px = 1.5;
  double k_depth = 1.0;  ///< geometric factors of the noise model above (dimensionless)
  double k_tilt = 1.0;
  /// Per-run calibration: camera-to-body rotation error 0.5 deg per axis, focal/scale error
  /// 0.5 % (typical residuals of a checkerboard + hand-eye calibration; estimate).
  double sigma_extrinsic_rad = 0.5 * kDegToRad;
  double sigma_scale = 0.005;
  /// 1 % of detections are outliers with 8x the nominal error (the planar-pose ambiguity that
  /// flips the tilt at range, Abbas et al. 2019).
  double outlier_probability = 0.01;
  double outlier_scale = 8.0;
  /// Exposure -> pose on the UAV: camera pipeline (~33 ms frame) + detection (~20-30 ms on an
  /// i7 at 720p): min 30, mean 60, std 15 ms (estimate).
  LatencyParams latency{0.030, 0.060, 0.015};
  /// 5 % random misses; glare / blur episodes of mean 0.5 s every 20 s (estimate).
  BurstLossParams dropout{0.05, 1.0, 20.0, 0.5};
};

/// Why a pose in view would be accepted or rejected, without noise: for planning, tests and
/// the "visual" part of reports.
struct TagVisibility {
  MeasurementStatus status = MeasurementStatus::kInvalidInput;
  double range_m = kNaN;
  double view_angle_rad = kNaN;
  double min_edge_px = kNaN;
};

class AprilTagDetector {
 public:
  /// @throws std::invalid_argument on invalid parameters.
  AprilTagDetector(const AprilTagParams& params, std::uint64_t seed, double t0_s = 0.0);

  /// uav: truth of the UAV body C; pad: truth pose of the pad P; odom: the UAV's odometry at
  /// (or just before) t, used to express the detection in W. An invalid odom gives an invalid
  /// measurement (kInvalidInput).
  std::optional<AprilTagMeasurement> step(double t_s, const BodyTruth& uav, const PoseTruth& pad,
                                          const UavOdometry& odom);

  /// Geometry check only (uses the true, miscalibrated camera; draws no random numbers).
  TagVisibility visibility(const BodyTruth& uav, const PoseTruth& pad) const;

  const AprilTagParams& params() const { return params_; }
  /// The actual camera rotation in C (nominal rotated by the per-run calibration error).
  const Eigen::Matrix3d& R_c_k_actual() const { return R_c_k_actual_; }
  double scale_error() const { return scale_error_; }

 private:
  AprilTagParams params_;
  std::mt19937_64 rng_;
  SampleClock clock_;
  BurstLossProcess dropout_;
  Eigen::Matrix3d R_c_k_actual_;
  double scale_error_ = 0.0;
  std::uint32_t seq_ = 0;
  std::normal_distribution<double> n01_{0.0, 1.0};
  std::uniform_real_distribution<double> u01_{0.0, 1.0};
};

/// Composes a relative pose in the camera frame with the UAV odometry (shared by the visual
/// models): p_w = p_w_c + R_w_c (p_c_k + R_c_k p_k), R_w = R_w_c R_c_k R_k, and the 6x6
/// covariance A_o cov_odom A_o^T + A_k cov_k A_k^T over [dp_w; dtheta_w], where cov_odom
/// is the odometry's frame covariance (UavOdometry::cov_pose_frame_w): the measurement is of
/// the pad in the UAV's odometry frame, which is the frame the landing is flown in.
void compose_with_odometry(const UavOdometry& odom, const CameraMount& mount,
                           const Eigen::Vector3d& p_k, const Eigen::Matrix3d& R_k,
                           const Matrix6d& cov_k, Eigen::Vector3d& p_w, Eigen::Matrix3d& R_w,
                           Matrix6d& cov_w);

/// True if the odometry message is valid and finite.
bool odometry_ok(const UavOdometry& odom);

}  // namespace deckland::sensing
