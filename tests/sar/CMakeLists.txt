# abt::sar: a test file per part (with the paper's numbers), the scenario
# files, the model, and the model's run of the conformance battery.

abt_add_gtest(NAME abt_sar_tests
  SOURCES
    geodesy_test.cpp
    qgc_plan_test.cpp
    camera_test.cpp
    footprint_map_test.cpp
    occupancy_test.cpp
    reward_test.cpp
    confidence_test.cpp
    scenario_test.cpp
    victim_search_test.cpp
    conformance_test.cpp
    changes_test.cpp
    world_test.cpp
    detector_test.cpp
    autopilot_test.cpp
    lawnmower_test.cpp
    mission_test.cpp
    evaluation_test.cpp
    report_test.cpp
    onboard_test.cpp
  LIBS abt::sar)
target_compile_definitions(abt_sar_tests PRIVATE
  ABT_SAR_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  ABT_SAR_SCENARIOS="${PROJECT_SOURCE_DIR}/models/sar/scenarios"
  ABT_ONBOARD_CONFIGS="${PROJECT_SOURCE_DIR}/examples/ros/config")
# The conformance battery lives in tests/support/.
target_include_directories(abt_sar_tests PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/..")

# Boost.Geometry is the footprint test's independent point-in-polygon check;
# the occupancy tests write and read OctoMap files through OctoMap itself.
find_package(Boost 1.71 REQUIRED)
target_link_libraries(abt_sar_tests PRIVATE Boost::headers octomap)
