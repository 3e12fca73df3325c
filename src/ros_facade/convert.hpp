#pragma once
/// @file
/// The ROS-shaped message structs of the facade (facade.hpp) to and from the library's
/// measurement types, with the checks a node needs: frames, finiteness, stamps and
/// covariances. Both directions live here, so the simulator node and deckland_node agree on
/// every convention by construction (and the round trip is tested).

#include <GeographicLib/LocalCartesian.hpp>

#include <Eigen/Core>

#include "deckland/onboard/pilot.hpp"
#include "deckland/ros_facade/facade.hpp"
#include "deckland/sensing/apriltag.hpp"
#include "deckland/sensing/measurements.hpp"
#include "deckland/sensing/uav_odometry.hpp"

namespace deckland::ros_facade::detail {

/// What the conversions need besides the message: the frames, the stamp limits, the local
/// ENU plane, and the sensor facts that come from the configuration (the same YAML as the
/// simulator's), not from the messages.
struct Context {
  explicit Context(const Config& c);
  Frames frames;
  double max_age_s;
  double max_future_s;
  GeographicLib::LocalCartesian enu;
  /// The GNSS antenna's lever arm in the USV body (UsvGnssParams::r_b_antenna) [m].
  Eigen::Vector3d r_b_antenna = Eigen::Vector3d::Zero();
  /// The odometry's white position noise (UavOdometryParams::sigma_pos_white_m): the part of
  /// its covariance not common to the pad it places in its own frame [m].
  double odometry_white_position_m = sensing::UavOdometryParams{}.sigma_pos_white_m;
  /// The odometry's body-rate noise (UavOdometryParams::sigma_rate_white_radps), which its
  /// message's twist covariance carries [rad/s].
  double odometry_white_rate_radps = sensing::UavOdometryParams{}.sigma_rate_white_radps;
  sensing::CameraMount apriltag_mount{};
};

/// Stamp check against the node's clock (kAccepted if within the limits).
Verdict check_stamp(const Context& c, double stamp_s, double now_s);

// --- to the library (deckland_node) -------------------------------------------------------
Verdict to_library(const Context& c, const Odometry& m, double now_s, sensing::UavOdometry& out);
/// `velocity` may be null (a fix without a velocity of its stamp).
Verdict to_library(const Context& c, const NavSatFix& m, const TwistWithCovariance* velocity,
                   double now_s, sensing::UsvGnssMeasurement& out);
/// A checked GNSS velocity (check_gnss_velocity) into the fix of its stamp.
void set_velocity(const TwistWithCovariance& velocity, sensing::UsvGnssMeasurement& fix);
/// Checks a GNSS velocity message on its own (stamp, frame, finite, covariance).
Verdict check_gnss_velocity(const Context& c, const TwistWithCovariance& m, double now_s);
Verdict to_library(const Context& c, const Imu& m, double now_s, sensing::UsvImuMeasurement& out);
/// The camera-frame detection placed in W with the odometry at its exposure time.
Verdict to_library(const Context& c, const PoseWithCovariance& m, const sensing::UavOdometry& odom,
                   double now_s, sensing::AprilTagMeasurement& out);
/// Checks a camera-frame AprilTag message on its own (before the odometry is looked up).
Verdict check_apriltag(const Context& c, const PoseWithCovariance& m, double now_s);
Verdict to_library(const Context& c, const PoseWithCovariance& m, double now_s,
                   sensing::UvdarMeasurement& out);
Verdict to_library(const Context& c, const Range& m, double now_s, onboard::RangeReturn& out);
/// The UAV IMU's body-z specific force (the touchdown detector's input).
Verdict check_uav_imu(const Context& c, const Imu& m, double now_s);

// --- from the library (the simulator node) ------------------------------------------------
Odometry to_message(const Context& c, const sensing::UavOdometry& m);
NavSatFix to_message(const Context& c, const sensing::UsvGnssMeasurement& m);
TwistWithCovariance velocity_message(const Context& c, const sensing::UsvGnssMeasurement& m);
Imu to_message(const Context& c, const sensing::UsvImuMeasurement& m);
PoseWithCovariance to_message(const Context& c, const sensing::AprilTagMeasurement& m);
PoseWithCovariance to_message(const Context& c, const sensing::UvdarMeasurement& m);
Range to_message(const Context& c, const onboard::RangeReturn& m, double min_m, double max_m);
Imu uav_imu_message(const Context& c, double t_s, double specific_force_z_mps2);

}  // namespace deckland::ros_facade::detail
