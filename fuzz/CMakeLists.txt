# Fuzzing (README "Fuzzing and sanitizers"): the entry points shared by the libFuzzer targets
# and the fuzz-regression test, the test (every file of fuzz/regressions/<target>/ through its
# entry point), and with DECKLAND_FUZZ the libFuzzer targets (bin/fuzz/<target>_fuzz).
set(DECKLAND_FUZZ_TARGETS scenario campaign deck_csv runs_csv summary_json ros_messages)

# ros_messages reaches the facade's conversions through its internal static library
# (src/ros_facade/CMakeLists.txt); the shared deckland_ros_facade hides them.
add_library(deckland_fuzz_entries STATIC fuzz_entries.cpp ros_messages_entry.cpp)
target_include_directories(deckland_fuzz_entries PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                                                 PRIVATE ${PROJECT_SOURCE_DIR}/src/app)
target_link_libraries(deckland_fuzz_entries PUBLIC deckland::app
                                            PRIVATE deckland_ros_facade_internal deckland_warnings)
target_compile_definitions(deckland_fuzz_entries PRIVATE
                           DECKLAND_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

deckland_test(fuzz_regression_test SOURCES fuzz_regression_test.cpp DEPS deckland_fuzz_entries)

if(DECKLAND_FUZZ)
  foreach(target IN LISTS DECKLAND_FUZZ_TARGETS)
    add_executable(${target}_fuzz ${target}_fuzz.cpp)
    target_link_libraries(${target}_fuzz PRIVATE deckland_fuzz_entries deckland_warnings)
    target_compile_options(${target}_fuzz PRIVATE -fsanitize=fuzzer)
    target_link_options(${target}_fuzz PRIVATE -fsanitize=fuzzer)
    set_target_properties(${target}_fuzz PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                                                    ${CMAKE_BINARY_DIR}/bin/fuzz)
  endforeach()
endif()
