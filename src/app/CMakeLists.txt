# The app layer: config loading, output files and the CLI commands. Every
# src/app/*.cpp except main.cpp belongs to the library; commands are cmd_*.cpp.
file(GLOB DECKLAND_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM DECKLAND_APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)

set(DECKLAND_APP_DEPS yaml-cpp nlohmann_json::nlohmann_json CLI11::CLI11 fmt::fmt spdlog::spdlog)
foreach(module IN LISTS DECKLAND_MODULES)
  if(NOT module STREQUAL "app" AND TARGET deckland_${module})
    list(APPEND DECKLAND_APP_DEPS deckland::${module})
  endif()
endforeach()
deckland_module(app SOURCES ${DECKLAND_APP_SOURCES} DEPS ${DECKLAND_APP_DEPS})

add_executable(deckland main.cpp)
target_link_libraries(deckland PRIVATE deckland::app deckland_warnings)

file(GLOB DECKLAND_APP_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/*_test.cpp)
if(DECKLAND_APP_TESTS)
  deckland_test(app_test SOURCES ${DECKLAND_APP_TESTS} DEPS deckland::app)
endif()
if(DECKLAND_BUILD_TESTS)
  add_test(NAME cli_errors
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/cli_errors.sh $<TARGET_FILE:deckland>
                   ${PROJECT_SOURCE_DIR})
endif()
