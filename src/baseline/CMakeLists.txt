# baseline/: the MPC-NE comparison method (Gupta et al., RA-L 2023; paper §5.6, issue 5).
set(DECKLAND_BASELINE_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/wave_spectrum.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/oscillator_kf.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/pose_cv_kf.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/mpc_ne_deck_estimator.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/point_mass_mpc.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/mpc_ne_planner.cpp)
deckland_module(baseline SOURCES ${DECKLAND_BASELINE_SOURCES}
  DEPS deckland::planner deckland::mpc deckland::qp deckland::mission deckland::math)

deckland_test(baseline_test
  SOURCES test/wave_spectrum_test.cpp test/oscillator_kf_test.cpp test/deck_estimator_test.cpp
          test/pose_cv_kf_test.cpp
          test/point_mass_mpc_test.cpp test/mpc_ne_planner_test.cpp
  DEPS deckland::baseline deckland::sensing)

# The allocation test compiles the baseline sources itself, with Eigen's malloc guard on
# (EIGEN_RUNTIME_NO_MALLOC) inside the planner and the estimator; it also counts operator new.
deckland_test(baseline_alloc_test
  SOURCES test/baseline_alloc_test.cpp ${DECKLAND_BASELINE_SOURCES}
  DEPS deckland::planner deckland::mpc deckland::qp deckland::mission deckland::math)
if(TARGET baseline_alloc_test)
  target_include_directories(baseline_alloc_test PRIVATE ${PROJECT_SOURCE_DIR}/include)
  target_compile_definitions(baseline_alloc_test PRIVATE EIGEN_RUNTIME_NO_MALLOC)
  target_compile_options(baseline_alloc_test PRIVATE -UNDEBUG)
endif()
