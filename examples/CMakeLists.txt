add_subdirectory(quickstart)
if(TARGET abt::sar AND TARGET abt_bench_support)
  add_subdirectory(sar-mission)
endif()
