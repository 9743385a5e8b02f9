# abt's test suite, one folder per part of the tree. abt_add_gtest comes from
# cmake/abtTesting.cmake (GoogleTest from the system).

include("${PROJECT_SOURCE_DIR}/cmake/abtTesting.cmake")

foreach(part IN ITEMS support core quality classic package compile_fail examples architecture headers)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt")
    add_subdirectory(${part})
  endif()
endforeach()

if(TARGET abt::pomdp_file)
  add_subdirectory(pomdp_file)
endif()

if(TARGET abt::sar)
  foreach(part IN ITEMS sar sar_flight sar_sim sar_onboard)
    add_subdirectory(${part})
  endforeach()
endif()
