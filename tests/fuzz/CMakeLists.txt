# abt-pomdp-fuzz: the libFuzzer target for the .pomdp reader. Added by the
# top-level CMakeLists.txt when ABT_BUILD_FUZZERS is ON; scripts/fuzz.sh
# configures a build folder of its own for it, builds it and runs it.
#
# libFuzzer steers by coverage, so the reader must be compiled with
# -fsanitize=fuzzer-no-link. abt_pomdp_file itself is left as the rest of the
# tree builds it (its tests, examples and an install must not need the fuzzer
# and sanitizer runtimes): the target links an instrumented copy,
# abt_pomdp_file_fuzz, made from abt_pomdp_file's own sources, include folders,
# definitions and link libraries, so it follows that target as it changes.

if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR
    "ABT_BUILD_FUZZERS=ON needs Clang with libFuzzer (-DCMAKE_CXX_COMPILER=clang++), "
    "not ${CMAKE_CXX_COMPILER_ID}. scripts/fuzz.sh configures such a build.")
endif()
if(NOT TARGET abt_pomdp_file)
  message(FATAL_ERROR "ABT_BUILD_FUZZERS=ON needs abt::pomdp_file (ABT_BUILD_POMDP_FILE=ON)")
endif()

# Recover nothing: a UBSan report must stop the run for libFuzzer to see it.
# _GLIBCXX_ASSERTIONS bounds-checks the standard containers, which ASan alone
# misses inside a vector's capacity.
set(_abt_fuzz_common_flags -fno-sanitize-recover=all -fno-omit-frame-pointer)
set(_abt_fuzz_definitions _GLIBCXX_ASSERTIONS)

# A clear message now beats an undefined-symbol error at link time: Debian
# ships libFuzzer in libclang-rt-dev, apart from clang.
include(CheckCXXSourceCompiles)
set(CMAKE_REQUIRED_FLAGS "-fsanitize=fuzzer,address,undefined")
set(CMAKE_REQUIRED_LINK_OPTIONS "-fsanitize=fuzzer,address,undefined")
check_cxx_source_compiles([=[
#include <cstddef>
#include <cstdint>
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }
]=] ABT_HAVE_LIBFUZZER)
unset(CMAKE_REQUIRED_FLAGS)
unset(CMAKE_REQUIRED_LINK_OPTIONS)
if(NOT ABT_HAVE_LIBFUZZER)
  message(FATAL_ERROR
    "${CMAKE_CXX_COMPILER} cannot link -fsanitize=fuzzer,address,undefined programs: "
    "install libFuzzer and the sanitizer runtimes (Debian: clang libclang-rt-dev, "
    "which scripts/install-deps.sh lists)")
endif()

# The dependencies (zlib, pugixml) found as models/pomdp_file finds them: its
# imported targets are visible only below that folder.
macro(abt_pomdp_file_find)
  find_package(${ARGV} REQUIRED)
endmacro()
include("${PROJECT_SOURCE_DIR}/cmake/abtPomdpFileDependencies.cmake")

# The instrumented copy of abt_pomdp_file.
get_target_property(_abt_fuzz_source_dir abt_pomdp_file SOURCE_DIR)
get_target_property(_abt_fuzz_sources abt_pomdp_file SOURCES)
set(_abt_fuzz_library_sources "")
foreach(_abt_source IN LISTS _abt_fuzz_sources)
  cmake_path(ABSOLUTE_PATH _abt_source BASE_DIRECTORY "${_abt_fuzz_source_dir}")
  list(APPEND _abt_fuzz_library_sources "${_abt_source}")
endforeach()
add_library(abt_pomdp_file_fuzz STATIC ${_abt_fuzz_library_sources})
foreach(_abt_property IN ITEMS
    INCLUDE_DIRECTORIES INTERFACE_INCLUDE_DIRECTORIES
    COMPILE_DEFINITIONS INTERFACE_COMPILE_DEFINITIONS
    COMPILE_OPTIONS INTERFACE_COMPILE_OPTIONS
    COMPILE_FEATURES INTERFACE_COMPILE_FEATURES
    LINK_LIBRARIES INTERFACE_LINK_LIBRARIES)
  get_target_property(_abt_value abt_pomdp_file ${_abt_property})
  if(_abt_value)
    set_property(TARGET abt_pomdp_file_fuzz APPEND PROPERTY ${_abt_property} "${_abt_value}")
  endif()
endforeach()
target_compile_options(abt_pomdp_file_fuzz PRIVATE
  -fsanitize=fuzzer-no-link,address,undefined ${_abt_fuzz_common_flags})
target_compile_definitions(abt_pomdp_file_fuzz PRIVATE ${_abt_fuzz_definitions})

add_executable(abt-pomdp-fuzz pomdp_reader_fuzz.cpp)
target_link_libraries(abt-pomdp-fuzz PRIVATE abt_pomdp_file_fuzz abt_warnings)
target_compile_options(abt-pomdp-fuzz PRIVATE
  -fsanitize=fuzzer,address,undefined ${_abt_fuzz_common_flags})
target_compile_definitions(abt-pomdp-fuzz PRIVATE ${_abt_fuzz_definitions})
target_link_options(abt-pomdp-fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
