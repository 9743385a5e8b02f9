# cmake -DBUILD_DIR=<build tree> -DPREFIX=<prefix> [-DCONFIG=<config>]
#       [-DEXPECT_POMDP_FILE=ON] [-DEXPECT_SUPPORT=ON] -P install_tree.cmake
#
# Installs a build tree into a fresh prefix, so the find_package consumer sees
# exactly what `cmake --install` puts there and nothing left from an earlier run.
# EXPECT_POMDP_FILE also requires abt::pomdp_file's package files, its
# dependency files included: without them a consumer would find the component
# but fail to link zlib and pugixml. EXPECT_SUPPORT requires abt::support's
# targets file, without which abt::sar, which links it, is not found.

foreach(var IN ITEMS BUILD_DIR PREFIX)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "install_tree.cmake: -D${var}=... is required")
  endif()
endforeach()

file(REMOVE_RECURSE "${PREFIX}")

set(command "${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${PREFIX}")
if(CONFIG)
  list(APPEND command --config "${CONFIG}")
endif()
execute_process(COMMAND ${command} RESULT_VARIABLE result)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "cmake --install failed (${result})")
endif()

set(expected_files abtConfig.cmake abtConfigVersion.cmake abtCoreTargets.cmake)
if(EXPECT_POMDP_FILE)
  list(APPEND expected_files
    abtPomdpFileTargets.cmake abtPomdpFileDependencies.cmake abtPomdpFileFindDependencies.cmake)
endif()
if(EXPECT_SUPPORT)
  list(APPEND expected_files abtSupportTargets.cmake)
endif()
foreach(file IN LISTS expected_files)
  file(GLOB_RECURSE found "${PREFIX}/*/${file}")
  if(NOT found)
    message(FATAL_ERROR "the install has no ${file}")
  endif()
endforeach()
message(STATUS "installed ${BUILD_DIR} into ${PREFIX}")
