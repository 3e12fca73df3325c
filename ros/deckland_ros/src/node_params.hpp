#pragma once
/// @file
/// The parameters both nodes read: the scenario file and its overrides (the same keys and the
/// same loader as `deckland simulate`), the frames, the geodetic origin and the time origin.

#include <ros/ros.h>

#include <string>
#include <vector>

#include "deckland/ros_facade/facade.hpp"

namespace deckland_ros {

/// ~config (the scenario YAML), ~set (a list of "key=value"), ~frames/*, ~origin/*,
/// ~max_age_s, ~max_future_s, ~max_clock_jump_s.
inline deckland::ros_facade::Config read_config(const ros::NodeHandle& pnh) {
  deckland::ros_facade::Config c;
  if (!pnh.getParam("config", c.scenario_path)) {
    throw std::runtime_error(pnh.resolveName("config") + ": required (a scenario YAML file)");
  }
  pnh.getParam("set", c.overrides);
  pnh.param("frames/world", c.frames.world, c.frames.world);
  pnh.param("frames/uav_body", c.frames.uav_body, c.frames.uav_body);
  pnh.param("frames/camera", c.frames.camera, c.frames.camera);
  pnh.param("frames/usv_body", c.frames.usv_body, c.frames.usv_body);
  pnh.param("frames/pad", c.frames.pad, c.frames.pad);
  pnh.param("origin/latitude_deg", c.origin_latitude_deg, c.origin_latitude_deg);
  pnh.param("origin/longitude_deg", c.origin_longitude_deg, c.origin_longitude_deg);
  pnh.param("origin/altitude_m", c.origin_altitude_m, c.origin_altitude_m);
  pnh.param("max_age_s", c.max_age_s, c.max_age_s);
  pnh.param("max_future_s", c.max_future_s, c.max_future_s);
  pnh.param("max_clock_jump_s", c.max_clock_jump_s, c.max_clock_jump_s);
  return c;
}

/// ~time_origin_s: the ROS time the library counts from (TimeBase). Both nodes of a
/// software-in-the-loop run give the same (sil.launch: 1000, as the simulator's boat history
/// starts before 0). Default: 0 on sim time, the start's wall-clock second otherwise.
inline deckland::ros_facade::TimeBase read_time_base(const ros::NodeHandle& pnh) {
  int origin = -1;
  pnh.param("time_origin_s", origin, origin);
  if (origin < 0) origin = ros::Time::isSimTime() ? 0 : static_cast<int>(ros::WallTime::now().sec);
  return deckland::ros_facade::TimeBase{origin};
}

}  // namespace deckland_ros
