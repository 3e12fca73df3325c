# sim/: the UAV flight simulator (uav_*.cpp: rigid body, motors, drag, wind,
# landing-foot contact, IMU, range finder). The closed-loop world will live here too.
#
# Every src/sim/*.cpp is part of deckland_sim and every src/sim/test/*_test.cpp part
# of sim_test: a new file needs no edit here. Add a dependency with one line below.
file(GLOB DECKLAND_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
file(GLOB DECKLAND_SIM_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/*_test.cpp)

set(DECKLAND_SIM_DEPS deckland::math)
# list(APPEND DECKLAND_SIM_DEPS deckland::planner)   # <- one line per new dependency
list(APPEND DECKLAND_SIM_DEPS deckland::sea)
list(APPEND DECKLAND_SIM_DEPS deckland::usv)
list(APPEND DECKLAND_SIM_DEPS deckland::sensing)
list(APPEND DECKLAND_SIM_DEPS deckland::estimation)
list(APPEND DECKLAND_SIM_DEPS deckland::mission)
list(APPEND DECKLAND_SIM_DEPS deckland::planner)
list(APPEND DECKLAND_SIM_DEPS deckland::control)
list(APPEND DECKLAND_SIM_DEPS deckland::mpc)
list(APPEND DECKLAND_SIM_DEPS deckland::uav)
list(APPEND DECKLAND_SIM_DEPS deckland::baseline)
list(APPEND DECKLAND_SIM_DEPS deckland::onboard)

set(DECKLAND_SIM_TEST_DEPS deckland::sim deckland::control)

deckland_module(sim SOURCES ${DECKLAND_SIM_SOURCES} DEPS ${DECKLAND_SIM_DEPS})
if(DECKLAND_SIM_TESTS)
  deckland_test(sim_test SOURCES ${DECKLAND_SIM_TESTS} DEPS ${DECKLAND_SIM_TEST_DEPS})
endif()
