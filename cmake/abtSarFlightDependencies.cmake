# The dependencies of abt::sar_flight (the flight layer), found the same way
# in abt's own build and for a consumer of the installed package (as
# abtSarFlightFindDependencies.cmake). The caller defines abt_find
# (cmake/abtInstall.cmake). All stay in the layer's sources: yaml-cpp reads
# scenario and onboard files, nlohmann-json QGroundControl .plan files,
# Boost.Geometry is the setpoint guard's polygon, Threads the planner thread.

abt_find(yaml-cpp 0.6 CONFIG)
abt_find(nlohmann_json 3.2 CONFIG)
abt_find(Boost 1.71)
abt_find(Threads)

if(yaml-cpp_FOUND AND NOT TARGET yaml-cpp AND TARGET yaml-cpp::yaml-cpp)
  add_library(yaml-cpp ALIAS yaml-cpp::yaml-cpp)
endif()
