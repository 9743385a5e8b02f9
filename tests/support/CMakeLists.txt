# abt::support (src/): the formatting, the aligned and Markdown tables, the
# progress bar, the JSON lines writer and the SVG canvas. conformance.hpp
# beside these files is the model conformance battery, which the model tests
# include as "support/conformance.hpp"; it is not part of abt::support.

abt_add_gtest(NAME abt_support_tests
  SOURCES
    format_test.cpp
    json_lines_test.cpp
    markdown_test.cpp
    progress_test.cpp
    svg_test.cpp
  LIBS abt::support
  LABELS support)
# The JSON lines writer takes any value with dump(); the tests give it
# nlohmann's, as abt-bench and abt::sar_sim do.
find_package(nlohmann_json 3 CONFIG REQUIRED)
target_link_libraries(abt_support_tests PRIVATE nlohmann_json::nlohmann_json)
