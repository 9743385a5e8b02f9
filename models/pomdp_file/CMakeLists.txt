# abt::pomdp_file: the tabular model and the readers of Cassandra's .pomdp and
# APPL's .pomdpx files (and a .pomdp writer). A compiled library: zlib (for
# gzipped files) and pugixml (for POMDPX) stay in its sources; its headers
# need only the core.

include("${PROJECT_SOURCE_DIR}/cmake/abtPomdpFileDependencies.cmake")

add_library(abt_pomdp_file STATIC
  src/file_text.cpp
  src/pomdp_reader.cpp
  src/pomdp_writer.cpp
  src/pomdpx_reader.cpp)
add_library(abt::pomdp_file ALIAS abt_pomdp_file)
set_target_properties(abt_pomdp_file PROPERTIES
  EXPORT_NAME pomdp_file
  OUTPUT_NAME abt_pomdp_file
  POSITION_INDEPENDENT_CODE ON)
target_include_directories(abt_pomdp_file PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(abt_pomdp_file
  PUBLIC abt_core
  PRIVATE ZLIB::ZLIB pugixml::pugixml
          $<BUILD_INTERFACE:abt_warnings> $<BUILD_INTERFACE:abt_sanitize>)
target_compile_features(abt_pomdp_file PUBLIC cxx_std_20)

abt_install_component(pomdp_file STEM PomdpFile
  TARGETS abt_pomdp_file
  INCLUDE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/include"
  FIND_DEPENDENCIES "${PROJECT_SOURCE_DIR}/cmake/abtPomdpFileDependencies.cmake")
