# mission/: the landing state machine (paper §4.2, Fig. 3), the landing-condition
# feasibility check and touchdown detection (DESIGN.md §5). Depends only on math.
deckland_module(mission
  SOURCES state.cpp landing_profile.cpp mission_params.cpp state_machine.cpp feasibility.cpp touchdown_detector.cpp
  DEPS deckland::math)
deckland_test(mission_test
  SOURCES test/state_machine_test.cpp test/state_machine_fallback_test.cpp
          test/feasibility_test.cpp test/touchdown_detector_test.cpp test/landing_sim.cpp
  DEPS deckland::mission)
deckland_test(mission_alloc_test SOURCES test/no_allocation_test.cpp DEPS deckland::mission)
