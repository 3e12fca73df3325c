cmake_minimum_required(VERSION 3.25)
project(deckland_msgs)

find_package(catkin REQUIRED COMPONENTS message_generation std_msgs geometry_msgs)

add_message_files(FILES Reference.msg TrajectoryReference.msg PlanSample.msg
                        PlannedTrajectory.msg LandingStatus.msg LockStep.msg)
generate_messages(DEPENDENCIES std_msgs geometry_msgs)

catkin_package(CATKIN_DEPENDS message_runtime std_msgs geometry_msgs)
