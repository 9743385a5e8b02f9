# A consumer that vendors abt with add_subdirectory: abt is not the top-level
# project here, so its tests, benchmarks, examples and install rules must stay
# off, and its targets must be usable under their namespaced names.
cmake_minimum_required(VERSION 3.25)
project(abt_add_subdirectory_test LANGUAGES CXX)

set(ABT_SOURCE_DIR "" CACHE PATH "abt's source tree")
set(ABT_PACKAGE_COMMON "" CACHE PATH "Folder of the shared consumer sources")
option(ABT_EXPECT_CLASSIC "Require the classic models component" ON)
if(NOT EXISTS "${ABT_SOURCE_DIR}/CMakeLists.txt")
  message(FATAL_ERROR "set ABT_SOURCE_DIR to abt's source tree (got '${ABT_SOURCE_DIR}')")
endif()

add_subdirectory("${ABT_SOURCE_DIR}" abt)

foreach(_opt IN ITEMS ABT_BUILD_TESTS ABT_BUILD_BENCHMARKS ABT_BUILD_EXAMPLES ABT_INSTALL)
  if(${_opt})
    message(FATAL_ERROR "${_opt} is ON although abt is not the top-level project")
  endif()
endforeach()
set(_targets abt::core)
if(ABT_EXPECT_CLASSIC)
  list(APPEND _targets abt::classic)
endif()
foreach(target IN LISTS _targets)
  if(NOT TARGET ${target})
    message(FATAL_ERROR "add_subdirectory(abt) did not define ${target}")
  endif()
endforeach()
if(TARGET abt-bench)
  message(FATAL_ERROR "abt-bench was added although benchmarks are off")
endif()

add_executable(consumer "${ABT_PACKAGE_COMMON}/consumer_main.cpp")
target_include_directories(consumer PRIVATE "${ABT_PACKAGE_COMMON}")
target_link_libraries(consumer PRIVATE ${_targets})
if(ABT_EXPECT_CLASSIC)
  target_compile_definitions(consumer PRIVATE ABT_TEST_CLASSIC)
endif()
