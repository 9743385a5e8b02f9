# abt::sar: the UAV victim-search model of Sandino et al. 2022 and its parts
# (camera footprint and image projection, footprint map, occupancy, geodesy,
# reward, confidence, VictimSearchModel). A compiled library: GeographicLib
# and OctoMap stay in its sources; Eigen appears in its headers. The flight
# layer (models/sar_flight) and the simulator (models/sar_sim) build on it;
# it knows neither (docs/ARCHITECTURE.md).

include("${PROJECT_SOURCE_DIR}/cmake/abtSarDependencies.cmake")

add_library(abt_sar STATIC
  src/camera.cpp
  src/footprint_map.cpp
  src/geodesy.cpp
  src/image.cpp
  src/occupancy.cpp
  src/polygon.cpp
  src/victim_search.cpp)
add_library(abt::sar ALIAS abt_sar)
set_target_properties(abt_sar PROPERTIES
  EXPORT_NAME sar
  OUTPUT_NAME abt_sar
  POSITION_INDEPENDENT_CODE ON)
target_include_directories(abt_sar PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(abt_sar
  PUBLIC abt_core Eigen3::Eigen
  PRIVATE GeographicLib::GeographicLib octomap
          $<BUILD_INTERFACE:abt_warnings> $<BUILD_INTERFACE:abt_sanitize>)
target_compile_features(abt_sar PUBLIC cxx_std_20)

abt_install_component(sar STEM Sar
  TARGETS abt_sar
  INCLUDE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/include"
  FIND_DEPENDENCIES "${PROJECT_SOURCE_DIR}/cmake/abtSarDependencies.cmake"
  CMAKE_FILES "${PROJECT_SOURCE_DIR}/cmake/FindGeographicLib.cmake")
