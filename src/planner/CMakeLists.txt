deckland_module(planner SOURCES deck_prediction.cpp approach_guide.cpp trajectory_generator.cpp
                        touchdown_timing.cpp heading_profile.cpp
                DEPS deckland::mpc deckland::mission deckland::math)
deckland_test(planner_test SOURCES test/trajectory_generator_test.cpp test/approach_guide_test.cpp
              test/touchdown_timing_test.cpp test/heading_profile_test.cpp
              DEPS deckland::planner)
