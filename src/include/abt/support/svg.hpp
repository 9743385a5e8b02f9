#pragma once
/// SVG pictures written as text: escaping, attributes, the basic shapes and
/// the document around them. abt::sar's maps are drawn on it; what a map
/// means (its projection, ticks, scale bar, legend) stays with the map.
///
/// Coordinates are pixels of the document, y down, written with two decimals:
/// finer than any screen shows, and the same text on every machine, so that a
/// picture can be compared byte for byte.

#include <ostream>
#include <span>
#include <string>
#include <string_view>

namespace abt::support {

/// `text` with the five XML special characters escaped (&amp; &lt; &gt;
/// &quot; &apos;): safe as character data and as an attribute value.
[[nodiscard]] std::string xml_escape(std::string_view text);

/// ` name="value"`, the value escaped; `name` is written as given.
[[nodiscard]] std::string xml_attribute(std::string_view name, std::string_view value);

/// A coordinate or length as the canvas writes it: two decimals ("-0.00" is
/// "0.00"). Throws abt::InvalidArgument for a non-finite value, which no SVG
/// reader understands.
[[nodiscard]] std::string svg_number(double value);

/// A point in pixels.
struct SvgPoint {
  double x = 0.0;
  double y = 0.0;
};

/// How a shape is painted. The fill is always written ("none" for an
/// outline); the stroke and its width only with a stroke colour, the
/// opacities only below 1 and the dash pattern only when given, so that a
/// shape carries no attribute that says what SVG assumes anyway.
struct SvgPaint {
  std::string fill = "none";
  std::string stroke = {};  ///< a colour, or empty for none
  double width = 1.0;       ///< of the stroke
  double opacity = 1.0;
  double fill_opacity = 1.0;
  std::string dash = {};  ///< stroke-dasharray, e.g. "6 3"
};

/// How a text is set.
struct SvgTextStyle {
  double size = 12.0;            ///< font size, px
  std::string anchor = "start";  ///< text-anchor: start, middle, end
  std::string fill = "#222222";  ///< dark grey, softer on white than black
  bool bold = false;
  bool halo = false;  ///< a white outline under the glyphs, to stay legible over a drawing
};

/// The markup of SVG elements, one a line, in the order drawn (later ones
/// paint over earlier ones). Each shape takes `attributes`, extra markup such
/// as xml_attribute("class", "track"), written after its own. A non-finite
/// number throws abt::InvalidArgument (svg_number) and adds nothing.
class SvgCanvas {
 public:
  /// A rectangle with its top-left corner at `corner`.
  void rect(SvgPoint corner, SvgPoint size, const SvgPaint& paint,
            std::string_view attributes = {});
  void line(SvgPoint from, SvgPoint to, const SvgPaint& paint, std::string_view attributes = {});
  void circle(SvgPoint centre, double radius, const SvgPaint& paint,
              std::string_view attributes = {});
  /// An open path through `points`.
  void polyline(std::span<const SvgPoint> points, const SvgPaint& paint,
                std::string_view attributes = {});
  /// A closed shape with the corners `points`.
  void polygon(std::span<const SvgPoint> points, const SvgPaint& paint,
               std::string_view attributes = {});
  /// A path of SVG path data (`d`), such as "M0.00,0.00L5.00,5.00".
  void path(std::string_view data, const SvgPaint& paint, std::string_view attributes = {});
  /// `text` (escaped here) with its anchor point at `at`.
  void text(SvgPoint at, std::string_view text, const SvgTextStyle& style,
            std::string_view attributes = {});

  /// `<g ...>`: the elements up to end_group share `attributes`.
  void begin_group(std::string_view attributes);
  void end_group();

  /// A clip path of one rectangle, in its own `<defs>`, for elements that
  /// name it: xml_attribute("clip-path", "url(#" + id + ")").
  void clip_rect(std::string_view id, SvgPoint corner, SvgPoint size);

  /// The elements of `other`, as if drawn here now: a layer drawn apart, for
  /// example before the size of what goes around it is known.
  void append(const SvgCanvas& other);

  [[nodiscard]] const std::string& markup() const { return markup_; }

 private:
  std::string markup_;
};

/// What the `<svg>` element says about the document.
struct SvgDocument {
  double width = 0.0;   ///< px; also the view box
  double height = 0.0;  ///< px
  /// A `<title>`, which viewers show as a tooltip; none when empty.
  std::string title = {};
  /// The font of every text that names none; none when empty.
  std::string font_family = {};
};

/// Writes a whole SVG file: the XML declaration, the `<svg>` element of
/// `document` around `canvas`, and the closing tag.
void write_svg(std::ostream& out, const SvgDocument& document, const SvgCanvas& canvas);

}  // namespace abt::support
