# abt::sar_sim, the mission simulator: the world, the simulated detector and
# autopilot, whole missions in the three modes, the evaluation and the
# reports.

abt_add_gtest(NAME abt_sar_sim_tests
  SOURCES
    scenario_test.cpp
    world_test.cpp
    detector_test.cpp
    autopilot_test.cpp
    mission_test.cpp
    evaluation_test.cpp
    report_test.cpp
    shipped_scenarios_test.cpp
  LIBS abt::sar_sim
  LABELS simulator)
target_include_directories(abt_sar_sim_tests PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_compile_definitions(abt_sar_sim_tests PRIVATE
  ABT_SAR_FLIGHT_DIR="${PROJECT_SOURCE_DIR}/models/sar_flight")
