# abt::classic: Tiger, Tag and RockSample. Header-only; nothing beyond the core.

add_library(abt_classic INTERFACE)
add_library(abt::classic ALIAS abt_classic)
set_target_properties(abt_classic PROPERTIES EXPORT_NAME classic)
target_link_libraries(abt_classic INTERFACE abt_core)
target_include_directories(abt_classic INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)

if(ABT_INSTALL)
  include("${PROJECT_SOURCE_DIR}/cmake/abtInstall.cmake")
  abt_install_component(TARGET abt_classic EXPORT abtClassicTargets
    HEADERS "${CMAKE_CURRENT_SOURCE_DIR}/include")
endif()
