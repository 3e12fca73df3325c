# Sanitizer and fuzzing builds (README "Fuzzing and sanitizers").
#
# DECKLAND_SANITIZE: sanitizers for every target, as for -fsanitize=: "address,undefined"
# (scripts/test --sanitize, build-asan/), "thread" (scripts/test --tsan, build-tsan/), or
# empty (the default: none). UBSan findings abort (-fno-sanitize-recover=undefined) so that
# ctest and libFuzzer see them as failures.
#
# DECKLAND_FUZZ: builds the libFuzzer targets of fuzz/ (scripts/fuzz, build-fuzz/). Needs clang
# (CC=clang-14 CXX=clang++-14); every library is then compiled with
# -fsanitize=fuzzer-no-link plus DECKLAND_SANITIZE ("address,undefined" unless given).
set(DECKLAND_SANITIZE "" CACHE STRING
    "Sanitizers for every target: address,undefined | address | undefined | thread | empty")
option(DECKLAND_FUZZ "Build the libFuzzer targets in fuzz/ (clang only)" OFF)

set(deckland_sanitize "${DECKLAND_SANITIZE}")
if(DECKLAND_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR
            "DECKLAND_FUZZ needs clang for libFuzzer, got ${CMAKE_CXX_COMPILER_ID}: configure a "
            "fresh build directory with CC=clang-14 CXX=clang++-14")
  endif()
  if(deckland_sanitize STREQUAL "")
    set(deckland_sanitize "address,undefined")
  endif()
endif()

if(NOT deckland_sanitize STREQUAL "")
  string(REPLACE "," ";" deckland_sanitizers "${deckland_sanitize}")
  foreach(s IN LISTS deckland_sanitizers)
    if(NOT s MATCHES "^(address|undefined|thread|leak)$")
      message(FATAL_ERROR
              "DECKLAND_SANITIZE: expected a comma-separated list of address, undefined, thread, "
              "leak, got '${deckland_sanitize}'")
    endif()
  endforeach()
  if("thread" IN_LIST deckland_sanitizers AND "address" IN_LIST deckland_sanitizers)
    message(FATAL_ERROR "DECKLAND_SANITIZE: thread and address cannot be combined")
  endif()
  set(deckland_sanitize_flags -fsanitize=${deckland_sanitize} -fno-omit-frame-pointer)
  if("undefined" IN_LIST deckland_sanitizers)
    list(APPEND deckland_sanitize_flags -fno-sanitize-recover=undefined)
  endif()
  add_compile_options(${deckland_sanitize_flags})
  add_link_options(-fsanitize=${deckland_sanitize})
  message(STATUS "deckland: sanitizers ${deckland_sanitize}")
endif()

if(DECKLAND_FUZZ)
  # Coverage instrumentation for libFuzzer in every library, except Eigen's kernels
  # (fuzz_coverage_ignorelist.txt); the fuzz targets alone link libFuzzer itself
  # (-fsanitize=fuzzer, fuzz/CMakeLists.txt).
  add_compile_options(-fsanitize=fuzzer-no-link
                      -fsanitize-coverage-ignorelist=${CMAKE_CURRENT_LIST_DIR}/fuzz_coverage_ignorelist.txt)
endif()
