# Runs abt-bench and checks its exit status and output (see abt_bench_cli_test).
# -DBENCH=<program> -DARGS=<arguments separated by |> -DEXPECT_EXIT=zero|nonzero
# -DEXPECT_STDOUT=<texts> -DEXPECT_STDERR=<texts> (plain substrings separated
# by |, each of which must appear; may be empty)

string(REPLACE "|" ";" args "${ARGS}")
execute_process(COMMAND "${BENCH}" ${args}
  RESULT_VARIABLE status
  OUTPUT_VARIABLE out
  ERROR_VARIABLE err)
string(REPLACE "|" " " shown "${ARGS}")

if(EXPECT_EXIT STREQUAL "zero" AND NOT status EQUAL 0)
  message(FATAL_ERROR "abt-bench ${shown}: exit status ${status}, expected 0\nstdout:\n${out}\nstderr:\n${err}")
endif()
if(EXPECT_EXIT STREQUAL "nonzero")
  if(status EQUAL 0)
    message(FATAL_ERROR "abt-bench ${shown}: exit status 0, expected a failure\nstdout:\n${out}\nstderr:\n${err}")
  endif()
  if(NOT status MATCHES "^[0-9]+$")
    message(FATAL_ERROR "abt-bench ${shown}: did not exit normally: ${status}\nstderr:\n${err}")
  endif()
  # One line: "abt-bench: error: ...\n".
  string(REGEX MATCHALL "\n" newlines "${err}")
  list(LENGTH newlines lines)
  if(NOT lines EQUAL 1 OR NOT err MATCHES "^abt-bench: error: ")
    message(FATAL_ERROR "abt-bench ${shown}: expected one line 'abt-bench: error: ...' on stderr, got:\n${err}")
  endif()
endif()

foreach(stream IN ITEMS STDOUT STDERR)
  if(stream STREQUAL "STDOUT")
    set(text "${out}")
  else()
    set(text "${err}")
  endif()
  # Several texts are separated by |; each must appear.
  string(REPLACE "|" ";" expected "${EXPECT_${stream}}")
  foreach(part IN LISTS expected)
    if(NOT "${part}" STREQUAL "")
      string(FIND "${text}" "${part}" at)
      if(at EQUAL -1)
        message(FATAL_ERROR "abt-bench ${shown}: ${stream} does not contain '${part}':\n${text}")
      endif()
    endif()
  endforeach()
endforeach()
