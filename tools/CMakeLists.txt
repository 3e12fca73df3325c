# ctest entries for `deckland plot` and `deckland replay` (tools/test/viz_test.py): a short
# real run and a tiny campaign made by the built binary (fixture viz_data), the figures
# made from them, and the replay page loaded in Debian's headless Chromium. A test skips
# (exit code 77) only when Debian's python3-matplotlib, chromium or libjs-three is absent;
# scripts/deps installs them.
if(NOT DECKLAND_BUILD_TESTS OR NOT TARGET deckland)
  return()
endif()

set(DECKLAND_VIZ_WORK ${CMAKE_BINARY_DIR}/viz-test)
set(DECKLAND_VIZ_TEST /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test/viz_test.py)

add_test(NAME viz_fixture
         COMMAND ${DECKLAND_VIZ_TEST} fixture --deckland $<TARGET_FILE:deckland>
                 --work ${DECKLAND_VIZ_WORK})
set_tests_properties(viz_fixture PROPERTIES FIXTURES_SETUP viz_data TIMEOUT 300)

foreach(what plot-run plot-campaign replay)
  string(REPLACE "-" "_" name "viz_${what}")
  add_test(NAME ${name}
           COMMAND ${DECKLAND_VIZ_TEST} ${what} --deckland $<TARGET_FILE:deckland>
                   --work ${DECKLAND_VIZ_WORK})
  set_tests_properties(${name} PROPERTIES FIXTURES_REQUIRED viz_data SKIP_RETURN_CODE 77
                                          TIMEOUT 300)
endforeach()
# The comparison figures from a synthetic comparison campaign the test writes itself.
add_test(NAME viz_plot_comparison
         COMMAND ${DECKLAND_VIZ_TEST} plot-comparison --deckland $<TARGET_FILE:deckland>
                 --work ${DECKLAND_VIZ_WORK}-comparison)
set_tests_properties(viz_plot_comparison PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
