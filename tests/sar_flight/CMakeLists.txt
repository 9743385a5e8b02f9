# abt::sar_flight, the flight layer: scenario files, detector profiles, the
# survey (lawnmower, QGroundControl .plan), the setpoint guard and the
# onboard configuration. The flight controller's whole flights need a
# vehicle, so they are in tests/sar_onboard with the simulated one.

abt_add_gtest(NAME abt_sar_flight_tests
  SOURCES
    scenario_test.cpp
    detection_test.cpp
    qgc_plan_test.cpp
    lawnmower_test.cpp
    guard_test.cpp
    onboard_config_test.cpp
    preset_test.cpp
  LIBS abt::sar_flight
  LABELS flight)
target_include_directories(abt_sar_flight_tests PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/..")
# The written .plan is checked as JSON.
find_package(nlohmann_json 3.2 REQUIRED CONFIG)
target_link_libraries(abt_sar_flight_tests PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(abt_sar_flight_tests PRIVATE
  ABT_SAR_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  ABT_SAR_FLIGHT_DIR="${PROJECT_SOURCE_DIR}/models/sar_flight")
