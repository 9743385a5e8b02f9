# abt-bench, the table-driven benchmark of the classic problems, and abt-micro,
# the Google Benchmark micro-benchmarks. Dependencies from the system (Debian:
# libcli11-dev, nlohmann-json3-dev, libbenchmark-dev; scripts/install-deps.sh).

find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)
find_package(benchmark CONFIG REQUIRED)

if(NOT TARGET abt::classic)
  message(FATAL_ERROR "abt: the benchmarks need abt::classic (models/classic/CMakeLists.txt)")
endif()

# ---- abt_bench_support: the pieces a test can link ---------------------------
# Statistics, the command line, the change-file reader, the JSON record. No
# model in it. Number and table formatting, the progress bar and the JSON
# lines writer are abt::support's (src/), which the other programs share.

add_library(abt_bench_support STATIC
  abt_bench/changes.cpp
  abt_bench/options.cpp
  abt_bench/report.cpp
  abt_bench/stats.cpp
  abt_bench/version.cpp)
target_include_directories(abt_bench_support PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(abt_bench_support
  PUBLIC abt::core abt::support nlohmann_json::nlohmann_json
  PRIVATE CLI11::CLI11 abt_warnings abt_sanitize)
# Only version.cpp sees the version and build type, so that changing them
# recompiles one file.
set_source_files_properties(abt_bench/version.cpp PROPERTIES COMPILE_DEFINITIONS
  "ABT_BENCH_VERSION=\"${PROJECT_VERSION}\";ABT_BENCH_BUILD_TYPE=\"$<CONFIG>\"")

# ---- abt_bench_problems: the problem table and the benchmark loop -------------

add_library(abt_bench_problems STATIC abt_bench/problems.cpp)
target_link_libraries(abt_bench_problems
  PUBLIC abt_bench_support
  PRIVATE abt::classic abt_warnings abt_sanitize)
# The sar row is there when abt::sar is built (ABT_BUILD_SAR, on by default).
if(TARGET abt::sar)
  target_link_libraries(abt_bench_problems PRIVATE abt::sar_flight)
  target_compile_definitions(abt_bench_problems PRIVATE ABT_BENCH_HAVE_SAR=1)
else()
  target_compile_definitions(abt_bench_problems PRIVATE ABT_BENCH_HAVE_SAR=0)
endif()
# The file row (--problem file --file PATH) is there when abt::pomdp_file is
# built (ABT_BUILD_POMDP_FILE, on by default).
if(TARGET abt::pomdp_file)
  target_link_libraries(abt_bench_problems PRIVATE abt::pomdp_file)
  target_compile_definitions(abt_bench_problems PRIVATE ABT_BENCH_HAVE_POMDP_FILE=1)
else()
  target_compile_definitions(abt_bench_problems PRIVATE ABT_BENCH_HAVE_POMDP_FILE=0)
endif()

# ---- the programs ---------------------------------------------------------------

add_executable(abt-bench abt_bench/main.cpp)
target_link_libraries(abt-bench PRIVATE abt_bench_problems abt_warnings abt_sanitize)

add_executable(abt-micro micro/micro.cpp)
target_link_libraries(abt-micro PRIVATE
  abt_bench_problems abt::classic benchmark::benchmark abt_warnings abt_sanitize)

add_executable(abt-instructions micro/instructions.cpp)
target_link_libraries(abt-instructions PRIVATE abt::classic abt_warnings abt_sanitize)

# The SAR model's parts and its step, when abt::sar is built.
if(TARGET abt::sar)
  add_executable(abt-sar-micro
    micro/sar_micro.cpp
    micro/footprint_micro.cpp
    micro/occupancy_micro.cpp)
  target_link_libraries(abt-sar-micro PRIVATE
    abt::sar_flight benchmark::benchmark abt_warnings abt_sanitize)
endif()

# Loading problem files and the tabular model's step, when abt::pomdp_file is built.
if(TARGET abt::pomdp_file)
  add_executable(abt-pomdp-micro micro/pomdp_file_micro.cpp)
  target_link_libraries(abt-pomdp-micro PRIVATE
    abt::pomdp_file benchmark::benchmark abt_warnings abt_sanitize)
  target_compile_definitions(abt-pomdp-micro PRIVATE
    ABT_POMDP_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data/pomdp")
endif()

if(ABT_INSTALL)
  install(TARGETS abt-bench
    RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}"
    COMPONENT abt_benchmarks)
endif()

# ---- tests ------------------------------------------------------------------------

if(ABT_BUILD_TESTS)
  add_subdirectory(tests)
endif()
