# control/: the "MRS" box of Fig. 5 (DESIGN.md §9): tracker, SE(3), rate loop, allocation.
# Uses the headers of uav/ (UavParams) and mpc/ (Trajectory) only.
deckland_module(control
  SOURCES trajectory_tracker.cpp se3_controller.cpp rate_controller.cpp motor_allocation.cpp
          flight_controller.cpp disturbance_observer.cpp
  DEPS deckland::math)
deckland_test(control_test
  SOURCES test/trajectory_tracker_test.cpp test/se3_controller_test.cpp
          test/motor_allocation_test.cpp test/rate_controller_test.cpp
          test/flight_controller_test.cpp test/disturbance_observer_test.cpp
  DEPS deckland::control)
