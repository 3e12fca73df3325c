#pragma once
/// @file
/// ROS messages <-> the facade's plain structs (deckland/ros_facade/facade.hpp), field for
/// field. Only copying lives here: every check and convention is in the library.

#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <geometry_msgs/TwistWithCovarianceStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/time.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>
#include <sensor_msgs/Range.h>

#include <algorithm>
#include <cmath>

#include "deckland/ros_facade/facade.hpp"

namespace deckland_ros {

namespace df = deckland::ros_facade;

inline df::Vec3 from_ros(const geometry_msgs::Point& p) {
  return {p.x, p.y, p.z};
}
inline df::Vec3 from_ros(const geometry_msgs::Vector3& v) {
  return {v.x, v.y, v.z};
}
inline df::Quat from_ros(const geometry_msgs::Quaternion& q) {
  return {q.x, q.y, q.z, q.w};
}
inline df::Header from_ros(const df::TimeBase& tb, const std_msgs::Header& h) {
  return {tb.to_library(h.stamp.sec, h.stamp.nsec), h.frame_id};
}
template <typename A, typename B>
void copy_array(const A& from, B& to) {
  std::copy(from.begin(), from.end(), to.begin());
}

inline geometry_msgs::Point point(const df::Vec3& v) {
  geometry_msgs::Point p;
  p.x = v.x;
  p.y = v.y;
  p.z = v.z;
  return p;
}
inline geometry_msgs::Vector3 vector(const df::Vec3& v) {
  geometry_msgs::Vector3 p;
  p.x = v.x;
  p.y = v.y;
  p.z = v.z;
  return p;
}
inline geometry_msgs::Quaternion quaternion(const df::Quat& q) {
  geometry_msgs::Quaternion r;
  r.x = q.x;
  r.y = q.y;
  r.z = q.z;
  r.w = q.w;
  return r;
}
/// Library seconds as a ROS time (0 where ROS cannot hold it: NaN, before the origin).
inline ros::Time stamp(const df::TimeBase& tb, double t_s) {
  std::int64_t sec = 0, nsec = 0;
  if (!tb.to_ros(t_s, sec, nsec)) return ros::Time(0);
  return ros::Time(static_cast<std::uint32_t>(sec), static_cast<std::uint32_t>(nsec));
}
inline double seconds(const df::TimeBase& tb, const ros::Time& t) {
  return tb.to_library(t.sec, t.nsec);
}
inline std_msgs::Header to_ros(const df::TimeBase& tb, const df::Header& h) {
  std_msgs::Header r;
  r.stamp = stamp(tb, h.stamp_s);
  r.frame_id = h.frame_id;
  return r;
}

// --- ROS -> facade (deckland_node) ----------------------------------------------------------
inline df::Odometry from_ros(const df::TimeBase& tb, const nav_msgs::Odometry& m) {
  df::Odometry o;
  o.header = from_ros(tb, m.header);
  o.child_frame_id = m.child_frame_id;
  o.position = from_ros(m.pose.pose.position);
  o.orientation = from_ros(m.pose.pose.orientation);
  copy_array(m.pose.covariance, o.pose_covariance);
  o.linear_velocity = from_ros(m.twist.twist.linear);
  o.angular_velocity = from_ros(m.twist.twist.angular);
  copy_array(m.twist.covariance, o.twist_covariance);
  return o;
}
inline df::NavSatFix from_ros(const df::TimeBase& tb, const sensor_msgs::NavSatFix& m) {
  df::NavSatFix f;
  f.header = from_ros(tb, m.header);
  f.status = m.status.status;
  f.latitude_deg = m.latitude;
  f.longitude_deg = m.longitude;
  f.altitude_m = m.altitude;
  copy_array(m.position_covariance, f.position_covariance);
  f.position_covariance_type = m.position_covariance_type;
  return f;
}
inline df::TwistWithCovariance from_ros(const df::TimeBase& tb,
                                        const geometry_msgs::TwistWithCovarianceStamped& m) {
  df::TwistWithCovariance t;
  t.header = from_ros(tb, m.header);
  t.linear = from_ros(m.twist.twist.linear);
  t.angular = from_ros(m.twist.twist.angular);
  copy_array(m.twist.covariance, t.covariance);
  return t;
}
inline df::Imu from_ros(const df::TimeBase& tb, const sensor_msgs::Imu& m) {
  df::Imu i;
  i.header = from_ros(tb, m.header);
  i.orientation = from_ros(m.orientation);
  copy_array(m.orientation_covariance, i.orientation_covariance);
  i.angular_velocity = from_ros(m.angular_velocity);
  copy_array(m.angular_velocity_covariance, i.angular_velocity_covariance);
  i.linear_acceleration = from_ros(m.linear_acceleration);
  copy_array(m.linear_acceleration_covariance, i.linear_acceleration_covariance);
  return i;
}
inline df::PoseWithCovariance from_ros(const df::TimeBase& tb,
                                       const geometry_msgs::PoseWithCovarianceStamped& m) {
  df::PoseWithCovariance p;
  p.header = from_ros(tb, m.header);
  p.position = from_ros(m.pose.pose.position);
  p.orientation = from_ros(m.pose.pose.orientation);
  copy_array(m.pose.covariance, p.covariance);
  return p;
}
inline df::Range from_ros(const df::TimeBase& tb, const sensor_msgs::Range& m) {
  df::Range r;
  r.header = from_ros(tb, m.header);
  r.min_range_m = m.min_range;
  r.max_range_m = m.max_range;
  r.range_m = m.range;
  return r;
}

// --- facade -> ROS (the simulator node) -----------------------------------------------------
inline nav_msgs::Odometry to_ros(const df::TimeBase& tb, const df::Odometry& o) {
  nav_msgs::Odometry m;
  m.header = to_ros(tb, o.header);
  m.child_frame_id = o.child_frame_id;
  m.pose.pose.position = point(o.position);
  m.pose.pose.orientation = quaternion(o.orientation);
  copy_array(o.pose_covariance, m.pose.covariance);
  m.twist.twist.linear = vector(o.linear_velocity);
  m.twist.twist.angular = vector(o.angular_velocity);
  copy_array(o.twist_covariance, m.twist.covariance);
  return m;
}
inline sensor_msgs::NavSatFix to_ros(const df::TimeBase& tb, const df::NavSatFix& f) {
  sensor_msgs::NavSatFix m;
  m.header = to_ros(tb, f.header);
  m.status.status = static_cast<std::int8_t>(f.status);
  m.status.service = sensor_msgs::NavSatStatus::SERVICE_GPS;
  m.latitude = f.latitude_deg;
  m.longitude = f.longitude_deg;
  m.altitude = f.altitude_m;
  copy_array(f.position_covariance, m.position_covariance);
  m.position_covariance_type = static_cast<std::uint8_t>(f.position_covariance_type);
  return m;
}
inline geometry_msgs::TwistWithCovarianceStamped to_ros(const df::TimeBase& tb,
                                                        const df::TwistWithCovariance& t) {
  geometry_msgs::TwistWithCovarianceStamped m;
  m.header = to_ros(tb, t.header);
  m.twist.twist.linear = vector(t.linear);
  m.twist.twist.angular = vector(t.angular);
  copy_array(t.covariance, m.twist.covariance);
  return m;
}
inline sensor_msgs::Imu to_ros(const df::TimeBase& tb, const df::Imu& i) {
  sensor_msgs::Imu m;
  m.header = to_ros(tb, i.header);
  m.orientation = quaternion(i.orientation);
  copy_array(i.orientation_covariance, m.orientation_covariance);
  m.angular_velocity = vector(i.angular_velocity);
  copy_array(i.angular_velocity_covariance, m.angular_velocity_covariance);
  m.linear_acceleration = vector(i.linear_acceleration);
  copy_array(i.linear_acceleration_covariance, m.linear_acceleration_covariance);
  return m;
}
inline geometry_msgs::PoseWithCovarianceStamped to_ros(const df::TimeBase& tb,
                                                       const df::PoseWithCovariance& p) {
  geometry_msgs::PoseWithCovarianceStamped m;
  m.header = to_ros(tb, p.header);
  m.pose.pose.position = point(p.position);
  m.pose.pose.orientation = quaternion(p.orientation);
  copy_array(p.covariance, m.pose.covariance);
  return m;
}
inline sensor_msgs::Range to_ros(const df::TimeBase& tb, const df::Range& r) {
  sensor_msgs::Range m;
  m.header = to_ros(tb, r.header);
  m.radiation_type = sensor_msgs::Range::INFRARED;  // a LIDAR-Lite class laser
  m.field_of_view = 0.008f;                         // LIDAR-Lite v3: 8 mrad beam
  m.min_range = static_cast<float>(r.min_range_m);
  m.max_range = static_cast<float>(r.max_range_m);
  m.range = static_cast<float>(r.range_m);
  return m;
}

}  // namespace deckland_ros
