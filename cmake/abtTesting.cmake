# Test helpers for abt's own test suites; the top level includes this file
# when ABT_BUILD_TESTS is on, before adding any folder, so that every folder
# with tests (tests/, benchmarks/tests/, ...) can use abt_add_gtest.
# GoogleTest comes from the system (Debian: libgtest-dev, libgmock-dev; see
# scripts/install-deps.sh).

include_guard(GLOBAL)

find_package(GTest REQUIRED)
include(GoogleTest)

# abt_add_gtest(NAME <name> SOURCES <file>... [LIBS <target>...] [LABELS <label>...])
#
# One GoogleTest executable linked to gtest_main, the given libraries and
# abt's private warning and sanitizer settings; each TEST in it becomes one
# CTest test, named after the binary: abt_sar_flight_tests' Guard.Passes is
# sar_flight.Guard.Passes. Discovery runs when the tests run (PRE_TEST), so
# building does not execute test binaries. Give each binary its component's
# label (core, classic, pomdp_file, sar, flight, simulator, onboard, ...), so
# that `ctest -L core` runs one part; label long-running tests `slow` as well:
# `ctest -LE slow` then skips them, and scripts/test.sh runs them all.
function(abt_add_gtest)
  cmake_parse_arguments(PARSE_ARGV 0 arg "" "NAME" "SOURCES;LIBS;LABELS")
  if(arg_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "abt_add_gtest: unknown arguments: ${arg_UNPARSED_ARGUMENTS}")
  endif()
  if(NOT arg_NAME)
    message(FATAL_ERROR "abt_add_gtest: NAME is required")
  endif()
  if(NOT arg_SOURCES)
    message(FATAL_ERROR "abt_add_gtest(${arg_NAME}): SOURCES is required")
  endif()

  add_executable(${arg_NAME} ${arg_SOURCES})
  target_link_libraries(${arg_NAME} PRIVATE
    GTest::gtest_main ${arg_LIBS} abt_warnings abt_sanitize)

  string(REGEX REPLACE "^abt_(.*)_tests$" "\\1" prefix "${arg_NAME}")
  gtest_discover_tests(${arg_NAME}
    TEST_PREFIX "${prefix}."
    DISCOVERY_MODE PRE_TEST
    TEST_LIST ${arg_NAME}_TESTS)

  # Labels go on through a CTest include file that runs after discovery:
  # gtest_discover_tests(PROPERTIES LABELS a;b) splits the list in PRE_TEST
  # mode (CMake 3.25), so only the first label would stick.
  if(arg_LABELS)
    set(labels_file "${CMAKE_CURRENT_BINARY_DIR}/${arg_NAME}_labels.cmake")
    file(WRITE "${labels_file}"
      "foreach(test IN LISTS ${arg_NAME}_TESTS)\n"
      "  set_tests_properties(\"\${test}\" PROPERTIES LABELS \"${arg_LABELS}\")\n"
      "endforeach()\n")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${labels_file}")
  endif()
endfunction()
