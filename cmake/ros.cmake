# The ROS 1 packages under ros/ (README "Flying deckland on a UAV"), built whenever Debian's
# ROS 1 is installed (scripts/deps installs it): a catkin workspace configured and built as an
# external project against this build's facade library, and its rostests as ctest's ros_*
# tests. catkin's Python must be Debian's (/usr/bin/python3): an earlier python3 on PATH lacks
# catkin_pkg.
set(DECKLAND_ROS "AUTO" CACHE STRING "Build the ROS 1 packages: AUTO (if ROS is installed), ON, OFF")
set(_deckland_have_ros OFF)
if(EXISTS /usr/share/catkin/cmake/catkinConfig.cmake AND EXISTS /usr/include/ros/ros.h
   AND EXISTS /usr/bin/python3)
  set(_deckland_have_ros ON)
endif()
if(DECKLAND_ROS STREQUAL "ON" AND NOT _deckland_have_ros)
  message(FATAL_ERROR "DECKLAND_ROS=ON but ROS 1 (catkin, roscpp) is not installed: run scripts/deps")
endif()
if(DECKLAND_ROS STREQUAL "OFF" OR NOT _deckland_have_ros OR NOT TARGET deckland_ros_facade)
  return()
endif()

include(ExternalProject)
set(DECKLAND_ROS_BUILD_DIR ${CMAKE_BINARY_DIR}/ros)
ExternalProject_Add(deckland_ros_workspace
  SOURCE_DIR ${PROJECT_SOURCE_DIR}/ros
  BINARY_DIR ${DECKLAND_ROS_BUILD_DIR}
  CMAKE_ARGS -DCMAKE_BUILD_TYPE=Release
             -DPYTHON_EXECUTABLE=/usr/bin/python3 -DPython3_EXECUTABLE=/usr/bin/python3
             -DCATKIN_ENABLE_TESTING=OFF
             -DDECKLAND_ROS_FACADE_LIBRARY=$<TARGET_FILE:deckland_ros_facade>
             -DDECKLAND_ROS_FACADE_INCLUDE_DIR=${PROJECT_SOURCE_DIR}/include
  BUILD_ALWAYS ON
  INSTALL_COMMAND ""
  DEPENDS deckland_ros_facade
  USES_TERMINAL_BUILD ON)

if(DECKLAND_BUILD_TESTS)
  set(_run ${PROJECT_SOURCE_DIR}/ros/deckland_ros/test/run_rostest.sh)
  add_test(NAME ros_closed_loop COMMAND bash ${_run} ${DECKLAND_ROS_BUILD_DIR} closed_loop.test
                                        --seeds 1 2 3)
  add_test(NAME ros_bad_messages COMMAND bash ${_run} ${DECKLAND_ROS_BUILD_DIR} bad_messages.test)
  add_test(NAME ros_rate COMMAND bash ${_run} ${DECKLAND_ROS_BUILD_DIR} rate.test)
  add_test(NAME ros_bag COMMAND bash ${PROJECT_SOURCE_DIR}/ros/deckland_ros/test/bag_test.sh
                                ${DECKLAND_ROS_BUILD_DIR})
  # One ROS master at a time (rostest's own, on its fixed port), and no other test beside
  # them: the lock-step's clock must not overtake the messages on a loaded machine.
  set_tests_properties(ros_closed_loop ros_bad_messages ros_rate ros_bag PROPERTIES
                       RUN_SERIAL TRUE TIMEOUT 900)
endif()
