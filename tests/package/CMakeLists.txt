# The two ways a project consumes abt, each built and run as a separate CMake
# project from the test suite:
#
#   package.install           installs this build tree into a scratch prefix
#   package.find_package      find_package(abt) against that prefix only
#   package.add_subdirectory  add_subdirectory() on the source tree
#
# The consumers are configured with the same generator, compiler and build type
# as this tree. Both plan with the solver on a toy problem (common/), and use
# each component this tree builds (classic, pomdp_file, sar, support).

set(_abt_pkg_common "${CMAKE_CURRENT_SOURCE_DIR}/common")
set(_abt_pkg_prefix "${CMAKE_CURRENT_BINARY_DIR}/prefix")

set(_abt_pkg_generator --build-generator "${CMAKE_GENERATOR}")
if(CMAKE_GENERATOR_PLATFORM)
  list(APPEND _abt_pkg_generator --build-generator-platform "${CMAKE_GENERATOR_PLATFORM}")
endif()
if(CMAKE_GENERATOR_TOOLSET)
  list(APPEND _abt_pkg_generator --build-generator-toolset "${CMAKE_GENERATOR_TOOLSET}")
endif()
if(CMAKE_MAKE_PROGRAM)
  list(APPEND _abt_pkg_generator --build-makeprogram "${CMAKE_MAKE_PROGRAM}")
endif()
get_property(_abt_multi_config GLOBAL PROPERTY GENERATOR_IS_MULTI_CONFIG)
if(_abt_multi_config)
  list(APPEND _abt_pkg_generator --build-config $<CONFIG>)
endif()

set(_abt_pkg_options
  "-DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}"
  "-DCMAKE_BUILD_TYPE=$<CONFIG>"
  "-DABT_PACKAGE_COMMON=${_abt_pkg_common}")
# A sanitized build installs sanitized static libraries (abt::sar), which only
# a consumer linked with the same runtime can use.
if(ABT_SANITIZE)
  list(APPEND _abt_pkg_options
    "-DCMAKE_CXX_FLAGS=${_abt_sanitize_flags_text}"
    "-DCMAKE_EXE_LINKER_FLAGS=${_abt_sanitize_flags_text}")
endif()
if(CMAKE_CXX_COMPILER_LAUNCHER)
  list(APPEND _abt_pkg_options "-DCMAKE_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}")
endif()

set(_abt_expect_classic OFF)
if(TARGET abt::classic)
  set(_abt_expect_classic ON)
endif()
set(_abt_expect_pomdp_file OFF)
if(TARGET abt::pomdp_file)
  set(_abt_expect_pomdp_file ON)
endif()
set(_abt_expect_sar OFF)
set(_abt_pkg_run consumer)
if(TARGET abt::sar)
  set(_abt_expect_sar ON)
  # The SAR model has a consumer of its own (linked with abt::sar alone).
  set(_abt_pkg_run sh -c "./consumer && ./sar_model_consumer")
endif()
set(_abt_expect_support OFF)
if(TARGET abt::support)
  set(_abt_expect_support ON)
endif()

if(ABT_INSTALL)
  add_test(NAME package.install
    COMMAND "${CMAKE_COMMAND}"
      "-DBUILD_DIR=${PROJECT_BINARY_DIR}"
      "-DPREFIX=${_abt_pkg_prefix}"
      "-DCONFIG=$<CONFIG>"
      "-DEXPECT_POMDP_FILE=${_abt_expect_pomdp_file}"
      "-DEXPECT_SUPPORT=${_abt_expect_support}"
      -P "${CMAKE_CURRENT_SOURCE_DIR}/install_tree.cmake")
  set_tests_properties(package.install PROPERTIES
    FIXTURES_SETUP abt_package_installed
    LABELS package
    TIMEOUT 300)

  add_test(NAME package.find_package
    COMMAND "${CMAKE_CTEST_COMMAND}"
      --build-and-test
        "${CMAKE_CURRENT_SOURCE_DIR}/find_package_test"
        "${CMAKE_CURRENT_BINARY_DIR}/find_package_test"
      ${_abt_pkg_generator}
      --build-options
        ${_abt_pkg_options}
        "-DCMAKE_PREFIX_PATH=${_abt_pkg_prefix}"
        -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF
        -DCMAKE_FIND_USE_SYSTEM_PACKAGE_REGISTRY=OFF
        "-DABT_EXPECTED_PREFIX=${_abt_pkg_prefix}"
        "-DABT_EXPECTED_VERSION=${PROJECT_VERSION}"
        "-DABT_EXPECT_CLASSIC=${_abt_expect_classic}"
        "-DABT_EXPECT_POMDP_FILE=${_abt_expect_pomdp_file}"
        "-DABT_EXPECT_SAR=${_abt_expect_sar}"
        "-DABT_EXPECT_SUPPORT=${_abt_expect_support}"
      --test-command ${_abt_pkg_run})
  set_tests_properties(package.find_package PROPERTIES
    FIXTURES_REQUIRED abt_package_installed
    LABELS package
    TIMEOUT 1200)
else()
  message(STATUS "abt: ABT_INSTALL is OFF, so the find_package consumer test is skipped")
endif()

add_test(NAME package.add_subdirectory
  COMMAND "${CMAKE_CTEST_COMMAND}"
    --build-and-test
      "${CMAKE_CURRENT_SOURCE_DIR}/add_subdirectory_test"
      "${CMAKE_CURRENT_BINARY_DIR}/add_subdirectory_test"
    ${_abt_pkg_generator}
    --build-options
      ${_abt_pkg_options}
      "-DABT_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
      "-DABT_EXPECT_CLASSIC=${_abt_expect_classic}"
      "-DABT_EXPECT_POMDP_FILE=${_abt_expect_pomdp_file}"
      "-DABT_EXPECT_SAR=${_abt_expect_sar}"
      "-DABT_EXPECT_SUPPORT=${_abt_expect_support}"
    --test-command ${_abt_pkg_run})
# It builds abt's libraries again inside the consumer (nine targets since the
# SAR plugin's split): 600 s was seen to run out on a loaded 2-core machine.
set_tests_properties(package.add_subdirectory PROPERTIES
  LABELS package
  TIMEOUT 1200)
