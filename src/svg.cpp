#include "abt/support/svg.hpp"

#include <cmath>
#include <initializer_list>
#include <utility>

#include "abt/errors.hpp"
#include "abt/support/format.hpp"

namespace abt::support {

std::string xml_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string xml_attribute(std::string_view name, std::string_view value) {
  std::string out = " ";
  out += name;
  out += "=\"";
  out += xml_escape(value);
  out += '"';
  return out;
}

std::string svg_number(double value) {
  if (!std::isfinite(value)) {
    detail::raise<InvalidArgument>("abt::support: an SVG coordinate or length of " +
                                   format_fixed(value, 2) + " (not a finite number)");
  }
  return format_fixed(value, 2);
}

namespace {

/// ` name="number"`.
void append_number(std::string& element, std::string_view name, double value) {
  element += xml_attribute(name, svg_number(value));
}

/// The paint, `attributes` and "/>" with the line break: the end of a shape.
void append_paint(std::string& element, const SvgPaint& paint, std::string_view attributes) {
  element += xml_attribute("fill", paint.fill);
  if (!paint.stroke.empty()) {
    element += xml_attribute("stroke", paint.stroke);
    append_number(element, "stroke-width", paint.width);
  }
  if (paint.opacity < 1.0) append_number(element, "opacity", paint.opacity);
  if (paint.fill_opacity < 1.0) append_number(element, "fill-opacity", paint.fill_opacity);
  if (!paint.dash.empty()) element += xml_attribute("stroke-dasharray", paint.dash);
  element += attributes;
  element += "/>\n";
}

using NamedNumber = std::pair<std::string_view, double>;

/// A shape whose geometry is numbers (rect, line, circle), in the order given.
std::string shape(std::string_view name, std::initializer_list<NamedNumber> geometry,
                  const SvgPaint& paint, std::string_view attributes) {
  std::string element = "<";
  element += name;
  for (const auto& [attribute, value] : geometry) append_number(element, attribute, value);
  append_paint(element, paint, attributes);
  return element;
}

/// A shape whose geometry is one attribute of text (the points of a polyline
/// or polygon, a path's data).
std::string shape(std::string_view name, std::string_view attribute, std::string_view text,
                  const SvgPaint& paint, std::string_view attributes) {
  std::string element = "<";
  element += name;
  element += xml_attribute(attribute, text);
  append_paint(element, paint, attributes);
  return element;
}

std::string rect_element(SvgPoint corner, SvgPoint size, const SvgPaint& paint,
                         std::string_view attributes) {
  return shape("rect",
               {{"x", corner.x}, {"y", corner.y}, {"width", size.x}, {"height", size.y}}, paint,
               attributes);
}

std::string points_list(std::span<const SvgPoint> points) {
  std::string list;
  for (const SvgPoint& p : points) {
    if (!list.empty()) list += ' ';
    list += svg_number(p.x);
    list += ',';
    list += svg_number(p.y);
  }
  return list;
}

}  // namespace

// Each element is made whole before it is appended, so that a number that
// throws leaves the canvas as it was.

void SvgCanvas::rect(SvgPoint corner, SvgPoint size, const SvgPaint& paint,
                     std::string_view attributes) {
  markup_ += rect_element(corner, size, paint, attributes);
}

void SvgCanvas::line(SvgPoint from, SvgPoint to, const SvgPaint& paint,
                     std::string_view attributes) {
  markup_ += shape("line", {{"x1", from.x}, {"y1", from.y}, {"x2", to.x}, {"y2", to.y}}, paint,
                   attributes);
}

void SvgCanvas::circle(SvgPoint centre, double radius, const SvgPaint& paint,
                       std::string_view attributes) {
  markup_ +=
      shape("circle", {{"cx", centre.x}, {"cy", centre.y}, {"r", radius}}, paint, attributes);
}

void SvgCanvas::polyline(std::span<const SvgPoint> points, const SvgPaint& paint,
                         std::string_view attributes) {
  markup_ += shape("polyline", "points", points_list(points), paint, attributes);
}

void SvgCanvas::polygon(std::span<const SvgPoint> points, const SvgPaint& paint,
                        std::string_view attributes) {
  markup_ += shape("polygon", "points", points_list(points), paint, attributes);
}

void SvgCanvas::path(std::string_view data, const SvgPaint& paint, std::string_view attributes) {
  markup_ += shape("path", "d", data, paint, attributes);
}

void SvgCanvas::text(SvgPoint at, std::string_view text, const SvgTextStyle& style,
                     std::string_view attributes) {
  std::string element = "<text";
  append_number(element, "x", at.x);
  append_number(element, "y", at.y);
  append_number(element, "font-size", style.size);
  element += xml_attribute("fill", style.fill);
  // "start" is SVG's default anchor, "normal" its default weight.
  if (style.anchor != "start") element += xml_attribute("text-anchor", style.anchor);
  if (style.bold) element += xml_attribute("font-weight", "bold");
  if (style.halo) {
    // The stroke is painted first (paint-order), so the glyphs stay whole on it.
    element += xml_attribute("stroke", "#ffffff");
    element += xml_attribute("stroke-width", "3");
    element += xml_attribute("stroke-linejoin", "round");
    element += xml_attribute("paint-order", "stroke");
  }
  element += attributes;
  element += '>';
  element += xml_escape(text);
  element += "</text>\n";
  markup_ += element;
}

void SvgCanvas::begin_group(std::string_view attributes) {
  markup_ += "<g";
  markup_ += attributes;
  markup_ += ">\n";
}

void SvgCanvas::end_group() { markup_ += "</g>\n"; }

void SvgCanvas::clip_rect(std::string_view id, SvgPoint corner, SvgPoint size) {
  std::string element = "<defs><clipPath";
  element += xml_attribute("id", id);
  element += '>';
  element += rect_element(corner, size, {}, {});
  element += "</clipPath></defs>\n";
  markup_ += element;
}

void SvgCanvas::append(const SvgCanvas& other) { markup_ += other.markup_; }

void write_svg(std::ostream& out, const SvgDocument& document, const SvgCanvas& canvas) {
  const std::string width = svg_number(document.width);
  const std::string height = svg_number(document.height);
  // Appended piece by piece: GCC 12 at -O3 warns falsely (-Wrestrict) on
  // "literal" + std::string.
  std::string view_box = "0 0 ";
  view_box += width;
  view_box += ' ';
  view_box += height;
  std::string head = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  head += "<svg xmlns=\"http://www.w3.org/2000/svg\"";
  head += xml_attribute("width", width);
  head += xml_attribute("height", height);
  head += xml_attribute("viewBox", view_box);
  if (!document.font_family.empty()) head += xml_attribute("font-family", document.font_family);
  head += ">\n";
  if (!document.title.empty()) {
    head += "<title>";
    head += xml_escape(document.title);
    head += "</title>\n";
  }
  out << head << canvas.markup() << "</svg>\n";
}

}  // namespace abt::support
