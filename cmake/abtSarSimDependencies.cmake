# The dependencies of abt::sar_sim (the mission simulator), found the same
# way in abt's own build and for a consumer of the installed package (as
# abtSarSimFindDependencies.cmake). The caller defines abt_find
# (cmake/abtInstall.cmake). yaml-cpp reads the scenario's world section,
# nlohmann-json writes the run logs and GeoJSON, Threads runs the
# evaluation's runs in parallel.

abt_find(yaml-cpp 0.6 CONFIG)
abt_find(nlohmann_json 3.2 CONFIG)
abt_find(Threads)

if(yaml-cpp_FOUND AND NOT TARGET yaml-cpp AND TARGET yaml-cpp::yaml-cpp)
  add_library(yaml-cpp ALIAS yaml-cpp::yaml-cpp)
endif()
