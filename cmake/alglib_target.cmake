# ALGLIB (Debian's libalglib-dev) ships a Find-style config that sets ALGLIB_LIB and
# ALGLIB_INCLUDE_DIRS; wrap it in the imported target ALGLIB::alglib. Used by the build
# and by the installed deckland-config.cmake.
if(ALGLIB_FOUND AND NOT TARGET ALGLIB::alglib)
  add_library(ALGLIB::alglib UNKNOWN IMPORTED)
  set_target_properties(ALGLIB::alglib PROPERTIES
    IMPORTED_LOCATION "${ALGLIB_LIB}"
    INTERFACE_INCLUDE_DIRECTORIES "${ALGLIB_INCLUDE_DIRS}")
  # ALGLIB's headers are not warning-clean: include them as system headers.
  set_target_properties(ALGLIB::alglib PROPERTIES
    INTERFACE_SYSTEM_INCLUDE_DIRECTORIES "${ALGLIB_INCLUDE_DIRS}")
endif()
