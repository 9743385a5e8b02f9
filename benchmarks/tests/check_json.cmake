# Checks --json: two benchmarks append 2 and 3 lines to one file, and every
# line is a JSON record with the run's seed, options, version and figures.
# -DBENCH=<abt-bench> -DFILE=<a scratch file>

file(REMOVE "${FILE}")
foreach(runs IN ITEMS 2 3)
  execute_process(COMMAND "${BENCH}" --problem tiger --runs ${runs} --episodes 20 --json "${FILE}"
    RESULT_VARIABLE status OUTPUT_QUIET ERROR_VARIABLE err)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "abt-bench --json failed (${status}): ${err}")
  endif()
endforeach()

file(STRINGS "${FILE}" lines)
list(LENGTH lines count)
if(NOT count EQUAL 5)
  message(FATAL_ERROR "expected 5 JSON lines in ${FILE} (2 then 3 appended), found ${count}")
endif()
set(index 0)
foreach(line IN LISTS lines)
  string(JSON problem GET "${line}" problem)
  string(JSON version GET "${line}" abt_version)
  string(JSON seed GET "${line}" seed)
  string(JSON episodes GET "${line}" options episodes)
  string(JSON steps GET "${line}" result steps)
  string(JSON discounted TYPE "${line}" result discounted_return)
  if(NOT problem STREQUAL "tiger" OR NOT episodes EQUAL 20 OR NOT steps EQUAL 100 OR
     NOT discounted STREQUAL "NUMBER" OR version STREQUAL "")
    message(FATAL_ERROR "unexpected JSON record: ${line}")
  endif()
endforeach()
file(REMOVE "${FILE}")
