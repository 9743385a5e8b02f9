# A consumer of an installed abt: it knows only the install prefix (through
# CMAKE_PREFIX_PATH), as a user's project would.
cmake_minimum_required(VERSION 3.25)
project(abt_find_package_test LANGUAGES CXX)

# Set by the CTest registration (tests/package/CMakeLists.txt).
set(ABT_EXPECTED_PREFIX "" CACHE PATH "The prefix abt must be found in")
set(ABT_EXPECTED_VERSION "" CACHE STRING "The version the found abt must report")
option(ABT_EXPECT_CLASSIC "Require the classic models component" OFF)
option(ABT_EXPECT_POMDP_FILE "Require the .pomdp / .pomdpx reader component" OFF)
option(ABT_EXPECT_SAR "Require the SAR model component" OFF)
option(ABT_EXPECT_SUPPORT "Require the support component (abt::support)" OFF)
set(ABT_PACKAGE_COMMON "" CACHE PATH "Folder of the shared consumer sources")

find_package(abt CONFIG REQUIRED)
message(STATUS "Found abt ${abt_VERSION} in ${abt_DIR} (components: ${abt_COMPONENTS})")

if(ABT_EXPECTED_PREFIX)
  file(REAL_PATH "${ABT_EXPECTED_PREFIX}" _expected)
  file(REAL_PATH "${abt_DIR}" _found)
  string(FIND "${_found}" "${_expected}/" _at)
  if(NOT _at EQUAL 0)
    message(FATAL_ERROR "abt was found in ${_found}, not under the test prefix ${_expected}")
  endif()
endif()
if(ABT_EXPECTED_VERSION AND NOT abt_VERSION VERSION_EQUAL ABT_EXPECTED_VERSION)
  message(FATAL_ERROR "found abt ${abt_VERSION}, expected ${ABT_EXPECTED_VERSION}")
endif()
if(NOT TARGET abt::core)
  message(FATAL_ERROR "find_package(abt) did not define abt::core")
endif()
if(ABT_EXPECT_CLASSIC)
  if(NOT TARGET abt::classic)
    message(FATAL_ERROR "find_package(abt) did not define abt::classic")
  endif()
  # Asking for the component by name must work too.
  find_package(abt CONFIG REQUIRED COMPONENTS core classic)
endif()
# Each expected component asked for by name must define its target. The
# static libraries' private dependencies are the consumer's link dependencies,
# so they must be found too: pomdp_file's zlib and pugixml, sar's packages and
# abt::support, which sar links.
foreach(_component IN ITEMS pomdp_file sar support)
  string(TOUPPER "${_component}" _upper)
  if(ABT_EXPECT_${_upper})
    find_package(abt CONFIG REQUIRED COMPONENTS ${_component})
    if(NOT TARGET abt::${_component})
      message(FATAL_ERROR
        "find_package(abt COMPONENTS ${_component}) did not define abt::${_component}")
    endif()
  endif()
endforeach()

# A component that does not exist must be reported, not silently accepted.
find_package(abt CONFIG QUIET COMPONENTS no_such_component)
if(abt_FOUND)
  message(FATAL_ERROR "find_package(abt COMPONENTS no_such_component) succeeded")
endif()

add_executable(consumer "${ABT_PACKAGE_COMMON}/consumer_main.cpp")
target_include_directories(consumer PRIVATE "${ABT_PACKAGE_COMMON}")
target_link_libraries(consumer PRIVATE abt::core)
foreach(_component IN ITEMS classic pomdp_file sar support)
  string(TOUPPER "${_component}" _upper)
  if(ABT_EXPECT_${_upper})
    target_link_libraries(consumer PRIVATE abt::${_component})
    target_compile_definitions(consumer PRIVATE ABT_TEST_${_upper})
  endif()
endforeach()
