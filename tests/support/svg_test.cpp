#include "abt/support/svg.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "abt/errors.hpp"

namespace {

using namespace abt::support;

TEST(SupportSvg, TheFiveSpecialCharactersAreEscaped) {
  EXPECT_EQ(xml_escape("a < b && c > \"d\" 'e'"),
            "a &lt; b &amp;&amp; c &gt; &quot;d&quot; &apos;e&apos;");
  EXPECT_EQ(xml_escape("plain ± text"), "plain ± text");
  EXPECT_EQ(xml_escape(""), "");
}

TEST(SupportSvg, AnAttributeValueIsEscaped) {
  EXPECT_EQ(xml_attribute("data-name", "Tree \"A\" & <B>"),
            " data-name=\"Tree &quot;A&quot; &amp; &lt;B&gt;\"");
  EXPECT_EQ(xml_attribute("class", ""), " class=\"\"");
}

TEST(SupportSvg, NumbersHaveTwoDecimalsAndNoNegativeZero) {
  EXPECT_EQ(svg_number(1.0), "1.00");
  EXPECT_EQ(svg_number(-0.004), "0.00");
  EXPECT_EQ(svg_number(12.345678), "12.35");
  EXPECT_THROW((void)svg_number(std::numeric_limits<double>::quiet_NaN()), abt::InvalidArgument);
  EXPECT_THROW((void)svg_number(std::numeric_limits<double>::infinity()), abt::InvalidArgument);
}

TEST(SupportSvg, ShapesCarryTheirGeometryPaintAndAttributes) {
  SvgCanvas c;
  c.rect({1.0, 2.0}, {30.0, 40.5}, {.fill = "#ffffff"});
  c.line({0.0, 0.0}, {10.0, 5.0}, {.stroke = "#e4e4e0"});
  c.circle({5.0, 6.0}, 2.5,
           {.fill = "#d7191c", .stroke = "#111111", .width = 1.5, .opacity = 0.75},
           xml_attribute("class", "detection"));
  EXPECT_EQ(c.markup(),
            "<rect x=\"1.00\" y=\"2.00\" width=\"30.00\" height=\"40.50\" fill=\"#ffffff\"/>\n"
            "<line x1=\"0.00\" y1=\"0.00\" x2=\"10.00\" y2=\"5.00\" fill=\"none\""
            " stroke=\"#e4e4e0\" stroke-width=\"1.00\"/>\n"
            "<circle cx=\"5.00\" cy=\"6.00\" r=\"2.50\" fill=\"#d7191c\" stroke=\"#111111\""
            " stroke-width=\"1.50\" opacity=\"0.75\" class=\"detection\"/>\n");
}

TEST(SupportSvg, APaintWritesOnlyWhatDiffersFromSvgsDefaults) {
  SvgCanvas c;
  // No stroke colour: no stroke width either, whatever it is set to.
  c.rect({0.0, 0.0}, {1.0, 1.0}, {.width = 4.0});
  c.rect({0.0, 0.0}, {1.0, 1.0},
         {.fill = "#3182bd", .stroke = "#08519c", .fill_opacity = 0.18, .dash = "6 3"});
  EXPECT_EQ(c.markup(),
            "<rect x=\"0.00\" y=\"0.00\" width=\"1.00\" height=\"1.00\" fill=\"none\"/>\n"
            "<rect x=\"0.00\" y=\"0.00\" width=\"1.00\" height=\"1.00\" fill=\"#3182bd\""
            " stroke=\"#08519c\" stroke-width=\"1.00\" fill-opacity=\"0.18\""
            " stroke-dasharray=\"6 3\"/>\n");
}

TEST(SupportSvg, PointListsAndPaths) {
  SvgCanvas c;
  const std::vector<SvgPoint> points = {{0.0, 0.0}, {10.0, 0.5}, {-3.25, 7.0}};
  c.polyline(points, {.stroke = "#0072b2", .width = 2.8}, xml_attribute("class", "track"));
  c.polygon(points, {.fill = "#e6f0dc"});
  c.polygon({}, {});
  c.path("M0.00,0.00L5.00,5.00", {.stroke = "#111111"});
  EXPECT_EQ(c.markup(),
            "<polyline points=\"0.00,0.00 10.00,0.50 -3.25,7.00\" fill=\"none\""
            " stroke=\"#0072b2\" stroke-width=\"2.80\" class=\"track\"/>\n"
            "<polygon points=\"0.00,0.00 10.00,0.50 -3.25,7.00\" fill=\"#e6f0dc\"/>\n"
            "<polygon points=\"\" fill=\"none\"/>\n"
            "<path d=\"M0.00,0.00L5.00,5.00\" fill=\"none\" stroke=\"#111111\""
            " stroke-width=\"1.00\"/>\n");
}

TEST(SupportSvg, TextIsEscapedAndStyled) {
  SvgCanvas c;
  c.text({10.0, 20.0}, "A & <B>", {});
  c.text({1.0, 2.0}, "L1", {.size = 13.0, .anchor = "middle", .fill = "#111111", .bold = true,
                            .halo = true},
         xml_attribute("class", "site"));
  EXPECT_EQ(c.markup(),
            "<text x=\"10.00\" y=\"20.00\" font-size=\"12.00\" fill=\"#222222\">"
            "A &amp; &lt;B&gt;</text>\n"
            "<text x=\"1.00\" y=\"2.00\" font-size=\"13.00\" fill=\"#111111\""
            " text-anchor=\"middle\" font-weight=\"bold\" stroke=\"#ffffff\" stroke-width=\"3\""
            " stroke-linejoin=\"round\" paint-order=\"stroke\" class=\"site\">L1</text>\n");
}

TEST(SupportSvg, GroupsClipPathsAndLayers) {
  SvgCanvas layer;
  layer.circle({1.0, 1.0}, 1.0, {});
  SvgCanvas c;
  c.clip_rect("map-frame", {46.0, 62.0}, {100.0, 50.0});
  c.begin_group(xml_attribute("clip-path", "url(#map-frame)"));
  c.append(layer);
  c.end_group();
  EXPECT_EQ(c.markup(),
            "<defs><clipPath id=\"map-frame\"><rect x=\"46.00\" y=\"62.00\" width=\"100.00\""
            " height=\"50.00\" fill=\"none\"/>\n</clipPath></defs>\n"
            "<g clip-path=\"url(#map-frame)\">\n"
            "<circle cx=\"1.00\" cy=\"1.00\" r=\"1.00\" fill=\"none\"/>\n"
            "</g>\n");
}

TEST(SupportSvg, ANonFiniteNumberIsRefusedAndAddsNothing) {
  SvgCanvas c;
  c.circle({1.0, 1.0}, 1.0, {});
  const std::string before = c.markup();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(c.line({0.0, 0.0}, {nan, 1.0}, {}), abt::InvalidArgument);
  EXPECT_THROW(c.circle({0.0, 0.0}, nan, {}), abt::InvalidArgument);
  EXPECT_THROW(c.rect({0.0, 0.0}, {1.0, 1.0}, {.stroke = "#000000", .width = nan}),
               abt::InvalidArgument);
  const std::vector<SvgPoint> points = {{0.0, 0.0}, {1.0, nan}};
  EXPECT_THROW(c.polygon(points, {}), abt::InvalidArgument);
  EXPECT_THROW(c.text({nan, 0.0}, "x", {}), abt::InvalidArgument);
  EXPECT_THROW(c.clip_rect("frame", {0.0, 0.0}, {nan, 1.0}), abt::InvalidArgument);
  EXPECT_EQ(c.markup(), before);
}

TEST(SupportSvg, TheDocumentAroundTheCanvas) {
  SvgCanvas c;
  c.rect({0.0, 0.0}, {320.0, 200.5}, {.fill = "#ffffff"});
  std::ostringstream out;
  write_svg(out, {.width = 320.0, .height = 200.5, .title = "Paths <L1 & L2>",
                  .font_family = "DejaVu Sans, sans-serif"},
            c);
  EXPECT_EQ(out.str(),
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"320.00\" height=\"200.50\""
            " viewBox=\"0 0 320.00 200.50\" font-family=\"DejaVu Sans, sans-serif\">\n"
            "<title>Paths &lt;L1 &amp; L2&gt;</title>\n"
            "<rect x=\"0.00\" y=\"0.00\" width=\"320.00\" height=\"200.50\" fill=\"#ffffff\"/>\n"
            "</svg>\n");
}

TEST(SupportSvg, ADocumentWithoutTitleOrFont) {
  std::ostringstream out;
  write_svg(out, {.width = 10.0, .height = 10.0}, SvgCanvas{});
  EXPECT_EQ(out.str(),
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"10.00\" height=\"10.00\""
            " viewBox=\"0 0 10.00 10.00\">\n"
            "</svg>\n");
}

}  // namespace
