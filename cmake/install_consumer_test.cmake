# ctest install_consumer: installs the build into a fresh prefix, builds
# examples/plan_one_landing against it with find_package(deckland), and runs it on the
# recorded deck the package installs. Any step's failure fails the test. SANITIZE (the
# build's sanitizers, empty if none) and CXX (its compiler) build the program to match.
file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    string(JOIN " " cmd ${ARGN})
    message(FATAL_ERROR "install_consumer: `${cmd}` exited with ${rc}")
  endif()
endfunction()

run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
foreach(f include/deckland/onboard/pilot.hpp lib/cmake/deckland/deckland-config.cmake
          lib/cmake/deckland/deckland-config-version.cmake bin/deckland
          share/deckland/data/vrx_wamv_deck_states.csv)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "install_consumer: ${prefix}/${f} was not installed")
  endif()
endforeach()
set(consumer_args -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix})
if(SANITIZE)
  # A sanitizer build's libraries: the program links their sanitizers' runtime.
  list(APPEND consumer_args -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_CXX_FLAGS=-fsanitize=${SANITIZE}
       -DCMAKE_EXE_LINKER_FLAGS=-fsanitize=${SANITIZE})
endif()
run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples/plan_one_landing -B ${WORK_DIR}/build
    ${consumer_args})
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build)
run(${WORK_DIR}/build/plan_one_landing ${prefix}/share/deckland/data/vrx_wamv_deck_states.csv)
