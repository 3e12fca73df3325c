# onboard/: the whole on-board stack as one object a host feeds and cycles (onboard::Pilot:
# FaaPilot, NePilot). Above estimation, planner, mission, control and baseline; below sim.
deckland_module(onboard
  SOURCES pilot.cpp faa_pilot.cpp ne_pilot.cpp cycle_timing.cpp identification_worker.cpp
  DEPS deckland::estimation deckland::planner deckland::mission deckland::control
       deckland::baseline deckland::mpc deckland::sensing deckland::math Threads::Threads)
deckland_test(onboard_test SOURCES test/pilot_test.cpp test/cycle_timing_test.cpp
              DEPS deckland::onboard)
