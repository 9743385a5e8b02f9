# abt::sar_flight: the flight layer of the UAV victim search. The paper's
# three flight modes written once (the flight controller) over the pose,
# detector, setpoint and clock interfaces; the survey they fly (lawnmower,
# QGroundControl .plan); the setpoint guard; the scenario, detector-profile
# and onboard configuration files. It builds on the model (abt::sar) and
# knows nothing of the simulator; bindings to real vehicles (examples/ros)
# depend on it. yaml-cpp, nlohmann-json, Boost.Geometry and Threads stay in
# its sources.

include("${PROJECT_SOURCE_DIR}/cmake/abtSarFlightDependencies.cmake")

# The shipped default scenario, compiled in so that the library and the
# programs run the paper's trial without a file.
set(_abt_sar_default "${CMAKE_CURRENT_SOURCE_DIR}/scenarios/paper_field_trial.yaml")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${_abt_sar_default}")
file(READ "${_abt_sar_default}" ABT_SAR_DEFAULT_SCENARIO)
if(ABT_SAR_DEFAULT_SCENARIO MATCHES "\\)abt_scenario\"")
  message(FATAL_ERROR "${_abt_sar_default} contains the raw-string delimiter )abt_scenario\"")
endif()
configure_file(src/default_scenario.cpp.in
  "${CMAKE_CURRENT_BINARY_DIR}/default_scenario.cpp" @ONLY)

# The shipped detector profiles (detectors/), compiled in the same way, so
# that DetectorProfile::builtin needs no file.
foreach(_abt_sar_detector IN ITEMS rgb thermal)
  set(_abt_sar_detector_file "${CMAKE_CURRENT_SOURCE_DIR}/detectors/${_abt_sar_detector}.yaml")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${_abt_sar_detector_file}")
  string(TOUPPER "${_abt_sar_detector}" _abt_sar_detector_upper)
  file(READ "${_abt_sar_detector_file}" ABT_SAR_${_abt_sar_detector_upper}_DETECTOR)
  if(ABT_SAR_${_abt_sar_detector_upper}_DETECTOR MATCHES "\\)abt_detector\"")
    message(FATAL_ERROR "${_abt_sar_detector_file} contains the raw-string delimiter )abt_detector\"")
  endif()
endforeach()
configure_file(src/detector_profiles.cpp.in
  "${CMAKE_CURRENT_BINARY_DIR}/detector_profiles.cpp" @ONLY)

add_library(abt_sar_flight STATIC
  src/controller.cpp
  src/detection.cpp
  src/flight.cpp
  src/guard.cpp
  src/lawnmower.cpp
  src/onboard_config.cpp
  src/planner.cpp
  src/preset.cpp
  src/qgc_plan.cpp
  src/scenario.cpp
  src/vehicle.cpp
  src/yaml_field.cpp
  "${CMAKE_CURRENT_BINARY_DIR}/default_scenario.cpp"
  "${CMAKE_CURRENT_BINARY_DIR}/detector_profiles.cpp")
add_library(abt::sar_flight ALIAS abt_sar_flight)
set_target_properties(abt_sar_flight PROPERTIES
  EXPORT_NAME sar_flight
  OUTPUT_NAME abt_sar_flight
  POSITION_INDEPENDENT_CODE ON)
target_include_directories(abt_sar_flight PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(abt_sar_flight
  PUBLIC abt_sar
  PRIVATE yaml-cpp nlohmann_json::nlohmann_json Boost::headers Threads::Threads
          $<BUILD_INTERFACE:abt_warnings> $<BUILD_INTERFACE:abt_sanitize>)

if(ABT_INSTALL)
  install(FILES
    "${CMAKE_CURRENT_SOURCE_DIR}/scenarios/paper_field_trial.yaml"
    "${CMAKE_CURRENT_SOURCE_DIR}/scenarios/rotated_paddock.yaml"
    "${CMAKE_CURRENT_SOURCE_DIR}/scenarios/l_shaped_field.yaml"
    DESTINATION "${CMAKE_INSTALL_DATADIR}/abt/scenarios"
    COMPONENT abt_development)
  install(FILES
    "${CMAKE_CURRENT_SOURCE_DIR}/detectors/rgb.yaml"
    "${CMAKE_CURRENT_SOURCE_DIR}/detectors/thermal.yaml"
    DESTINATION "${CMAKE_INSTALL_DATADIR}/abt/detectors"
    COMPONENT abt_development)
endif()
abt_install_component(sar_flight STEM SarFlight
  TARGETS abt_sar_flight
  INCLUDE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/include"
  FIND_DEPENDENCIES "${PROJECT_SOURCE_DIR}/cmake/abtSarFlightDependencies.cmake")
