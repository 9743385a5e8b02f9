cmake_minimum_required(VERSION 3.25)

project(abt
  VERSION 0.1.0
  DESCRIPTION "Adaptive Belief Tree: an online POMDP solver"
  LANGUAGES CXX)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
include(cmake/abtInstall.cmake)

# Everything that builds or installs more than the library defaults to on only
# when abt is the project being built, so that a parent project that does
# add_subdirectory(abt) gets the targets and nothing else.
option(ABT_BUILD_TESTS "Build the abt test suite" ${PROJECT_IS_TOP_LEVEL})
option(ABT_BUILD_BENCHMARKS "Build abt-bench and the micro-benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(ABT_BUILD_EXAMPLES "Build the examples" ${PROJECT_IS_TOP_LEVEL})
option(ABT_INSTALL "Generate the install rules and the CMake package" ${PROJECT_IS_TOP_LEVEL})
option(ABT_WARNINGS_AS_ERRORS "Turn warnings into errors in abt's own targets" OFF)
option(ABT_SANITIZE "Build abt's own targets with AddressSanitizer and UBSan" OFF)
option(ABT_BUILD_FUZZERS "Build abt-pomdp-fuzz, the .pomdp reader's libFuzzer target (Clang only; scripts/fuzz.sh)" OFF)

# Where the package files go; model components install their export sets here
# too, so that abtConfig.cmake finds them next to itself.
set(ABT_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/abt"
  CACHE STRING "Install folder of abt's CMake package files, relative to the prefix")
mark_as_advanced(ABT_INSTALL_CMAKEDIR)

# ---- abt::core ------------------------------------------------------------
# The solver, the model concepts and the budgets: header-only, standard
# library only.

add_library(abt_core INTERFACE)
add_library(abt::core ALIAS abt_core)
set_target_properties(abt_core PROPERTIES EXPORT_NAME core)
target_include_directories(abt_core INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(abt_core INTERFACE cxx_std_20)

# ---- private build settings -------------------------------------------------
# Linked PRIVATE by abt's own tests, benchmarks and examples only. They are not
# in any export set: a consumer's warning and sanitizer choices are its own.

add_library(abt_warnings INTERFACE)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(abt_warnings INTERFACE
    -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
    $<$<BOOL:${ABT_WARNINGS_AS_ERRORS}>:-Werror>)
elseif(MSVC)
  target_compile_options(abt_warnings INTERFACE
    /W4 /permissive-
    $<$<BOOL:${ABT_WARNINGS_AS_ERRORS}>:/WX>)
endif()

add_library(abt_sanitize INTERFACE)
if(ABT_SANITIZE)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    message(FATAL_ERROR "ABT_SANITIZE=ON needs GCC or Clang, not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  set(_abt_sanitize_flags
    -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_compile_options(abt_sanitize INTERFACE ${_abt_sanitize_flags})
  target_link_options(abt_sanitize INTERFACE ${_abt_sanitize_flags})
  # The same flags as one command-line string, for the package tests' consumers.
  string(JOIN " " _abt_sanitize_flags_text ${_abt_sanitize_flags})
endif()

# ---- components and the project's own parts ----------------------------------
# Each part is added only once its folder has a CMakeLists.txt, so the tree
# builds while parts are still being written.

# Testing is enabled before any folder is added, so that tests defined in
# benchmarks/ or examples/ are seen by CTest and can use abt_add_gtest.
if(ABT_BUILD_TESTS)
  enable_testing()
  include(cmake/abtTesting.cmake)
endif()

# abt::support (src/): what the programs and abt::sar_sim's reports share
# (formatting, tables, the progress bar, JSON lines, SVG). Before models/,
# since abt::sar links it.
if(EXISTS "${PROJECT_SOURCE_DIR}/src/CMakeLists.txt")
  add_subdirectory(src)
endif()

if(EXISTS "${PROJECT_SOURCE_DIR}/models/classic/CMakeLists.txt")
  add_subdirectory(models/classic)
endif()

# abt::pomdp_file (the .pomdp / .pomdpx readers) needs zlib and pugixml
# (scripts/install-deps.sh installs them); ABT_BUILD_POMDP_FILE=OFF leaves it out.
option(ABT_BUILD_POMDP_FILE "Build abt::pomdp_file, the .pomdp and .pomdpx readers" ON)
if(ABT_BUILD_POMDP_FILE AND EXISTS "${PROJECT_SOURCE_DIR}/models/pomdp_file/CMakeLists.txt")
  add_subdirectory(models/pomdp_file)
endif()

# The UAV victim search, in three parts (docs/ARCHITECTURE.md): abt::sar, the
# model (Eigen, OctoMap, GeographicLib); abt::sar_flight, the flight layer
# (yaml-cpp, nlohmann-json, Boost.Geometry); abt::sar_sim, the mission
# simulator. scripts/install-deps.sh installs what they need;
# ABT_BUILD_SAR=OFF leaves all three out.
option(ABT_BUILD_SAR "Build abt::sar, the UAV victim-search plugin, its flight layer and simulator" ON)
if(ABT_BUILD_SAR)
  foreach(part IN ITEMS sar sar_flight sar_sim)
    add_subdirectory(models/${part})
  endforeach()
endif()

if(ABT_BUILD_BENCHMARKS AND EXISTS "${PROJECT_SOURCE_DIR}/benchmarks/CMakeLists.txt")
  add_subdirectory(benchmarks)
endif()

if(ABT_BUILD_EXAMPLES AND EXISTS "${PROJECT_SOURCE_DIR}/examples/CMakeLists.txt")
  add_subdirectory(examples)
endif()

# The fuzz target copies abt_pomdp_file, so it comes after models/.
if(ABT_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()

# Last: tests/ checks targets that the folders above define.
if(ABT_BUILD_TESTS AND EXISTS "${PROJECT_SOURCE_DIR}/tests/CMakeLists.txt")
  add_subdirectory(tests)
endif()

# ---- install and package -------------------------------------------------------
# One export set per component (abtCoreTargets here, abtClassicTargets from
# models/classic, ...), all in ABT_INSTALL_CMAKEDIR; abtConfig.cmake includes
# the ones that were installed.

if(ABT_INSTALL)
  abt_install_component(core STEM Core
    TARGETS abt_core
    INCLUDE_DIR "${PROJECT_SOURCE_DIR}/include")

  configure_package_config_file(
    "${PROJECT_SOURCE_DIR}/cmake/abtConfig.cmake.in"
    "${PROJECT_BINARY_DIR}/abtConfig.cmake"
    INSTALL_DESTINATION "${ABT_INSTALL_CMAKEDIR}")
  write_basic_package_version_file(
    "${PROJECT_BINARY_DIR}/abtConfigVersion.cmake"
    COMPATIBILITY SameMajorVersion)
  install(FILES
    "${PROJECT_BINARY_DIR}/abtConfig.cmake"
    "${PROJECT_BINARY_DIR}/abtConfigVersion.cmake"
    DESTINATION "${ABT_INSTALL_CMAKEDIR}"
    COMPONENT abt_development)
endif()
