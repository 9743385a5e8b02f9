# abt::sar_sim: the mission simulator of the UAV victim search. The world's
# truth (victim, look-alikes, wind, GNSS error), the simulated detector and
# autopilot, SimulatedVehicle (the flight layer's vehicle interfaces over
# them), the mission runs (the flight controller flying SimulatedVehicle),
# the paper's evaluation, and the reports and pictures. It builds on the
# flight layer; nothing in the library depends on it.

include("${PROJECT_SOURCE_DIR}/cmake/abtSarSimDependencies.cmake")

add_library(abt_sar_sim STATIC
  src/autopilot.cpp
  src/detector.cpp
  src/evaluation.cpp
  src/mission.cpp
  src/report.cpp
  src/scenario.cpp
  src/vehicle.cpp
  src/world.cpp)
add_library(abt::sar_sim ALIAS abt_sar_sim)
set_target_properties(abt_sar_sim PROPERTIES
  EXPORT_NAME sar_sim
  OUTPUT_NAME abt_sar_sim
  POSITION_INDEPENDENT_CODE ON)
target_include_directories(abt_sar_sim PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# The scenario's world section is read with the flight layer's YAML helper
# (a private header of that layer, compiled into abt::sar_flight).
target_include_directories(abt_sar_sim PRIVATE
  "$<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/models/sar_flight/src>")
target_link_libraries(abt_sar_sim
  PUBLIC abt_sar_flight
  PRIVATE abt::support yaml-cpp nlohmann_json::nlohmann_json Threads::Threads
          $<BUILD_INTERFACE:abt_warnings> $<BUILD_INTERFACE:abt_sanitize>)

abt_install_component(sar_sim STEM SarSim
  TARGETS abt_sar_sim
  INCLUDE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/include"
  FIND_DEPENDENCIES "${PROJECT_SOURCE_DIR}/cmake/abtSarSimDependencies.cmake")
