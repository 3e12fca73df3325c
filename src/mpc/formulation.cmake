# MPC formulation (DESIGN.md §4): augmentation, condensing, weights, constraints,
# roll-out. Included from src/mpc/CMakeLists.txt after qp.cmake.
set(DECKLAND_MPC_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/weights.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/mpc_params.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/condensed_model.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/landing_mpc.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/tilt_alignment.cpp)
deckland_module(mpc SOURCES ${DECKLAND_MPC_SOURCES} DEPS deckland::uav deckland::qp)

deckland_test(mpc_test
  SOURCES test/condensed_model_test.cpp test/weights_test.cpp test/landing_mpc_test.cpp
          test/tilt_alignment_test.cpp test/lqr_equivalence_test.cpp
  DEPS deckland::mpc)

# The allocation test compiles the MPC sources itself so that Eigen's malloc guard
# (EIGEN_RUNTIME_NO_MALLOC) is active inside LandingMpc::solve.
deckland_test(mpc_alloc_test
  SOURCES test/mpc_alloc_test.cpp ${DECKLAND_MPC_SOURCES}
  DEPS deckland::uav deckland::qp)
if(TARGET mpc_alloc_test)
  target_compile_definitions(mpc_alloc_test PRIVATE EIGEN_RUNTIME_NO_MALLOC)
endif()

# `deckland bench mpc` (src/app/cmd_bench.cpp) times the ALGLIB baseline: the app library
# links deckland::qp_alglib for that command. deckland_app is defined after this file is
# read, so the link is deferred to the end of the top-level directory.
function(deckland_mpc_link_bench_baseline)
  if(TARGET deckland_app AND TARGET deckland_qp_alglib)
    target_link_libraries(deckland_app PRIVATE deckland::qp_alglib)
  endif()
endfunction()
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL deckland_mpc_link_bench_baseline)
