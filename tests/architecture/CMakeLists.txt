# The layout's arrows (docs/ARCHITECTURE.md), checked on the tree's own
# #include lines, and on a small tree whose three files each cross one
# arrow, so that the check is seen to fail where it must.

add_test(NAME architecture.layers
  COMMAND "${CMAKE_COMMAND}" -DROOT=${PROJECT_SOURCE_DIR} -P
          "${PROJECT_SOURCE_DIR}/cmake/abtCheckLayers.cmake")
add_test(NAME architecture.crossing_is_refused
  COMMAND "${CMAKE_COMMAND}" -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/crossing -P
          "${PROJECT_SOURCE_DIR}/cmake/abtCheckLayers.cmake")
set_tests_properties(architecture.layers PROPERTIES LABELS "architecture")
# Each of the three crossings must be named.
set_tests_properties(architecture.crossing_is_refused PROPERTIES
  LABELS "architecture"
  PASS_REGULAR_EXPRESSION
  "include/abt/solver.hpp: the core may include only.*models/sar/src/model.cpp: the SAR model must not include <abt/sar/sim/world.hpp>.*models/sar_flight/src/flight.cpp: the SAR flight layer must not include <abt/sar/sim/vehicle.hpp>")
