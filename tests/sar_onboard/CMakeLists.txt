# The flight controller flown as onboard (hard deadlines, a real thread for
# the planner) against the simulated vehicle: whole flights in the three
# modes and what it does on each fault.

abt_add_gtest(NAME abt_sar_onboard_tests
  SOURCES onboard_test.cpp
  LIBS abt::sar_sim
  LABELS onboard)
target_include_directories(abt_sar_onboard_tests PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/..")
