# Tests of abt-bench: unit tests of its support library and problem table, and
# tests of the program's command line. The formatting and the progress bar it
# uses are abt::support's, tested in tests/support/.

# abt_add_gtest comes from cmake/abtTesting.cmake (the top level includes it).
abt_add_gtest(NAME abt_bench_tests
  SOURCES test_changes.cpp test_options.cpp test_problems.cpp test_report.cpp test_stats.cpp
  LIBS abt_bench_problems
  LABELS bench)
# test_changes.cpp writes its scratch files here and reads the shipped change
# files from the source tree; test_problems.cpp reads the problem files of
# tests/data/pomdp.
target_compile_definitions(abt_bench_tests PRIVATE
  "ABT_BENCH_TEST_DIR=\"${CMAKE_CURRENT_BINARY_DIR}\""
  "ABT_BENCH_CHANGES_DIR=\"${PROJECT_SOURCE_DIR}/benchmarks/changes\""
  "ABT_BENCH_POMDP_DATA_DIR=\"${PROJECT_SOURCE_DIR}/tests/data/pomdp\"")

# abt_bench_cli_test(<name> [FAIL] ARGS <arg>... [STDOUT <text>...] [STDERR <text>])
# Runs abt-bench with the arguments and checks its exit status (zero, or
# non-zero with FAIL, then also a one-line message on stderr) and that stdout
# contains each of the given texts and stderr the given text.
function(abt_bench_cli_test name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "FAIL" "STDERR" "ARGS;STDOUT")
  string(JOIN "|" joined ${arg_ARGS})
  string(JOIN "|" expect_stdout ${arg_STDOUT})
  set(expect_exit zero)
  if(arg_FAIL)
    set(expect_exit nonzero)
  endif()
  add_test(NAME abt_bench.cli.${name}
    COMMAND "${CMAKE_COMMAND}"
      "-DBENCH=$<TARGET_FILE:abt-bench>"
      "-DARGS=${joined}"
      "-DEXPECT_EXIT=${expect_exit}"
      "-DEXPECT_STDOUT=${expect_stdout}"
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

# ---- --problem file --file PATH (when abt::pomdp_file is built) ------------------

set(pomdp_data "${PROJECT_SOURCE_DIR}/tests/data/pomdp")
if(TARGET abt::pomdp_file)
  abt_bench_cli_test(file_pomdp
    ARGS --problem file --file ${pomdp_data}/pomdp/tiger.95.POMDP --runs 2 --episodes 200
    STDOUT "file tiger.95.POMDP (|S| 2, |A| 3, |O| 2, discount 0.95)"
      "${pomdp_data}/pomdp/tiger.95.POMDP"
      "exploration 110, max depth 90 from the current belief" "at most 90 steps"
      "discounted return" "V_MDP(b0) = 200.00")
  abt_bench_cli_test(file_pomdpx
    ARGS --problem file --file ${pomdp_data}/pomdpx/Tiger.pomdpx --runs 2 --episodes 200
      --max-steps 20 --exploration 50
    STDOUT "file Tiger.pomdpx (|S| 2, |A| 3, |O| 2, discount 0.95)"
      "exploration 50, max depth 90" "at most 20 steps" "discounted return")
  # A file read with a warning runs, and says so on stderr.
  abt_bench_cli_test(file_warning
    ARGS --problem file --file ${pomdp_data}/pomdp/bridge-repair.POMDP --runs 1 --episodes 50
      --max-steps 5
    STDOUT "file bridge-repair.POMDP (|S| 5, |A| 12, |O| 5, discount 1)"
      "max depth 100 from the initial belief"
    STDERR "abt-bench: warning: ${pomdp_data}/pomdp/bridge-repair.POMDP:")
  abt_bench_cli_test(file_malformed FAIL
    ARGS --problem file --file ${pomdp_data}/edge/ejs4.POMDP --runs 2 --episodes 10
    STDERR "ejs4.POMDP:3:")
  abt_bench_cli_test(file_missing FAIL
    ARGS --problem file --file ${pomdp_data}/no-such-file.pomdp --runs 2 --episodes 10
    STDERR "no-such-file.pomdp")
  abt_bench_cli_test(file_list ARGS --list
    STDOUT "from model" "file: exploration = the span of the file's rewards")
  abt_bench_cli_test(file_not_given FAIL ARGS --problem file --runs 2 --episodes 10
    STDERR "--problem file needs --file PATH")
  abt_bench_cli_test(file_with_changes FAIL
    ARGS --problem file --file ${pomdp_data}/pomdp/tiger.95.POMDP
      --changes ${PROJECT_SOURCE_DIR}/benchmarks/changes/tag-mid-wall.json --episodes 10
    STDERR "file does not support model changes")
endif()
# Whatever the build: a problem that reads no file refuses one.
abt_bench_cli_test(file_with_tiger FAIL
  ARGS --problem tiger --file ${pomdp_data}/pomdp/tiger.95.POMDP --runs 2 --episodes 10
  STDERR "given, but tiger reads no file")

# ---- --changes: the shipped change files (benchmarks/changes/) -------------------

set(changes_dir "${PROJECT_SOURCE_DIR}/benchmarks/changes")
abt_bench_cli_test(changes_tag
  ARGS --problem tag --changes ${changes_dir}/tag-mid-wall.json --runs 2 --episodes 300 --per-run
  STDOUT "model changes" "tag-mid-wall.json, 2 change steps (steps 5, 10), repaired"
    "model changes per step" "step 5 " "step 10 " "apply_changes     median "
    "changes (step: cpu ms)")
abt_bench_cli_test(changes_tag_rebuild
  ARGS --problem tag --changes ${changes_dir}/tag-mid-wall.json --runs 2 --episodes 300
    --rebuild-on-changes --clock wall
  STDOUT "2 change steps (steps 5, 10), rebuilt from scratch" "step 5 " "step 10 "
    " rerun" "ms wall (counted)")
abt_bench_cli_test(changes_rocksample
  ARGS --problem rocksample --changes ${changes_dir}/rocksample-changes.json --runs 2
    --episodes 300
  STDOUT "rocksample-changes.json, 7 change steps (steps 2, 3, 5, 7, 9, 12, 18)"
    "step 2 " "step 7 " "step 18 " "history entries")
if(TARGET abt::sar)
  abt_bench_cli_test(changes_sar
    ARGS --problem sar --changes ${changes_dir}/sar-obstacle.json --runs 1 --episodes 100
    STDOUT "sar-obstacle.json, 2 change steps (steps 3, 6), repaired" "step 3 " "step 6 ")
endif()

# Mistakes in a change file or with the options, each named in one line.
set(bad_changes "${CMAKE_CURRENT_BINARY_DIR}/bad-changes")
file(MAKE_DIRECTORY "${bad_changes}")
file(WRITE "${bad_changes}/syntax.json"
  "// a comma too many\n{\"changes\": [\n  {\"step\": 5, \"add_obstacles\": {\"from\": [3, 6], \"to\": [4, 6]},}\n]}\n")
file(WRITE "${bad_changes}/kind.json"
  "{\"changes\": [{\"step\": 5, \"add_wall\": {\"from\": [3, 6], \"to\": [4, 6]}}]}\n")
file(WRITE "${bad_changes}/outside.json"
  "{\"changes\": [{\"step\": 5, \"add_obstacles\": {\"from\": [3, 6], \"to\": [4, 6]}},\n"
  " {\"step\": 10, \"add_obstacles\": {\"from\": [4, 9], \"to\": [5, 9]}}]}\n")
file(WRITE "${bad_changes}/step.json"
  "{\"changes\": [{\"step\": 2.5, \"add_obstacles\": {\"from\": [3, 6], \"to\": [4, 6]}}]}\n")
abt_bench_cli_test(changes_missing_file FAIL
  ARGS --problem tag --changes ${bad_changes}/no-such-file.json --episodes 10
  STDERR "no-such-file.json' cannot be read: No such file or directory")
abt_bench_cli_test(changes_syntax_error FAIL
  ARGS --problem tag --changes ${bad_changes}/syntax.json --episodes 10
  STDERR "syntax.json: not valid JSON: parse error at line 3, column")
abt_bench_cli_test(changes_unknown_kind FAIL
  ARGS --problem tag --changes ${bad_changes}/kind.json --episodes 10
  STDERR "kind.json: changes[0].add_wall: unknown kind of change \"add_wall\" for tag")
abt_bench_cli_test(changes_cell_outside_map FAIL
  ARGS --problem tag --changes ${bad_changes}/outside.json --episodes 10
  STDERR "outside.json: changes[1].add_obstacles: abt::models::Tag: cell (5, 9) is outside the 5 x 10 map")
abt_bench_cli_test(changes_fractional_step FAIL
  ARGS --problem tag --changes ${bad_changes}/step.json --episodes 10
  STDERR "step.json: changes[0].step: expected a whole number >= 0")
abt_bench_cli_test(changes_wrong_problem FAIL
  ARGS --problem rocksample --changes ${changes_dir}/tag-mid-wall.json --episodes 10
  STDERR "tag-mid-wall.json is for the problem 'tag'")
abt_bench_cli_test(changes_tiger FAIL
  ARGS --problem tiger --changes ${changes_dir}/tag-mid-wall.json --episodes 10
  STDERR "tiger does not support model changes")
abt_bench_cli_test(rebuild_without_changes FAIL
  ARGS --problem tag --rebuild-on-changes --episodes 10
  STDERR "--rebuild-on-changes needs --changes FILE")

# --json with --changes: every record has the change file, the handling and
# one change record per change step the run reached.
add_test(NAME abt_bench.cli.changes_json
  COMMAND "${CMAKE_COMMAND}"
    "-DBENCH=$<TARGET_FILE:abt-bench>"
    "-DCHANGES=${changes_dir}/tag-mid-wall.json"
    "-DFILE=${CMAKE_CURRENT_BINARY_DIR}/changes_json_test.jsonl"
    -P "${CMAKE_CURRENT_SOURCE_DIR}/check_changes_json.cmake")

# Two benchmarks appending to one file: 2 + 3 lines, each a JSON record.
add_test(NAME abt_bench.cli.json_lines
  COMMAND "${CMAKE_COMMAND}"
    "-DBENCH=$<TARGET_FILE:abt-bench>"
    "-DFILE=${CMAKE_CURRENT_BINARY_DIR}/json_lines_test.jsonl"
    -P "${CMAKE_CURRENT_SOURCE_DIR}/check_json.cmake")

# The micro-benchmarks run (briefly), so that a crash in them is caught.
add_test(NAME abt_bench.micro_smoke
  COMMAND abt-micro --benchmark_filter=BareStep --benchmark_min_time=0.01)

# Every command-line test here runs abt-bench or a micro-benchmark.
get_property(_abt_bench_tests DIRECTORY PROPERTY TESTS)
if(_abt_bench_tests)
  set_tests_properties(${_abt_bench_tests} PROPERTIES LABELS bench)
endif()
