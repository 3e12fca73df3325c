# The catkin workspace of deckland's ROS 1 packages (deckland_msgs, deckland_ros). The
# deckland build configures it when ROS is installed (cmake/ros.cmake); it also builds in a
# user's own catkin workspace, where deckland_ros finds an installed deckland with
# find_package(deckland COMPONENTS ros_facade).
cmake_minimum_required(VERSION 3.25)
project(deckland_ros_workspace)
set(CATKIN_TOPLEVEL TRUE)
set(CATKIN_TOPLEVEL_FIND_PACKAGE TRUE)  # as catkin's own toplevel.cmake
find_package(catkin REQUIRED NO_POLICY_SCOPE)
unset(CATKIN_TOPLEVEL_FIND_PACKAGE)
catkin_workspace()
