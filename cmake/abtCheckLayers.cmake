# Checks the arrows of docs/ARCHITECTURE.md on the sources' own #include
# lines: which part may include which. Run as a script:
#   cmake -DROOT=<tree> -P cmake/abtCheckLayers.cmake
# It fails naming every file and line that crosses a forbidden arrow.
#
# The parts, by folder, and what each may not include:
#   include/abt (the core)   anything but the standard library and itself
#   models/<m>               another model's headers, the SAR flight layer or
#                            simulator (from models/sar), a program's files
#   models/sar_flight        the simulator (abt/sar/sim/)
#   src (abt::support)       any layer of the stack
#   examples/ros binding     the simulator, except the simulated vehicle node
#                            (sim_uav_node.cpp, the test's stand-in for PX4)

if(NOT ROOT)
  message(FATAL_ERROR "abtCheckLayers: pass -DROOT=<source tree>")
endif()

set(_violations "")

# check(<glob> <description> <regex of a forbidden include target>...)
function(_abt_check glob what)
  file(GLOB_RECURSE files RELATIVE "${ROOT}" "${ROOT}/${glob}")
  foreach(file IN LISTS files)
    if(NOT file MATCHES "\\.(hpp|cpp|h|in)$")
      continue()
    endif()
    file(STRINGS "${ROOT}/${file}" lines REGEX "^[ \t]*#[ \t]*include")
    foreach(line IN LISTS lines)
      string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*[<\"]([^>\"]*)[>\"].*$" "\\1" target "${line}")
      foreach(forbidden IN LISTS ARGN)
        if(target MATCHES "${forbidden}")
          list(APPEND _violations "${file}: ${what} must not include <${target}>")
        endif()
      endforeach()
    endforeach()
  endforeach()
  set(_violations "${_violations}" PARENT_SCOPE)
endfunction()

# The core: standard headers (one word, no folder, no extension) or its own.
file(GLOB_RECURSE _core_files RELATIVE "${ROOT}" "${ROOT}/include/abt/*.hpp")
foreach(file IN LISTS _core_files)
  file(STRINGS "${ROOT}/${file}" lines REGEX "^[ \t]*#[ \t]*include")
  foreach(line IN LISTS lines)
    string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*([<\"][^>\"]*[>\"]).*$" "\\1" target "${line}")
    if(NOT target MATCHES "^<[a-z_]+>$" AND NOT target MATCHES "^\"abt/(detail/)?[a-z_]+\\.hpp\"$")
      list(APPEND _violations "${file}: the core may include only the standard library and itself, not ${target}")
    endif()
  endforeach()
endforeach()

set(_programs "^abt_bench/" "^abt/support/" "ros_")
_abt_check("models/sar/*" "the SAR model" "^abt/sar/flight/" "^abt/sar/sim/" "^abt/models/"
           "^abt/pomdp_file/" ${_programs})
_abt_check("models/classic/*" "a classic model" "^abt/sar" "^abt/pomdp_file/" ${_programs})
_abt_check("models/pomdp_file/*" "abt::pomdp_file" "^abt/sar" "^abt/models/" ${_programs})
_abt_check("models/sar_flight/*" "the SAR flight layer" "^abt/sar/sim/" "^abt/models/"
           "^abt/pomdp_file/" ${_programs})
_abt_check("models/sar_sim/*" "the SAR simulator" "^abt/models/" "^abt/pomdp_file/" "^abt_bench/")
_abt_check("src/*" "abt::support" "^abt/sar" "^abt/models/" "^abt/pomdp_file/" "^abt/solver"
           "^abt/model\\.hpp$" "^abt_bench/")
foreach(binding IN ITEMS abt_sar_node.cpp ros_params.hpp ros_messages.hpp)
  if(EXISTS "${ROOT}/examples/ros/${binding}")
    _abt_check("examples/ros/${binding}" "the ROS planner node" "^abt/sar/sim/")
  endif()
endforeach()

if(_violations)
  list(JOIN _violations "\n  " _text)
  message(FATAL_ERROR "includes that cross a forbidden arrow (docs/ARCHITECTURE.md):\n  ${_text}")
endif()
message(STATUS "abtCheckLayers: no include crosses a forbidden arrow in ${ROOT}")
