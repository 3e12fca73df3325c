cmake_minimum_required(VERSION 3.25)
project(deckland_ros)

# ROS 1's generated message headers do not compile as C++20 (GCC 12): this package is C++17
# and reaches deckland only through its C++17-clean facade (deckland/ros_facade/facade.hpp).
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

find_package(catkin REQUIRED COMPONENTS roscpp rosbag std_msgs std_srvs geometry_msgs nav_msgs
                                        sensor_msgs tf2_ros tf2_msgs rosgraph_msgs
                                        diagnostic_updater deckland_msgs)
find_package(mrs_msgs QUIET)  # publish the real mrs_msgs/TrajectoryReference when present
find_package(GTest REQUIRED)

# The facade: the deckland build that configures this workspace passes its own; a user's
# workspace finds an installed deckland.
if(DECKLAND_ROS_FACADE_LIBRARY)
  add_library(deckland::ros_facade SHARED IMPORTED)
  set_target_properties(deckland::ros_facade PROPERTIES
    IMPORTED_LOCATION ${DECKLAND_ROS_FACADE_LIBRARY}
    INTERFACE_INCLUDE_DIRECTORIES ${DECKLAND_ROS_FACADE_INCLUDE_DIR})
else()
  find_package(deckland REQUIRED COMPONENTS ros_facade)
endif()

catkin_package(CATKIN_DEPENDS roscpp deckland_msgs)

include_directories(SYSTEM ${catkin_INCLUDE_DIRS})
add_compile_options(-Wall -Wextra -Wpedantic -Werror -Wshadow -Wold-style-cast)
if(mrs_msgs_FOUND)
  include_directories(SYSTEM ${mrs_msgs_INCLUDE_DIRS})
  add_compile_definitions(DECKLAND_HAVE_MRS_MSGS)
endif()

foreach(node deckland_node deckland_sim_node)
  add_executable(${node} src/${node}.cpp)
  target_link_libraries(${node} ${catkin_LIBRARIES} deckland::ros_facade)
  add_dependencies(${node} ${catkin_EXPORTED_TARGETS})
endforeach()

# The rostest checkers (test/*.test run them; ctest's ros_* tests run rostest).
foreach(check closed_loop_check bad_messages_check)
  add_executable(${check} test/${check}.cpp)
  target_link_libraries(${check} ${catkin_LIBRARIES} deckland::ros_facade GTest::gtest)
  add_dependencies(${check} ${catkin_EXPORTED_TARGETS})
endforeach()

install(TARGETS deckland_node deckland_sim_node
        RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY launch rviz DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
