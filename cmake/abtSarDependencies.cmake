# The dependencies of abt::sar (the model), found the same way in abt's own
# build and for a consumer of the installed package (where this file is
# abtSarFindDependencies.cmake, included by the generated
# abtSarDependencies.cmake). The caller defines abt_find (cmake/abtInstall.cmake).
# The model's headers need Eigen; GeographicLib and OctoMap stay in its
# sources, but a static library's private dependencies are on its
# consumers' link line.

list(PREPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_LIST_DIR}")  # FindGeographicLib.cmake

abt_find(Eigen3 3.3 NO_MODULE)
abt_find(GeographicLib 1.49)
abt_find(octomap 1.9 CONFIG)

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

list(POP_FRONT CMAKE_MODULE_PATH)
