<?xml version="1.0"?>
<package format="2">
  <name>deckland_ros</name>
  <version>0.1.0</version>
  <description>
    deckland's on-board landing stack as a ROS 1 node (deckland_node), its simulator as a node
    for software-in-the-loop runs (deckland_sim_node), launch files and rostests.
  </description>
  <maintainer email="deckland@example.org">deckland</maintainer>
  <license>unspecified (see the deckland repository)</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>rosbag</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_msgs</depend>
  <depend>rosgraph_msgs</depend>
  <depend>diagnostic_updater</depend>
  <depend>deckland_msgs</depend>
  <test_depend>rostest</test_depend>
</package>
