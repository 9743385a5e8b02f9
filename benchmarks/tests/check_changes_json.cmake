# Checks --json with --changes: each line names the change file and the
# handling, and lists one change record per change step the run reached, with
# the step, both times, every ChangeResult count and true_state_moved.
# -DBENCH=<abt-bench> -DCHANGES=<a change file with steps 5 and 10>
# -DFILE=<a scratch file>

file(REMOVE "${FILE}")
execute_process(COMMAND "${BENCH}" --problem tag --changes "${CHANGES}" --runs 2 --episodes 100
    --json "${FILE}" --rebuild-on-changes
  RESULT_VARIABLE status OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "abt-bench --changes --json failed (${status}): ${err}")
endif()

file(STRINGS "${FILE}" lines)
list(LENGTH lines count)
if(NOT count EQUAL 2)
  message(FATAL_ERROR "expected 2 JSON lines in ${FILE}, found ${count}")
endif()
foreach(line IN LISTS lines)
  string(JSON changes_file GET "${line}" options changes_file)
  string(JSON handling GET "${line}" options change_handling)
  string(JSON steps GET "${line}" result steps)
  string(JSON records LENGTH "${line}" result changes)
  if(NOT changes_file STREQUAL "${CHANGES}" OR NOT handling STREQUAL "rebuild")
    message(FATAL_ERROR "unexpected change settings in: ${line}")
  endif()
  # The run reached step 5 when it lasted more than 5 steps (it may end sooner).
  set(expected 0)
  if(steps GREATER 5)
    set(expected 1)
  endif()
  if(steps GREATER 10)
    set(expected 2)
  endif()
  if(NOT records EQUAL expected)
    message(FATAL_ERROR "expected ${expected} change records for ${steps} steps: ${line}")
  endif()
  if(records GREATER 0)
    string(JSON first_step GET "${line}" result changes 0 step)
    if(NOT first_step EQUAL 5)
      message(FATAL_ERROR "the first change record is not step 5: ${line}")
    endif()
    foreach(key IN ITEMS wall_seconds cpu_seconds states_affected entries_affected
        episodes_repaired episodes_rerouted episodes_kept episodes_removed
        particles_resampled episodes_rerun model_steps root_particles true_state_moved)
      string(JSON value ERROR_VARIABLE missing GET "${line}" result changes 0 ${key})
      if(missing)
        message(FATAL_ERROR "the change record has no ${key}: ${line}")
      endif()
    endforeach()
  endif()
endforeach()
file(REMOVE "${FILE}")
