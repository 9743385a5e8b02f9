# Every public header compiles on its own: for each header of each component
# one translation unit that includes it and nothing else, built (not run)
# with the component's own usage requirements. A header that leans on an
# include it does not make fails the build, naming the header.
# The sanitizer build skips it: it would compile the same code again.

if(ABT_SANITIZE)
  return()
endif()

# abt_check_headers(<target> <include dir>)
function(abt_check_headers target include_dir)
  if(NOT TARGET ${target})
    return()
  endif()
  file(GLOB_RECURSE headers RELATIVE "${include_dir}" CONFIGURE_DEPENDS "${include_dir}/abt/*.hpp")
  string(REPLACE "::" "_" name "${target}")
  set(sources "")
  foreach(header IN LISTS headers)
    string(MAKE_C_IDENTIFIER "${header}" stem)
    set(source "${CMAKE_CURRENT_BINARY_DIR}/${name}/${stem}.cpp")
    file(CONFIGURE OUTPUT "${source}" CONTENT "#include \"${header}\"\n" @ONLY)
    list(APPEND sources "${source}")
  endforeach()
  add_library(${name}_headers OBJECT ${sources})
  target_link_libraries(${name}_headers PRIVATE ${target} abt_warnings)
endfunction()

abt_check_headers(abt::core "${PROJECT_SOURCE_DIR}/include")
abt_check_headers(abt::classic "${PROJECT_SOURCE_DIR}/models/classic/include")
abt_check_headers(abt::pomdp_file "${PROJECT_SOURCE_DIR}/models/pomdp_file/include")
abt_check_headers(abt::sar "${PROJECT_SOURCE_DIR}/models/sar/include")
abt_check_headers(abt::sar_flight "${PROJECT_SOURCE_DIR}/models/sar_flight/include")
abt_check_headers(abt::sar_sim "${PROJECT_SOURCE_DIR}/models/sar_sim/include")
abt_check_headers(abt::support "${PROJECT_SOURCE_DIR}/src/include")
