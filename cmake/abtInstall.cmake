# The install rules every abt component shares; the top level and each
# component's CMakeLists.txt include this file inside if(ABT_INSTALL).

include_guard(GLOBAL)
include(GNUInstallDirs)

# abt_install_component(TARGET <target> EXPORT <export set> HEADERS <folder>)
#
# Installs the headers under <folder>/abt, the target (its archive, for a
# compiled library) and its export set abt<Name>Targets in
# ABT_INSTALL_CMAKEDIR, namespace abt::, where abtConfig.cmake finds it. One
# export set per component, so that a packager may split them.
function(abt_install_component)
  cmake_parse_arguments(PARSE_ARGV 0 arg "" "TARGET;EXPORT;HEADERS" "")
  if(arg_UNPARSED_ARGUMENTS OR NOT arg_TARGET OR NOT arg_EXPORT OR NOT arg_HEADERS)
    message(FATAL_ERROR "abt_install_component: TARGET, EXPORT and HEADERS are required")
  endif()
  # The top level sets ABT_INSTALL_CMAKEDIR (a packager may move it); the
  # fallback keeps a component's file usable on its own.
  set(cmake_dir "${ABT_INSTALL_CMAKEDIR}")
  if(NOT cmake_dir)
    set(cmake_dir "${CMAKE_INSTALL_LIBDIR}/cmake/abt")
  endif()
  install(DIRECTORY "${arg_HEADERS}/abt"
    DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}"
    COMPONENT abt_development
    FILES_MATCHING PATTERN "*.hpp")
  install(TARGETS ${arg_TARGET} EXPORT ${arg_EXPORT}
    ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}" COMPONENT abt_development)
  install(EXPORT ${arg_EXPORT}
    NAMESPACE abt::
    DESTINATION "${cmake_dir}"
    COMPONENT abt_development)
endfunction()
