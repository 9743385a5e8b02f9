# abt::sar, the model: a test file per part (with the paper's numbers), the
# model, its model changes and its run of the conformance battery. The
# paper's problem comes from the flight layer's built-in scenario file, so
# the binary links abt::sar_flight for default_scenario() (the model itself
# does not).

abt_add_gtest(NAME abt_sar_tests
  SOURCES
    camera_test.cpp
    image_test.cpp
    footprint_map_test.cpp
    occupancy_test.cpp
    reward_test.cpp
    confidence_test.cpp
    geodesy_test.cpp
    polygon_test.cpp
    victim_search_test.cpp
    conformance_test.cpp
    changes_test.cpp
    sweep_test.cpp
  LIBS abt::sar abt::sar_flight
  LABELS sar)
# The conformance battery lives in tests/support/.
target_include_directories(abt_sar_tests PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/..")

# Boost.Geometry is the footprint test's independent point-in-polygon check;
# the occupancy tests write and read OctoMap files through OctoMap itself.
find_package(Boost 1.71 REQUIRED)
target_link_libraries(abt_sar_tests PRIVATE Boost::headers octomap)
