# abt::classic: Tiger, Tag and RockSample. Header-only; nothing beyond the core.

add_library(abt_classic INTERFACE)
add_library(abt::classic ALIAS abt_classic)
set_target_properties(abt_classic PROPERTIES EXPORT_NAME classic)
target_link_libraries(abt_classic INTERFACE abt_core)
target_include_directories(abt_classic INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)

if(ABT_INSTALL)
  # The top level sets ABT_INSTALL_CMAKEDIR (a packager may move it); the
  # fallback keeps this file usable on its own.
  if(NOT ABT_INSTALL_CMAKEDIR)
    set(ABT_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/abt")
  endif()

  install(DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}/include/abt"
    DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}"
    COMPONENT abt_development
    FILES_MATCHING PATTERN "*.hpp")

  install(TARGETS abt_classic EXPORT abtClassicTargets)
  install(EXPORT abtClassicTargets
    NAMESPACE abt::
    DESTINATION "${ABT_INSTALL_CMAKEDIR}"
    COMPONENT abt_development)
endif()
