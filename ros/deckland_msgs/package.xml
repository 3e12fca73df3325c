<?xml version="1.0"?>
<package format="2">
  <name>deckland_msgs</name>
  <version>0.1.0</version>
  <description>
    Messages of deckland's ROS 1 node: the trajectory reference (field for field as
    mrs_msgs/TrajectoryReference), the planner's full horizon and the landing status.
  </description>
  <maintainer email="deckland@example.org">deckland</maintainer>
  <license>MIT</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <exec_depend>message_runtime</exec_depend>
</package>
