#pragma once
/// The support half of the package checks: abt::support's headers and library
/// as a consumer sees them, through a number, a Markdown table and an SVG
/// element whose text is known.

#include <cstdio>
#include <string>

#include "abt/support/format.hpp"
#include "abt/support/markdown.hpp"
#include "abt/support/svg.hpp"

namespace support_check {

inline int run_support_check() {
  using namespace abt::support;
  Table table({{"site"}, {"runs", Align::right}});
  table.add_row({"L|1", format_count(1234)});
  const std::string markdown = render_markdown(table);
  SvgCanvas canvas;
  canvas.text({1.0, 2.0}, "a & b", {});
  const std::string svg = canvas.markup();
  if (markdown != "| site | runs |\n| --- | ---: |\n| L\\|1 | 1,234 |\n" ||
      svg != "<text x=\"1.00\" y=\"2.00\" font-size=\"12.00\" fill=\"#222222\">a &amp; b</text>\n") {
    std::printf("support: unexpected output:\n%s%s", markdown.c_str(), svg.c_str());
    return 1;
  }
  std::printf("support: %s\n", format_fixed(2.5, 2).c_str());
  return 0;
}

}  // namespace support_check
