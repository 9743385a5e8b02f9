# Tests of abt-bench: unit tests of its support library and problem table, and
# tests of the program's command line.

# abt_add_gtest comes from cmake/abtTesting.cmake (the top level includes it).
abt_add_gtest(NAME abt_bench_tests
  SOURCES test_format.cpp test_options.cpp test_problems.cpp test_report.cpp test_stats.cpp
  LIBS abt_bench_problems)

# abt_bench_cli_test(<name> [FAIL] ARGS <arg>... [STDOUT <text>] [STDERR <text>])
# Runs abt-bench with the arguments and checks its exit status (zero, or
# non-zero with FAIL, then also a one-line message on stderr) and that stdout
# and stderr contain the given texts.
function(abt_bench_cli_test name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "FAIL" "STDOUT;STDERR" "ARGS")
  string(JOIN "|" joined ${arg_ARGS})
  set(expect_exit zero)
  if(arg_FAIL)
    set(expect_exit nonzero)
  endif()
  add_test(NAME abt_bench.cli.${name}
    COMMAND "${CMAKE_COMMAND}"
      "-DBENCH=$<TARGET_FILE:abt-bench>"
      "-DARGS=${joined}"
      "-DEXPECT_EXIT=${expect_exit}"
      "-DEXPECT_STDOUT=${arg_STDOUT}"
      "-DEXPECT_STDERR=${arg_STDERR}"
      -P "${CMAKE_CURRENT_SOURCE_DIR}/run_cli.cmake"
    WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
endfunction()

abt_bench_cli_test(tiger_runs ARGS --problem tiger --runs 2 --episodes 200
  STDOUT "discounted return")
abt_bench_cli_test(help ARGS --help STDOUT "std::clock")
abt_bench_cli_test(list ARGS --list STDOUT "rocksample")
abt_bench_cli_test(unknown_problem FAIL ARGS --problem tigr --runs 2 --episodes 10
  STDERR "--problem 'tigr' is not a known problem")
abt_bench_cli_test(missing_problem FAIL ARGS --runs 2 --episodes 10
  STDERR "--problem is required")
abt_bench_cli_test(malformed_size FAIL ARGS --problem rocksample --size 7x8 --episodes 10
  STDERR "--size '7x8' is not of the form n,k")
abt_bench_cli_test(unsupported_size FAIL ARGS --problem rocksample --size 9,9 --episodes 10
  STDERR "--size 9,9 is not supported by rocksample")
abt_bench_cli_test(size_without_sizes FAIL ARGS --problem tag --size 7,8 --episodes 10
  STDERR "tag has no size")
abt_bench_cli_test(both_budgets FAIL ARGS --problem tiger --episodes 10 --time-ms 5
  STDERR "are both given")
abt_bench_cli_test(no_budget FAIL ARGS --problem tiger
  STDERR "no planning budget")
abt_bench_cli_test(zero_runs FAIL ARGS --problem tiger --runs 0 --episodes 10
  STDERR "--runs 0 is too small")
abt_bench_cli_test(negative_runs FAIL ARGS --problem tiger --runs -3 --episodes 10
  STDERR "--runs '-3' is not a whole number")
abt_bench_cli_test(negative_exploration FAIL ARGS --problem tiger --episodes 10 --exploration -1
  STDERR "--exploration -1 is out of range")
abt_bench_cli_test(unknown_option FAIL ARGS --problem tiger --episodes 10 --frobnicate
  STDERR "--frobnicate")
abt_bench_cli_test(unwritable_json FAIL
  ARGS --problem tiger --runs 1 --episodes 10 --json /nonexistent-abt-dir/out.json
  STDERR "--json '/nonexistent-abt-dir/out.json' cannot be opened")
abt_bench_cli_test(bad_leaf FAIL ARGS --problem tiger --episodes 10 --leaf best
  STDERR "--leaf 'best' is not one of")

# Two benchmarks appending to one file: 2 + 3 lines, each a JSON record.
add_test(NAME abt_bench.cli.json_lines
  COMMAND "${CMAKE_COMMAND}"
    "-DBENCH=$<TARGET_FILE:abt-bench>"
    "-DFILE=${CMAKE_CURRENT_BINARY_DIR}/json_lines_test.jsonl"
    -P "${CMAKE_CURRENT_SOURCE_DIR}/check_json.cmake")

# The micro-benchmarks run (briefly), so that a crash in them is caught.
add_test(NAME abt_bench.micro_smoke
  COMMAND abt-micro --benchmark_filter=BareStep --benchmark_min_time=0.01)
