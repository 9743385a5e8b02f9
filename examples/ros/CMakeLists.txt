# The ROS 1 binding of the flight controller (abt::sar_flight):
#   abt-sar-node  the planner node between MAVROS and a person detector
#   abt-sim-uav   the integration test's UAV and detector (SimulatedVehicle)
# ROS is found the Debian way, through the pkg-config files of its -dev
# packages (libroscpp-dev, libstd-msgs-dev, libgeometry-msgs-dev,
# libros-rosgraph-msgs-dev; scripts/install-deps.sh installs them), with plain
# CMake: no catkin. Without them this folder builds nothing; the rest of abt
# never needs ROS.

set(_abt_ros_modules roscpp std_msgs geometry_msgs rosgraph_msgs)
set(_abt_ros_missing "")
find_package(PkgConfig QUIET)
if(NOT PkgConfig_FOUND)
  set(_abt_ros_missing "pkg-config")
else()
  foreach(_abt_ros_module IN LISTS _abt_ros_modules)
    pkg_check_modules(_abt_ros_probe_${_abt_ros_module} QUIET ${_abt_ros_module})
    if(NOT _abt_ros_probe_${_abt_ros_module}_FOUND)
      list(APPEND _abt_ros_missing ${_abt_ros_module})
    endif()
  endforeach()
endif()
if(_abt_ros_missing)
  list(JOIN _abt_ros_missing ", " _abt_ros_missing_text)
  message(STATUS "examples/ros: ROS 1 packages not found (${_abt_ros_missing_text}); "
                 "the ROS binding and its test are not built")
  # The test suite says so too: the integration test is listed as skipped.
  if(ABT_BUILD_TESTS)
    add_test(NAME ros_integration
      COMMAND bash -c "echo 'SKIP: the ROS 1 packages were not found when abt was configured \
(${_abt_ros_missing_text}); install them with scripts/install-deps.sh and configure again'; exit 77")
    set_tests_properties(ros_integration PROPERTIES SKIP_RETURN_CODE 77 LABELS "ros;slow")
  endif()
  return()
endif()

# One imported target for all four. Its include folders are SYSTEM for the
# targets that link it (CMake's rule for imported targets), so warnings in the
# ROS headers do not fail -Werror.
pkg_check_modules(ABT_ROS1 REQUIRED QUIET IMPORTED_TARGET ${_abt_ros_modules})
message(STATUS "examples/ros: ROS 1 found (roscpp ${ABT_ROS1_roscpp_VERSION})")
find_package(Threads REQUIRED)

add_executable(abt-sar-node abt_sar_node.cpp)
target_link_libraries(abt-sar-node PRIVATE abt::sar_flight PkgConfig::ABT_ROS1 Threads::Threads
                                           abt_warnings abt_sanitize)

add_executable(abt-sim-uav sim_uav_node.cpp)
target_link_libraries(abt-sim-uav PRIVATE abt::sar_sim PkgConfig::ABT_ROS1 Threads::Threads
                                          abt_warnings abt_sanitize)

# The integration test: a real roscore, simulated time, both nodes, the
# built-in scenario in hybrid mode with victim L1. It exits 77 (skipped) where
# roscore is not installed. It runs alone (RUN_SERIAL) because the planner
# must keep up with the simulation's clock.
if(ABT_BUILD_TESTS)
  add_test(NAME ros_integration
    COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/test_integration.sh"
            "$<TARGET_FILE:abt-sar-node>" "$<TARGET_FILE:abt-sim-uav>"
            "${PROJECT_SOURCE_DIR}/models/sar_flight/onboard/test_hybrid.yaml")
  set_tests_properties(ros_integration PROPERTIES
    SKIP_RETURN_CODE 77
    LABELS "ros;slow"
    RUN_SERIAL TRUE
    TIMEOUT 300)
endif()
