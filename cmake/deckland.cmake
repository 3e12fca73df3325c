# Shared build settings and the per-module helpers.

include(${CMAKE_CURRENT_LIST_DIR}/sanitize.cmake)

add_library(deckland_warnings INTERFACE)
target_compile_options(deckland_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Werror -Wshadow -Wnon-virtual-dtor -Wold-style-cast
  -Wcast-align -Woverloaded-virtual -Wnull-dereference -Wdouble-promotion)

include(${CMAKE_CURRENT_LIST_DIR}/alglib_target.cmake)
# Installed beside the libraries, so that deckland::* link-only dependencies resolve.
install(TARGETS deckland_warnings EXPORT deckland-targets)

# deckland_module(NAME SOURCES a.cpp b.cpp DEPS deckland::math ...)
# Defines the library target deckland_<NAME> with the alias deckland::<NAME>.
function(deckland_module name)
  cmake_parse_arguments(M "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(deckland_${name} STATIC ${M_SOURCES})
  add_library(deckland::${name} ALIAS deckland_${name})
  target_include_directories(deckland_${name} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                                    $<INSTALL_INTERFACE:include>)
  target_link_libraries(deckland_${name} PUBLIC Eigen3::Eigen ${M_DEPS}
                                         PRIVATE deckland_warnings ${M_PRIVATE_DEPS})
  set_target_properties(deckland_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME ${name})
  # Installed and exported as deckland::<name> (deckland-config.cmake, cmake/install.cmake).
  install(TARGETS deckland_${name} EXPORT deckland-targets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
endfunction()

# deckland_test(NAME SOURCES x_test.cpp DEPS deckland::<module> ...)
# A GoogleTest executable registered with ctest, one ctest entry per TEST.
function(deckland_test name)
  if(NOT DECKLAND_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(T "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_DEPS} GTest::gtest GTest::gtest_main deckland_warnings)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  target_compile_definitions(${name} PRIVATE DECKLAND_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                       WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endfunction()
