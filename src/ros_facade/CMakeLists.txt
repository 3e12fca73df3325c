# ros_facade/: the C++17-clean interface the ROS 1 packages (ros/) reach deckland through
# (include/deckland/ros_facade/facade.hpp). A shared library that links the deckland modules
# privately and exports only the facade, so the ROS side, which must compile as C++17, sees
# nothing of deckland's C++20 headers. GeographicLib (Debian's libgeographiclib-dev) gives the
# local ENU plane of the GNSS fixes.
find_library(DECKLAND_GEOGRAPHICLIB GeographicLib REQUIRED)

file(GLOB DECKLAND_ROS_FACADE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(deckland_ros_facade SHARED ${DECKLAND_ROS_FACADE_SOURCES})
add_library(deckland::ros_facade ALIAS deckland_ros_facade)
target_include_directories(deckland_ros_facade PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                                      $<INSTALL_INTERFACE:include>)
target_link_libraries(deckland_ros_facade PRIVATE deckland::app ${DECKLAND_GEOGRAPHICLIB}
                                                  deckland_warnings)
set_target_properties(deckland_ros_facade PROPERTIES
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON EXPORT_NAME ros_facade
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
target_link_options(deckland_ros_facade PRIVATE -Wl,--exclude-libs,ALL)
# Everything the library needs is linked in (--no-undefined), except in sanitizer builds:
# clang links the sanitizers' runtime into executables only, so the library leaves its
# symbols to the program that loads it.
if(deckland_sanitize STREQUAL "")
  target_link_options(deckland_ros_facade PRIVATE -Wl,--no-undefined)
endif()
install(TARGETS deckland_ros_facade EXPORT deckland-targets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})

# The facade header compiles as C++17 with every warning, on its own: the ROS packages'
# contract, checked in every build (not only where ROS is installed).
add_library(deckland_ros_facade_cxx17_check OBJECT test/cxx17_check.cpp)
target_include_directories(deckland_ros_facade_cxx17_check PRIVATE ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(deckland_ros_facade_cxx17_check PRIVATE deckland_warnings)
set_target_properties(deckland_ros_facade_cxx17_check PROPERTIES CXX_STANDARD 17)

# The same sources as a static library with the internal headers (convert.hpp) and default
# visibility, for what reaches the conversions directly: ros_facade_test and the fuzz target
# ros_messages (fuzz/). Not installed; the shared library above stays the only product.
if(DECKLAND_BUILD_TESTS OR DECKLAND_FUZZ)
  add_library(deckland_ros_facade_internal STATIC ${DECKLAND_ROS_FACADE_SOURCES})
  target_include_directories(deckland_ros_facade_internal PUBLIC ${PROJECT_SOURCE_DIR}/include
                                                                 ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(deckland_ros_facade_internal PUBLIC deckland::app ${DECKLAND_GEOGRAPHICLIB}
                                                     PRIVATE deckland_warnings)
endif()

file(GLOB DECKLAND_ROS_FACADE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/*_test.cpp)
if(DECKLAND_ROS_FACADE_TESTS)
  # The conversions are tested through the internal header.
  deckland_test(ros_facade_test SOURCES ${DECKLAND_ROS_FACADE_TESTS}
                DEPS deckland_ros_facade_internal)
endif()
