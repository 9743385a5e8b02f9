# abt::support: what the programs and the reports share, and no part of the
# solver or the models: number formatting and aligned text tables, the progress
# bar, JSON lines, Markdown tables and the SVG canvas. abt-bench, sar-mission
# and abt::sar_sim's reports link it; its headers are <abt/support/...>.
#
# A compiled library of the standard library alone (its JSON lines writer
# takes any value with dump(), so the JSON library stays the caller's), with
# the core's abt/errors.hpp for its exceptions. Static and position-independent,
# like abt::sar_sim, which links it into shared consumers too.

add_library(abt_support STATIC
  format.cpp
  json_lines.cpp
  markdown.cpp
  progress.cpp
  svg.cpp)
add_library(abt::support ALIAS abt_support)
set_target_properties(abt_support PROPERTIES
  EXPORT_NAME support
  OUTPUT_NAME abt_support
  POSITION_INDEPENDENT_CODE ON)
target_include_directories(abt_support PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(abt_support
  PUBLIC abt_core
  PRIVATE $<BUILD_INTERFACE:abt_warnings> $<BUILD_INTERFACE:abt_sanitize>)
target_compile_features(abt_support PUBLIC cxx_std_20)

abt_install_component(support STEM Support
  TARGETS abt_support
  INCLUDE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/include")
