cmake_minimum_required(VERSION 3.25)
project(deckland VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(DECKLAND_BUILD_TESTS "Build the GoogleTest suites" ON)
option(DECKLAND_BUILD_BENCH "Build the Google Benchmark programs" ON)
# Opt-in instruction set, e.g. -DDECKLAND_ARCH=x86-64-v3 (AVX2, FMA). Applied to every
# target of the build at once: libraries that share Eigen's fixed-size types must agree on
# the vector width, or their objects disagree on alignment. Default: the compiler's
# generic x86-64.
set(DECKLAND_ARCH "" CACHE STRING "-march= for every deckland target (empty: the default)")
if(DECKLAND_ARCH)
  add_compile_options(-march=${DECKLAND_ARCH})
endif()

# Every dependency comes from Debian's packages (see scripts/deps).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(Threads REQUIRED)  # onboard: the wave identification's worker thread
find_package(ALGLIB REQUIRED)  # QP oracle in tests and baseline in benchmarks only
if(DECKLAND_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  enable_testing()
endif()
if(DECKLAND_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()

include(GNUInstallDirs)
include(cmake/deckland.cmake)

# One library target per module (DESIGN.md §1). Modules are listed from the
# bottom of the dependency graph up; a module folder without a CMakeLists.txt
# is not built yet.
set(DECKLAND_MODULES math uav mpc sea usv sensing estimation mission planner control baseline onboard sim app ros_facade)
foreach(module IN LISTS DECKLAND_MODULES)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/${module}/CMakeLists.txt)
    add_subdirectory(src/${module})
  endif()
endforeach()

include(cmake/install.cmake)
include(cmake/ros.cmake)

if(DECKLAND_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()

# Tests of the figures and the replay viewer (tools/).
if(DECKLAND_BUILD_TESTS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tools/CMakeLists.txt)
  add_subdirectory(tools)
endif()

# Fuzz harness entry points, the fuzz-regression test and, with DECKLAND_FUZZ, the libFuzzer
# targets (cmake/sanitize.cmake, README "Fuzzing and sanitizers").
if(DECKLAND_FUZZ OR DECKLAND_BUILD_TESTS)
  add_subdirectory(fuzz)
endif()
