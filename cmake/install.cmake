# `cmake --install build --prefix P`: the headers, the module libraries, the deckland
# binary, its data, scenarios and tools (share/deckland/), and the CMake package
# (lib/cmake/deckland/) exporting deckland::<module>.
include(CMakePackageConfigHelpers)

install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/deckland DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
if(TARGET deckland)
  install(TARGETS deckland RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data ${PROJECT_SOURCE_DIR}/scenarios
        DESTINATION ${CMAKE_INSTALL_DATADIR}/deckland)
# `deckland plot` and `deckland replay` look for share/deckland/tools beside bin/.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/tools/plot ${PROJECT_SOURCE_DIR}/tools/replay
        DESTINATION ${CMAKE_INSTALL_DATADIR}/deckland/tools)

set(DECKLAND_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/deckland)
install(EXPORT deckland-targets NAMESPACE deckland:: DESTINATION ${DECKLAND_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/deckland-config.cmake.in
                              ${PROJECT_BINARY_DIR}/deckland-config.cmake
                              INSTALL_DESTINATION ${DECKLAND_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/deckland-config-version.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/deckland-config.cmake
              ${PROJECT_BINARY_DIR}/deckland-config-version.cmake
              ${PROJECT_SOURCE_DIR}/cmake/alglib_target.cmake
        DESTINATION ${DECKLAND_CMAKE_DIR})

# The installed package, used by a program of its own (examples/plan_one_landing). In a
# sanitizer build the program is built with this build's compiler and sanitizers, whose
# runtime the installed static libraries need.
if(DECKLAND_BUILD_TESTS AND TARGET deckland)
  add_test(NAME install_consumer
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
                   -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${PROJECT_BINARY_DIR}/install-consumer
                   -DCXX=${CMAKE_CXX_COMPILER} -DSANITIZE=${deckland_sanitize}
                   -P ${PROJECT_SOURCE_DIR}/cmake/install_consumer_test.cmake)
  set_tests_properties(install_consumer PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
endif()
