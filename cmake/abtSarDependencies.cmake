# The dependencies of abt::sar, found the same way in abt's own build and for
# a consumer of the installed package (where this file is abtSarDependencies.cmake
# beside abtSarTargets.cmake and is included by abtConfig.cmake).
#
# In the build, `abt_sar_find` is find_package(... REQUIRED); in the package it
# is find_dependency, which marks the sar component as not found instead of
# failing the consumer's configure. The caller defines abt_sar_find.

list(PREPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_LIST_DIR}")  # FindGeographicLib.cmake

abt_sar_find(Eigen3 3.3 NO_MODULE)
abt_sar_find(GeographicLib 1.49)
abt_sar_find(yaml-cpp 0.6 CONFIG)
abt_sar_find(nlohmann_json 3.2 CONFIG)
abt_sar_find(octomap 1.9 CONFIG)
abt_sar_find(Threads)  # the onboard loop's planner thread (onboard.cpp)

# Debian's OctoMap (1.9) exports un-namespaced targets `octomap` and
# `octomath` rather than octomap::octomap; other builds of OctoMap differ.
# abt::sar links `octomap`, so say so plainly when it is not there.
if(octomap_FOUND AND NOT TARGET octomap)
  message(FATAL_ERROR
    "abt::sar: OctoMap ${octomap_VERSION} was found at ${octomap_DIR}, but it does not "
    "define the CMake target 'octomap' that Debian's liboctomap-dev exports. Install "
    "Debian's liboctomap-dev, or point octomap_DIR at an OctoMap whose config defines "
    "the targets 'octomap' and 'octomath'.")
endif()
if(yaml-cpp_FOUND AND NOT TARGET yaml-cpp AND TARGET yaml-cpp::yaml-cpp)
  add_library(yaml-cpp ALIAS yaml-cpp::yaml-cpp)
endif()

list(POP_FRONT CMAKE_MODULE_PATH)
