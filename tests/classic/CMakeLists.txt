# Tiger, Tag and RockSample: the conformance battery for each, and unit tests
# against hand-computed values and brute-force oracles; model changes
# (abt/change.hpp) with an exhaustive check of the affected() flags.

abt_add_gtest(NAME abt_classic_tests
  SOURCES
    conformance_test.cpp
    tiger_test.cpp
    tag_test.cpp
    rocksample_test.cpp
    changes_test.cpp
  LIBS abt::classic
  LABELS classic)
# The conformance battery lives in tests/support/.
target_include_directories(abt_classic_tests PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/..")
