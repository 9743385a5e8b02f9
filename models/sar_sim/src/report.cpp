#include "abt/sar/sim/report.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <ostream>
#include <span>
#include <string>
#include <string_view>
#include <tuple>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "abt/errors.hpp"
#include "abt/sar/camera.hpp"
#include "abt/sar/detail/format.hpp"
#include "abt/sar/geodesy.hpp"
#include "abt/support/format.hpp"
#include "abt/support/json_lines.hpp"
#include "abt/support/markdown.hpp"
#include "abt/support/svg.hpp"

namespace abt::sar {

namespace {

using Json = nlohmann::ordered_json;
using support::format_finite;

// ---- text ----

std::string percent(double share) { return format_finite(100.0 * share, 1); }

std::string optional_time(const std::optional<double>& time) {
  return format_finite(time.value_or(std::numeric_limits<double>::quiet_NaN()), 2);
}

/// A JSON document as the reports write it: two spaces of indentation, and
/// bytes that are not UTF-8 (a name from a scenario file) replaced rather than
/// refused, since a log should not fail over a name.
std::string document_text(const Json& document) {
  return document.dump(2, ' ', false, Json::error_handler_t::replace);
}

/// ` name="value"`, the value escaped: the pictures name many attributes.
constexpr auto& attr = support::xml_attribute;

/// A CSV field, quoted (RFC 4180) when it holds a separator, quote or line break.
std::string csv_field(std::string_view text) {
  if (text.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(text);
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + '"';
}

std::string mode_site(FlightMode mode, std::string_view site) {
  return std::string(to_string(mode)) + " (" + std::string(site) + ")";
}

/// "hybrid L1 seed 3": a run in messages and pictures.
std::string run_label(const RunRecord& run) {
  return std::string(to_string(run.mode)) + " " + run.site + " seed " + std::to_string(run.seed);
}

template <class Vector>
void require_finite(const Vector& point, const std::string& where, std::string_view what) {
  if (!point.allFinite()) {
    detail::raise<InvalidArgument>(where + ": " + std::string(what) + " " +
                                   detail::format_point(point) + " is not finite");
  }
}

// ---- runs ----

/// Whether a reported location is within the match radius of the run's victim.
bool at_victim(const SimScenario& scenario, const RunRecord& run, const Eigen::Vector2d& location) {
  return run.victim && (location - *run.victim).norm() <= scenario.world.match_radius;
}

GeoPoint geodetic(const SimScenario& scenario, const Eigen::Vector2d& local) {
  return scenario.frame.to_geodetic({local.x(), local.y(), 0.0});
}

/// A reported victim with its WGS84 position, for the rescue team's files.
struct LocatedReport {
  const RunRecord* run;
  const VictimReport* report;
  GeoPoint geo;
  bool true_victim;
};

std::vector<LocatedReport> locate_reports(const SimScenario& scenario, std::span<const RunRecord> runs,
                                          std::string_view function) {
  std::vector<LocatedReport> located;
  for (const RunRecord& run : runs) {
    const std::string where = std::string(function) + ": run " + run_label(run);
    for (const VictimReport& report : run.reports) {
      require_finite(report.position, where, "reported location");
      located.push_back({&run, &report, geodetic(scenario, report.position),
                         at_victim(scenario, run, report.position)});
    }
  }
  return located;
}

struct SourceStyle {
  std::string_view name;
  std::string_view colour;
  std::string_view legend;
};
constexpr std::array<SourceStyle, 3> kSources = {{
    {"victim", "#d7191c", "detection of the victim"},
    {"look_alike", "#7b3294", "detection of a look-alike"},
    {"spurious", "#5f5f5f", "spurious detection"},
}};
const SourceStyle& source_style(Detection::Source source) {
  return kSources[static_cast<std::size_t>(source)];
}

/// Okabe-Ito blue, orange and bluish green: told apart with any colour vision.
constexpr std::array<std::string_view, 3> kModeColours = {"#0072b2", "#e69f00", "#009e73"};
std::string mode_colour(FlightMode mode) {
  return std::string(kModeColours[static_cast<std::size_t>(mode)]);
}

// ---- tables ----

/// A table of the evaluation: the first column, the row's name, left-aligned,
/// the figures right.
support::Table figures_table(const std::vector<std::string>& names) {
  std::vector<support::Table::Column> columns;
  for (const std::string& name : names) columns.push_back({name, support::Align::right});
  columns.front().align = support::Align::left;
  return support::Table(std::move(columns));
}

struct TableRow {
  const EvaluationCell* cell;
  std::optional<PaperRow> paper;
};

/// The paper's rows first, in its order (L1 before L2, and within a site
/// mission, offboard, hybrid: the site names' and FlightMode's order), then
/// the others as given.
std::vector<TableRow> table_rows(std::span<const EvaluationCell> cells) {
  std::vector<TableRow> rows;
  for (const EvaluationCell& cell : cells) rows.push_back({&cell, paper_row(cell.mode, cell.site)});
  std::stable_sort(rows.begin(), rows.end(), [](const TableRow& a, const TableRow& b) {
    if (a.paper.has_value() != b.paper.has_value()) return a.paper.has_value();
    if (!a.paper) return false;
    return std::tie(a.cell->site, a.cell->mode) < std::tie(b.cell->site, b.cell->mode);
  });
  return rows;
}

// ---- SVG ----

using Paint = support::SvgPaint;
using TextStyle = support::SvgTextStyle;
using support::SvgCanvas;
using support::SvgPoint;

/// Markers keep their pixel size at any scale; a dot without fill is a ring.
enum class Marker : std::uint8_t { dot, cross, star, diamond };

struct LegendEntry {
  enum class Symbol : std::uint8_t { swatch, line, marker } symbol = Symbol::swatch;
  Paint paint = {};
  std::string label = {};
  Marker marker = Marker::dot;
  double size = 8.0;  ///< of a marker (px)
};

/// A point of the picture (pixels) as the canvas takes it.
SvgPoint pt(const Eigen::Vector2d& p) { return {p.x(), p.y()}; }

/// The largest 1, 2 or 5 times a power of ten not above `target`.
double nice_length(double target) {
  const double power = std::pow(10.0, std::floor(std::log10(target)));
  for (const double m : {5.0, 2.0}) {
    if (m * power <= target) return m * power;
  }
  return power;
}

/// A marker of `size` pixels centred on `at` (pixels).
void draw_marker(SvgCanvas& to, Marker kind, const Eigen::Vector2d& at, double size,
                 const Paint& paint, std::string_view attributes) {
  const double r = size / 2.0;
  // A star's points alternate with its inner corners (`inner` of the radius).
  const auto vertices = [&](std::size_t count, double inner) {
    std::vector<SvgPoint> corners;
    for (std::size_t i = 0; i < count; ++i) {
      const double angle =
          2.0 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(count);
      const double radius = (i % 2 == 1) ? r * inner : r;
      corners.push_back({at.x() + radius * std::sin(angle), at.y() - radius * std::cos(angle)});
    }
    return corners;
  };
  switch (kind) {
    case Marker::dot:
      to.circle(pt(at), r, paint, attributes);
      break;
    case Marker::cross: {
      const auto corner = [&](double dx, double dy) {
        return support::svg_number(at.x() + dx) + "," + support::svg_number(at.y() + dy);
      };
      to.path("M" + corner(-r, -r) + "L" + corner(r, r) + "M" + corner(-r, r) + "L" +
                  corner(r, -r),
              paint, attributes);
      break;
    }
    case Marker::star:
      to.polygon(vertices(10, 0.45), paint, attributes);
      break;
    case Marker::diamond:
      to.polygon(vertices(4, 1.0), paint, attributes);
      break;
  }
}

/// A legend panel: the heading "Legend" with its baseline at `at`, a row an
/// entry (the symbol, then the label), then a line a note; returns the
/// bottom (the last baseline).
double draw_legend(SvgCanvas& to, const Eigen::Vector2d& at, std::span<const LegendEntry> entries,
                   std::span<const std::string> notes) {
  constexpr double kLegendRow = 20.0;
  constexpr double kNoteRow = 17.0;
  double y = at.y();
  to.begin_group(attr("class", "legend"));
  to.text({at.x(), y}, "Legend", {.size = 13.0, .bold = true});
  y += 8.0;
  for (const LegendEntry& entry : entries) {
    y += kLegendRow;
    const Eigen::Vector2d centre(at.x() + 14.0, y - 4.0);
    switch (entry.symbol) {
      case LegendEntry::Symbol::swatch:
        to.rect(pt(centre - Eigen::Vector2d(12.0, 7.0)), {24.0, 14.0}, entry.paint);
        break;
      case LegendEntry::Symbol::line:
        to.line(pt(centre - Eigen::Vector2d(13.0, 0.0)), pt(centre + Eigen::Vector2d(13.0, 0.0)),
                entry.paint);
        break;
      case LegendEntry::Symbol::marker:
        draw_marker(to, entry.marker, centre, entry.size, entry.paint, {});
        break;
    }
    to.text({at.x() + 36.0, y}, entry.label, {});
  }
  to.end_group();
  y += notes.empty() ? 0.0 : 12.0;
  for (const std::string& note : notes) {
    y += kNoteRow;
    to.text({at.x(), y}, note, {.fill = "#333333"});
  }
  return y;
}

/// A map picture in the local frame: metres to pixels, north up, with a
/// grid, tick labels, a scale bar, a north arrow, a title and a legend panel.
/// Shapes are given in metres, marker sizes and text in pixels; everything
/// drawn on the map is clipped to its frame. Drawn on abt::support's canvas.
class SvgMap {
 public:
  SvgMap(const SimScenario& scenario, std::string title, std::string subtitle)
      : title_(std::move(title)), subtitle_(std::move(subtitle)) {
    if (scenario.area.size() < 3) {
      detail::raise<InvalidArgument>(
          "abt::sar: a map needs the scenario's survey polygon; it has " +
          std::to_string(scenario.area.size()) + " corners");
    }
    low_ = high_ = scenario.area.front();
    const auto cover = [&](const Eigen::Vector2d& p, double r) {
      low_ = low_.cwiseMin((p.array() - r).matrix());
      high_ = high_.cwiseMax((p.array() + r).matrix());
    };
    for (const Eigen::Vector2d& p : scenario.area) cover(p, 0.0);
    for (const Cylinder& c : scenario.scene.cylinders) cover(c.centre, c.radius);
    for (const Box& b : scenario.scene.boxes) {
      cover(b.min.head<2>(), 0.0);
      cover(b.max.head<2>(), 0.0);
    }
    for (const LookAlike& l : scenario.world.look_alikes) cover(l.centre, l.radius);
    for (const VictimSite& s : scenario.world.sites) cover(s.position, 0.0);
    low_.array() -= kPadding;
    high_.array() += kPadding;
    const Eigen::Vector2d extent = high_ - low_;
    scale_ = std::min(kPixelsPerMetre, kMaxMapPixels / extent.maxCoeff());
    grid_ = nice_length(extent.x() / 2.5);
    draw_grid();
  }

  void polygon(std::span<const Eigen::Vector2d> points, const Paint& paint,
               std::string_view attributes = {}) {
    body_.polygon(px(points), paint, attributes);
  }

  void polyline(std::span<const Eigen::Vector2d> points, const Paint& paint,
                std::string_view attributes = {}) {
    body_.polyline(px(points), paint, attributes);
  }

  void circle(const Eigen::Vector2d& centre, double radius, const Paint& paint,
              std::string_view attributes = {}) {
    body_.circle(pt(px(centre)), radius * scale_, paint, attributes);
  }

  void rect(const Eigen::Vector2d& low, const Eigen::Vector2d& high, const Paint& paint,
            std::string_view attributes = {}) {
    body_.rect(pt(px({low.x(), high.y()})), pt((high - low) * scale_), paint, attributes);
  }

  void marker(Marker kind, const Eigen::Vector2d& at, double size, const Paint& paint,
              std::string_view attributes = {}) {
    draw_marker(body_, kind, px(at), size, paint, attributes);
  }

  /// Text `offset` pixels from the map point `at`; none for an empty text.
  void label(const Eigen::Vector2d& at, std::string_view text, const Eigen::Vector2d& offset,
             const TextStyle& style) {
    if (!text.empty()) body_.text(pt(px(at) + offset), text, style);
  }

  void begin_group(std::string_view attributes) { body_.begin_group(attributes); }
  void end_group() { body_.end_group(); }

  void legend(LegendEntry entry) { legend_.push_back(std::move(entry)); }
  /// A line of text under the legend.
  void note(std::string text) { notes_.push_back(std::move(text)); }

  void write(std::ostream& out) const {
    const Eigen::Vector2d origin(kLeft, kTop);
    const Eigen::Vector2d size = (high_ - low_) * scale_;
    const double panel_x = kLeft + size.x() + kPanelGap;
    // The panel first: its height is one of the picture's.
    SvgCanvas panel;
    const double panel_end = draw_panel(panel, {panel_x, kTop});
    const double width = panel_x + kPanelWidth;
    const double height = std::max(kTop + size.y() + kBottom, panel_end + kPanelGap);

    SvgCanvas svg;
    svg.clip_rect("map-frame", pt(origin), pt(size));
    svg.rect({0.0, 0.0}, {width, height}, {.fill = "#ffffff"});
    svg.text({kLeft, 26.0}, title_, {.size = 17.0, .bold = true});
    svg.text({kLeft, 46.0}, subtitle_, {.size = 12.0, .fill = "#555555"});
    svg.rect(pt(origin), pt(size), {.fill = "#fbfbf8"}, attr("class", "map-frame"));
    svg.begin_group(attr("clip-path", "url(#map-frame)") + attr("stroke-linejoin", "round") +
                    attr("stroke-linecap", "round"));
    svg.append(body_);
    svg.end_group();
    svg.rect(pt(origin), pt(size), {.stroke = "#8a8a8a"});
    draw_ticks(svg);
    draw_scale_bar(svg);
    svg.append(panel);
    support::write_svg(out,
                       {.width = width,
                        .height = height,
                        .title = title_,
                        .font_family = "DejaVu Sans, Helvetica, Arial, sans-serif"},
                       svg);
  }

 private:
  static constexpr double kPixelsPerMetre = 10.0;
  static constexpr double kMaxMapPixels = 900.0;  ///< the longer side, for large areas
  static constexpr double kPadding = 3.0;         ///< m about the drawn objects
  static constexpr double kLeft = 46.0;           ///< px left of the map: tick labels
  static constexpr double kTop = 62.0;            ///< title and subtitle
  static constexpr double kBottom = 70.0;         ///< tick labels and the scale bar
  static constexpr double kPanelGap = 24.0;
  static constexpr double kPanelWidth = 250.0;

  /// The multiples of the grid spacing in [low, high] (a multiple times the
  /// spacing, not a running sum, so that a label reads "30", not "30.000000000000004").
  [[nodiscard]] std::vector<double> grid_lines(double low, double high) const {
    std::vector<double> lines;
    for (double k = std::ceil(low / grid_); k * grid_ <= high; ++k) {
      lines.push_back(k * grid_ + 0.0);  // + 0.0: no "-0"
    }
    return lines;
  }

  [[nodiscard]] Eigen::Vector2d px(const Eigen::Vector2d& p) const {
    return {kLeft + (p.x() - low_.x()) * scale_, kTop + (high_.y() - p.y()) * scale_};
  }

  [[nodiscard]] std::vector<SvgPoint> px(std::span<const Eigen::Vector2d> points) const {
    std::vector<SvgPoint> pixels;
    pixels.reserve(points.size());
    for (const Eigen::Vector2d& p : points) pixels.push_back(pt(px(p)));
    return pixels;
  }

  void draw_grid() {
    const Paint paint{.stroke = "#e4e4e0", .width = 1.0};
    for (const double x : grid_lines(low_.x(), high_.x())) {
      body_.line(pt(px({x, low_.y()})), pt(px({x, high_.y()})), paint);
    }
    for (const double y : grid_lines(low_.y(), high_.y())) {
      body_.line(pt(px({low_.x(), y})), pt(px({high_.x(), y})), paint);
    }
  }

  void draw_ticks(SvgCanvas& to) const {
    const TextStyle tick{.size = 10.0, .fill = "#666666"};
    const double bottom = px(low_).y();
    TextStyle below = tick;
    below.anchor = "middle";
    for (const double x : grid_lines(low_.x(), high_.x())) {
      to.text({px({x, 0.0}).x(), bottom + 13.0}, detail::format_number(x), below);
    }
    TextStyle left = tick;
    left.anchor = "end";
    for (const double y : grid_lines(low_.y(), high_.y())) {
      to.text({kLeft - 5.0, px({0.0, y}).y() + 3.5}, detail::format_number(y), left);
    }
    to.text({px(high_).x(), bottom + 26.0}, "east (m)",
            {.size = 10.0, .anchor = "end", .fill = "#666666"});
  }

  /// A bar of `grid_` metres in two halves, below the map.
  void draw_scale_bar(SvgCanvas& to) const {
    const double length = grid_ * scale_;
    const Eigen::Vector2d at(kLeft, px(low_).y() + 40.0);
    to.begin_group(attr("class", "scale-bar"));
    to.rect(pt(at), {length / 2.0, 6.0}, {.fill = "#222222", .stroke = "#222222"});
    to.rect(pt(at + Eigen::Vector2d(length / 2.0, 0.0)), {length / 2.0, 6.0},
            {.fill = "#ffffff", .stroke = "#222222"});
    const TextStyle style{.size = 11.0, .anchor = "middle"};
    to.text(pt(at + Eigen::Vector2d(0.0, 20.0)), "0", style);
    to.text(pt(at + Eigen::Vector2d(length, 20.0)), detail::format_number(grid_) + " m", style);
    to.end_group();
  }

  /// The north arrow, then the legend and the notes; returns the bottom.
  [[nodiscard]] double draw_panel(SvgCanvas& to, const Eigen::Vector2d& at) const {
    const Eigen::Vector2d tip = at + Eigen::Vector2d(14.0, 0.0);
    to.begin_group(attr("class", "north-arrow"));
    const std::array<SvgPoint, 4> arrow = {{{tip.x(), tip.y()},
                                            {tip.x() + 8.0, tip.y() + 24.0},
                                            {tip.x(), tip.y() + 18.0},
                                            {tip.x() - 8.0, tip.y() + 24.0}}};
    to.polygon(arrow, {.fill = "#222222"});
    to.text(pt(tip + Eigen::Vector2d(0.0, 40.0)), "N",
            {.size = 13.0, .anchor = "middle", .bold = true});
    to.end_group();

    return draw_legend(to, at + Eigen::Vector2d(0.0, 72.0), legend_, notes_);
  }

  std::string title_;
  std::string subtitle_;
  Eigen::Vector2d low_;             ///< the map's south-west corner (m)
  Eigen::Vector2d high_;            ///< north-east
  double scale_ = kPixelsPerMetre;  ///< px per m
  double grid_ = 10.0;              ///< grid spacing and scale bar (m)
  SvgCanvas body_;                  ///< what is drawn on the map, clipped to its frame
  std::vector<LegendEntry> legend_;
  std::vector<std::string> notes_;
};

const Paint kAreaPaint{.fill = "#e6f0dc", .stroke = "#2f4a26", .width = 2.0};
const Paint kTreePaint{.fill = "#5f9e45", .stroke = "#2d5a1e", .width = 1.5, .opacity = 0.85};
const Paint kBoxPaint{.fill = "#a3a3a3", .stroke = "#4d4d4d", .width = 1.5};
const Paint kLookAlikePaint{.stroke = "#7b3294", .width = 1.5, .dash = "5 3"};
/// The truth is black; what the UAV reported is in colour.
const Paint kSitePaint{.stroke = "#111111", .width = 3.0};
const Paint kSiteHalo{.stroke = "#ffffff", .width = 6.0};
constexpr double kSiteSize = 14.0;

/// "kind (name, name)", or the kind alone when the shapes are unnamed.
template <class Shapes>
std::string legend_label(std::string_view kind, const Shapes& shapes) {
  std::string names;
  for (const auto& shape : shapes) {
    if (shape.name.empty()) continue;
    names += (names.empty() ? "" : ", ") + shape.name;
  }
  return std::string(kind) + (names.empty() ? "" : " (" + names + ")");
}

/// The survey area, the obstacles and the look-alikes, with their legend.
void draw_ground(SvgMap& map, const SimScenario& scenario) {
  using Symbol = LegendEntry::Symbol;
  map.polygon(scenario.area, kAreaPaint, attr("class", "survey-area"));
  map.legend({.paint = kAreaPaint, .label = "survey area"});
  for (const Cylinder& c : scenario.scene.cylinders) {
    map.circle(c.centre, c.radius, kTreePaint,
               attr("class", "cylinder") + attr("data-name", c.name));
  }
  if (!scenario.scene.cylinders.empty()) {
    map.legend({.symbol = Symbol::marker,
                .paint = kTreePaint,
                .label = legend_label("obstacle", scenario.scene.cylinders),
                .size = 14.0});
  }
  for (const Box& b : scenario.scene.boxes) {
    map.rect(b.min.head<2>(), b.max.head<2>(), kBoxPaint,
             attr("class", "box") + attr("data-name", b.name));
  }
  if (!scenario.scene.boxes.empty()) {
    map.legend({.paint = kBoxPaint, .label = legend_label("obstacle", scenario.scene.boxes)});
  }
  for (const LookAlike& l : scenario.world.look_alikes) {
    map.circle(l.centre, l.radius, kLookAlikePaint,
               attr("class", "look-alike") + attr("data-name", l.name));
  }
  if (!scenario.world.look_alikes.empty()) {
    map.legend({.symbol = Symbol::marker,
                .paint = kLookAlikePaint,
                .label = legend_label("look-alike", scenario.world.look_alikes),
                .size = 14.0});
  }
}

/// The victim sites as crosses on a white outline.
void draw_sites(SvgMap& map, const SimScenario& scenario) {
  for (const VictimSite& site : scenario.world.sites) {
    map.marker(Marker::cross, site.position, kSiteSize, kSiteHalo);
    map.marker(Marker::cross, site.position, kSiteSize, kSitePaint,
               attr("class", "victim-site") + attr("data-name", site.name));
  }
  if (!scenario.world.sites.empty()) {
    map.legend({.symbol = LegendEntry::Symbol::marker,
                .paint = kSitePaint,
                .label = "victim site",
                .marker = Marker::cross,
                .size = 12.0});
  }
}

/// The names of the obstacles and sites, last, over everything.
void draw_labels(SvgMap& map, const SimScenario& scenario) {
  const TextStyle name{.size = 11.0, .fill = "#1e1e1e", .halo = true};
  TextStyle centred = name;
  centred.anchor = "middle";
  for (const Cylinder& c : scenario.scene.cylinders) {
    map.label(c.centre, c.name, {0.0, 4.0}, centred);
  }
  for (const Box& b : scenario.scene.boxes) {
    map.label({b.max.x(), (b.min.y() + b.max.y()) / 2.0}, b.name, {5.0, 4.0}, name);
  }
  const TextStyle site{.size = 13.0, .fill = "#111111", .bold = true, .halo = true};
  for (const VictimSite& s : scenario.world.sites) map.label(s.position, s.name, {9.0, -8.0}, site);
}

/// A flown path as polylines, one per stretch under the same control: the
/// planner's thick, the survey's thin. Samples after `until` are left out,
/// and so are samples closer than a pixel to the last one kept (hovering),
/// but never the last.
void draw_track(SvgMap& map, std::span<const PathSample> path, const std::string& colour,
                double opacity, const std::string& where,
                double until = std::numeric_limits<double>::infinity()) {
  constexpr double kMinStep = 0.1;  // m
  std::vector<Eigen::Vector2d> stretch;
  Eigen::Vector2d last = Eigen::Vector2d::Zero();
  bool planning = false;
  const auto flush = [&] {
    if (stretch.back() != last) stretch.push_back(last);
    if (stretch.size() < 2) return;
    const Paint paint{.stroke = colour, .width = planning ? 2.8 : 1.3, .opacity = opacity};
    map.polyline(stretch, paint, attr("class", planning ? "track-planner" : "track-survey"));
  };
  for (std::size_t i = 0; i < path.size() && path[i].time <= until; ++i) {
    require_finite(path[i].position, where, "path sample");
    last = path[i].position.head<2>();
    if (stretch.empty()) {
      planning = path[i].planning;
      stretch.push_back(last);
    } else if (path[i].planning != planning) {
      flush();
      stretch.assign(1, last);
      planning = path[i].planning;
    } else if ((last - stretch.back()).norm() >= kMinStep) {
      stretch.push_back(last);
    }
  }
  if (!stretch.empty()) flush();
}

/// "1 run", "3 runs".
std::string counted(std::size_t count, std::string_view noun) {
  return std::to_string(count) + " " + std::string(noun) + (count == 1 ? "" : "s");
}

/// The count's colour on a sequential ramp (ColorBrewer YlOrRd without its
/// palest step, which would vanish on the area's fill).
std::string ramp(double t) {
  static constexpr std::array<std::array<double, 3>, 5> kStops = {
      {{254, 217, 118}, {254, 178, 76}, {253, 141, 60}, {240, 59, 32}, {189, 0, 38}}};
  const double at = std::clamp(t, 0.0, 1.0) * static_cast<double>(kStops.size() - 1);
  const auto low = std::min(static_cast<std::size_t>(at), kStops.size() - 2);
  const double f = at - static_cast<double>(low);
  std::string colour = "#";
  for (std::size_t k = 0; k < 3; ++k) {
    const auto v =
        static_cast<int>(std::lround(kStops[low][k] * (1.0 - f) + kStops[low + 1][k] * f));
    constexpr std::string_view kHex = "0123456789abcdef";
    colour += kHex[static_cast<std::size_t>(v / 16)];
    colour += kHex[static_cast<std::size_t>(v % 16)];
  }
  return colour;
}

}  // namespace

std::string format_tables(std::span<const EvaluationCell> cells) {
  const std::vector<TableRow> rows = table_rows(cells);
  support::Table outcomes =
      figures_table({"mode (site)", "runs", "TP %", "FP %", "FN %", "crashes", "paper runs",
                     "paper TP %", "paper FP %", "paper FN %", "inspections / run",
                     "silent over victim %"});
  for (const TableRow& row : rows) {
    const EvaluationCell& c = *row.cell;
    const std::optional<PaperRow>& p = row.paper;
    outcomes.add_row({mode_site(c.mode, c.site), std::to_string(c.runs), percent(c.true_positive),
                      percent(c.false_positive), percent(c.false_negative),
                      std::to_string(c.crashes), p ? std::to_string(p->runs) : "-", p ? percent(p->true_positive) : "-",
                      p ? percent(p->false_positive) : "-", p ? percent(p->false_negative) : "-",
                      format_finite(c.mean_inspections, 2), percent(c.silent_over_victim)});
  }
  support::Table durations =
      figures_table({"mode (site)", "located", "mean (s)", "SD", "SE", "paper mean", "paper SD",
                     "paper SE", "max planning (ms)"});
  for (const TableRow& row : rows) {
    const EvaluationCell& c = *row.cell;
    const std::optional<PaperRow>& p = row.paper;
    durations.add_row({mode_site(c.mode, c.site),
                       std::to_string(c.located) + "/" + std::to_string(c.runs),
                       format_finite(c.mean_time, 2), format_finite(c.sd_time, 2),
                       format_finite(c.se_time, 2), p ? optional_time(p->mean_time) : "-",
                       p ? optional_time(p->sd_time) : "-", p ? optional_time(p->se_time) : "-",
                       format_finite(c.max_planning_ms, 2)});
  }
  std::string text =
      "Detection outcomes per run (paper: Tab. metrics_rgb). Silent over victim: of the "
      "planner steps that ended with the victim under the camera (at the reported pose), the "
      "share that reported no detection, what a detector profile's miss_probability is "
      "fitted to\n\n" +
      support::render_markdown(outcomes) +
      "\nTime to locate the victim, s, over the runs that located it (paper: Tab. "
      "duration_rgb; it gives mission mode one figure for both sites)\n\n" +
      support::render_markdown(durations);
  std::map<int, ConfidenceBin> by_height;
  for (const EvaluationCell& c : cells) {
    for (const auto& [height, bin] : c.confidence_by_height) by_height[height].merge(bin);
  }
  if (by_height.empty()) return text;
  support::Table confidence = figures_table({"height (m)", "steps", "mean", "SD"});
  for (const auto& [height, bin] : by_height) {
    const double n = static_cast<double>(bin.steps);
    const double mean = bin.sum / n;
    const double sd = bin.steps > 1 ? std::sqrt(std::max(0.0, (bin.squares - n * mean * mean) /
                                                                   (n - 1.0)))
                                    : std::numeric_limits<double>::quiet_NaN();
    confidence.add_row(
        {std::to_string(height), std::to_string(bin.steps), format_finite(mean, 3),
         format_finite(sd, 3)});
  }
  return text +
         "\nMeasured confidence of the planner steps over the victim that reported a "
         "detection, over every mode and site above, by the reported height rounded to the "
         "metre: what a detector profile's planner_confidence is fitted to\n\n" +
         support::render_markdown(confidence);
}

void write_reports_geojson(std::ostream& out, const SimScenario& scenario,
                           std::span<const RunRecord> runs) {
  Json features = Json::array();
  for (const LocatedReport& r : locate_reports(scenario, runs, "abt::sar::write_reports_geojson")) {
    features.push_back({{"type", "Feature"},
                        {"geometry",
                         {{"type", "Point"},
                          {"coordinates", Json::array({r.geo.longitude_deg, r.geo.latitude_deg})}}},
                        {"properties",
                         {{"mode", to_string(r.run->mode)},
                          {"site", r.run->site},
                          {"seed", r.run->seed},
                          {"time_s", r.report->time},
                          {"confidence", r.report->confidence},
                          {"frames", r.report->frames},
                          {"true_victim", r.true_victim},
                          {"x_m", r.report->position.x()},
                          {"y_m", r.report->position.y()}}}});
  }
  const Json collection = {{"type", "FeatureCollection"}, {"features", std::move(features)}};
  out << document_text(collection) << '\n';
}

void write_reports_csv(std::ostream& out, const SimScenario& scenario,
                       std::span<const RunRecord> runs) {
  std::string csv =
      "mode,site,seed,time_s,latitude,longitude,x_m,y_m,confidence,frames,true_victim\n";
  for (const LocatedReport& r : locate_reports(scenario, runs, "abt::sar::write_reports_csv")) {
    const std::vector<std::string> fields = {
        std::string(to_string(r.run->mode)),
        csv_field(r.run->site),
        std::to_string(r.run->seed),
        format_finite(r.report->time, 2, ""),
        format_finite(r.geo.latitude_deg, 7),
        format_finite(r.geo.longitude_deg, 7),
        format_finite(r.report->position.x(), 3),
        format_finite(r.report->position.y(), 3),
        format_finite(r.report->confidence, 3, ""),
        std::to_string(r.report->frames),
        r.true_victim ? "true" : "false"};
    for (std::size_t i = 0; i < fields.size(); ++i) csv += (i == 0 ? "" : ",") + fields[i];
    csv += '\n';
  }
  out << csv;
}

namespace {

/// The log of one run: run.json's document and a line of runs.jsonl.
Json run_log(const SimScenario& scenario, const RunRecord& run) {
  // A log: non-finite numbers are written as null (nlohmann's way) rather
  // than refused, and so is the WGS84 position of a non-finite location.
  const auto located = [&](const Eigen::Vector2d& p) {
    Json position = {{"x", p.x()}, {"y", p.y()}, {"lat", nullptr}, {"lon", nullptr}};
    if (p.allFinite()) {
      const GeoPoint geo = geodetic(scenario, p);
      position["lat"] = geo.latitude_deg;
      position["lon"] = geo.longitude_deg;
    }
    return position;
  };
  Json reports = Json::array();
  for (const VictimReport& r : run.reports) {
    Json report = {{"time", r.time}};
    report.update(located(r.position));
    report.update(Json{{"confidence", r.confidence},
                       {"frames", r.frames},
                       {"true_victim", at_victim(scenario, run, r.position)}});
    reports.push_back(std::move(report));
  }
  Json inspections = Json::array();
  for (const InspectionRecord& i : run.inspections) {
    inspections.push_back({{"start", i.start},
                           {"end", i.end},
                           {"x", i.at.x()},
                           {"y", i.at.y()},
                           {"steps", i.steps},
                           {"confirmed", i.confirmed}});
  }
  Json detections = Json::array();
  for (const DetectionRecord& d : run.detections) {
    detections.push_back({{"time", d.time},
                          {"x", d.ground.x()},
                          {"y", d.ground.y()},
                          {"score", d.score},
                          {"source", source_style(d.source).name}});
  }
  Json steps = Json::array();
  for (const StepRecord& s : run.steps) {
    const SearchObservation& o = s.observation;
    steps.push_back({{"step", s.step},
                     {"time", s.time},
                     {"action", to_string(s.action)},
                     {"observation",
                      {{"x", o.x},
                       {"y", o.y},
                       {"z", o.z},
                       {"detected", o.detected},
                       {"victim_x", o.victim_x},
                       {"victim_y", o.victim_y},
                       {"confidence", o.confidence},
                       {"obstacle_ahead", o.obstacle_ahead}}},
                     {"frames", s.frames},
                     {"planning_ms", s.planning_ms},
                     {"update_ms", s.update_ms},
                     {"repair_ms", s.repair_ms},
                     {"episodes_repaired", s.episodes_repaired},
                     {"episodes", s.episodes},
                     {"particles", s.particles},
                     {"update", s.update}});
  }
  Json path = Json::array();
  for (const PathSample& p : run.path) {
    path.push_back({{"t", p.time},
                    {"x", p.position.x()},
                    {"y", p.position.y()},
                    {"z", p.position.z()},
                    {"planning", p.planning}});
  }
  Json log = {
      {"scenario", scenario.name},
      {"mode", to_string(run.mode)},
      {"site", run.site},
      {"seed", run.seed},
      {"victim", run.victim ? located(*run.victim) : Json(nullptr)},
      {"mean_wind", run.mean_wind},
      {"flight_time", run.flight_time},
      {"distance", run.distance},
      {"end_reason", run.end_reason},
      {"crashed", run.crashed},
      {"outcome",
       {{"true_positive", run.true_positive},
        {"false_positive", run.false_positive},
        {"false_negative", run.false_negative},
        {"time_to_locate", run.time_to_locate ? Json(*run.time_to_locate) : Json(nullptr)}}},
      {"steps_over_victim", run.steps_over_victim},
      {"silent_over_victim", run.silent_over_victim},
      {"max_planning_ms", run.max_planning_ms},
      {"boot_planning_ms", run.boot_planning_ms},
      {"frames", run.frames},
      {"reports", std::move(reports)},
      {"inspections", std::move(inspections)},
      {"detections", std::move(detections)},
      {"steps", std::move(steps)},
      {"path", std::move(path)}};
  return log;
}

}  // namespace

void write_run_json(std::ostream& out, const SimScenario& scenario, const RunRecord& run) {
  out << document_text(run_log(scenario, run)) << '\n';
}

void write_runs_jsonl(std::ostream& out, const SimScenario& scenario,
                      std::span<const RunRecord> runs) {
  support::JsonLines lines(out);
  for (const RunRecord& run : runs) lines.write_text(document_text(run_log(scenario, run)));
}

void write_map_svg(std::ostream& out, const SimScenario& scenario) {
  SvgMap map(scenario, "Survey area", scenario.name + "; local frame, m from the first corner");
  draw_ground(map, scenario);
  draw_sites(map, scenario);
  draw_labels(map, scenario);
  map.write(out);
}

void write_paths_svg(std::ostream& out, const SimScenario& scenario, std::span<const RunRecord> runs) {
  SvgMap map(scenario, "Flown paths", scenario.name + "; " + counted(runs.size(), "run"));
  draw_ground(map, scenario);
  std::array<bool, 3> modes{};
  std::array<bool, 3> sources{};
  std::array<bool, 2> control{};  // survey, planner
  // Fainter as the runs pile up, so that the common ground shows darker.
  const double opacity = std::clamp(
      2.0 / std::sqrt(static_cast<double>(std::max<std::size_t>(runs.size(), 1))), 0.3, 0.9);
  for (const RunRecord& run : runs) {
    const std::string where = "abt::sar::write_paths_svg: run " + run_label(run);
    map.begin_group(attr("class", "run") + attr("data-mode", to_string(run.mode)) +
                    attr("data-site", run.site) + attr("data-seed", std::to_string(run.seed)));
    draw_track(map, run.path, mode_colour(run.mode), opacity, where);
    map.end_group();
    modes[static_cast<std::size_t>(run.mode)] = true;
    for (const PathSample& p : run.path) control[p.planning ? 1 : 0] = true;
  }
  map.begin_group(attr("class", "detections"));
  for (const RunRecord& run : runs) {
    const std::string where = "abt::sar::write_paths_svg: run " + run_label(run);
    for (const DetectionRecord& d : run.detections) {
      require_finite(d.ground, where, "detection");
      const SourceStyle& style = source_style(d.source);
      map.marker(Marker::dot, d.ground, 3.6, {.fill = std::string(style.colour), .opacity = 0.75},
                 attr("class", "detection") + attr("data-source", style.name));
      sources[static_cast<std::size_t>(d.source)] = true;
    }
  }
  map.end_group();
  draw_sites(map, scenario);
  std::array<bool, 2> outcomes{};  // elsewhere, at the victim
  map.begin_group(attr("class", "reports"));
  for (const RunRecord& run : runs) {
    const std::string where = "abt::sar::write_paths_svg: run " + run_label(run);
    for (const VictimReport& r : run.reports) {
      require_finite(r.position, where, "reported location");
      const bool hit = at_victim(scenario, run, r.position);
      map.marker(hit ? Marker::star : Marker::diamond, r.position, hit ? 15.0 : 11.0,
                 {.fill = mode_colour(run.mode), .stroke = "#1a1a1a", .width = 1.0},
                 attr("class", hit ? "report true-report" : "report false-report"));
      outcomes[hit ? 1 : 0] = true;
    }
  }
  map.end_group();
  draw_labels(map, scenario);

  using Symbol = LegendEntry::Symbol;
  for (std::size_t m = 0; m < modes.size(); ++m) {
    if (!modes[m]) continue;
    const auto mode = static_cast<FlightMode>(m);
    map.legend({.symbol = Symbol::line,
                .paint = {.stroke = mode_colour(mode), .width = 2.8},
                .label = std::string(to_string(mode)) + " mode"});
  }
  if (control[0]) {
    map.legend({.symbol = Symbol::line,
                .paint = {.stroke = "#555555", .width = 1.3},
                .label = "survey (autopilot)"});
  }
  if (control[1]) {
    map.legend({.symbol = Symbol::line,
                .paint = {.stroke = "#555555", .width = 2.8},
                .label = "planner in control"});
  }
  for (std::size_t s = 0; s < sources.size(); ++s) {
    if (!sources[s]) continue;
    map.legend({.symbol = Symbol::marker,
                .paint = {.fill = std::string(kSources[s].colour)},
                .label = std::string(kSources[s].legend),
                .size = 5.0});
  }
  const Paint report_paint{.fill = "#ffffff", .stroke = "#1a1a1a", .width = 1.0};
  if (outcomes[1]) {
    map.legend({.symbol = Symbol::marker,
                .paint = report_paint,
                .label = "report at the victim (<= " +
                         detail::format_number(scenario.world.match_radius) + " m)",
                .marker = Marker::star,
                .size = 15.0});
  }
  if (outcomes[0]) {
    map.legend({.symbol = Symbol::marker,
                .paint = report_paint,
                .label = "report elsewhere",
                .marker = Marker::diamond,
                .size = 11.0});
  }
  map.write(out);
}

void write_particles_svg(std::ostream& out, const SimScenario& scenario, const RunRecord& run,
                         const ParticleSnapshot& snapshot) {
  const std::string where = "abt::sar::write_particles_svg: run " + run_label(run);
  require_finite(snapshot.uav, where, "UAV position");
  const std::string time = format_finite(snapshot.time, 1) + " s";
  SvgMap map(scenario, "Belief at step " + std::to_string(snapshot.step) + ", t = " + time,
             scenario.name + "; " + run_label(run));
  draw_ground(map, scenario);
  const std::string colour = mode_colour(run.mode);
  draw_track(map, run.path, colour, 0.9, where, snapshot.time);
  const Footprint footprint =
      project_footprint(scenario.camera, snapshot.uav, scenario.settings.yaw);
  const Paint footprint_paint{
      .fill = "#3182bd", .stroke = "#08519c", .width = 1.5, .fill_opacity = 0.18, .dash = "6 3"};
  map.polygon(footprint.corners, footprint_paint, attr("class", "footprint"));
  const Paint particle_paint{.fill = "#d7301f", .opacity = 0.4};
  map.begin_group(attr("class", "particles"));
  for (const Eigen::Vector2d& p : snapshot.victims) {
    require_finite(p, where, "victim particle");
    map.marker(Marker::dot, p, 4.0, particle_paint, attr("class", "particle"));
  }
  map.end_group();
  draw_sites(map, scenario);
  const Paint uav_paint{.fill = "#1a1a1a", .stroke = "#ffffff", .width = 1.5};
  map.marker(Marker::dot, snapshot.uav.head<2>(), 11.0, uav_paint, attr("class", "uav"));
  const Paint victim_paint{.stroke = "#1a1a1a", .width = 2.0};
  if (run.victim) {
    require_finite(*run.victim, where, "victim");
    map.marker(Marker::dot, *run.victim, 20.0, victim_paint, attr("class", "true-victim"));
  }
  draw_labels(map, scenario);

  using Symbol = LegendEntry::Symbol;
  map.legend({.symbol = Symbol::line,
              .paint = {.stroke = colour, .width = 2.0},
              .label = "path flown so far"});
  map.legend({.paint = footprint_paint, .label = "camera footprint"});
  map.legend({.symbol = Symbol::marker, .paint = uav_paint, .label = "UAV", .size = 11.0});
  map.legend({.symbol = Symbol::marker,
              .paint = {.fill = "#d7301f", .opacity = 0.6},
              .label = "victim particle",
              .size = 5.0});
  if (run.victim) {
    map.legend({.symbol = Symbol::marker,
                .paint = victim_paint,
                .label = "true victim",
                .marker = Marker::dot,
                .size = 16.0});
  }
  const std::size_t total = snapshot.victims.size() + snapshot.absent;
  const double absent_share =
      total == 0 ? std::numeric_limits<double>::quiet_NaN()
                 : static_cast<double>(snapshot.absent) / static_cast<double>(total);
  map.note("step " + std::to_string(snapshot.step) + ", t = " + time);
  const Eigen::Vector3d& uav = snapshot.uav;
  map.note("UAV at (" + format_finite(uav.x(), 1) + ", " + format_finite(uav.y(), 1) + ", " +
           format_finite(uav.z(), 1) + ") m");
  map.note(counted(total, "particle") + ", " + std::to_string(snapshot.victims.size()) +
           " with a victim");
  map.note("absent: " + std::to_string(snapshot.absent) + " (" + percent(absent_share) + " %)");
  map.write(out);
}

void write_heatmap_svg(std::ostream& out, const SimScenario& scenario, std::span<const RunRecord> runs,
                       double cell) {
  if (!std::isfinite(cell) || cell <= 0.0) {
    detail::raise<InvalidArgument>("abt::sar::write_heatmap_svg: cell " +
                                   detail::format_number(cell) + " m must be positive and finite");
  }
  // Cells are multiples of `cell` from the frame's origin, indexed as doubles
  // (no overflow for far-off reports).
  std::map<std::pair<double, double>, std::size_t> counts;
  std::vector<Eigen::Vector2d> victims;
  std::size_t reports = 0;
  for (const RunRecord& run : runs) {
    const std::string where = "abt::sar::write_heatmap_svg: run " + run_label(run);
    for (const VictimReport& r : run.reports) {
      require_finite(r.position, where, "reported location");
      ++counts[{std::floor(r.position.x() / cell), std::floor(r.position.y() / cell)}];
      ++reports;
    }
    if (run.victim && std::find(victims.begin(), victims.end(), *run.victim) == victims.end()) {
      require_finite(*run.victim, where, "victim");
      victims.push_back(*run.victim);
    }
  }
  std::size_t most = 0;
  for (const auto& entry : counts) most = std::max(most, entry.second);

  SvgMap map(scenario, "Reported victim locations",
             scenario.name + "; " + counted(runs.size(), "run") + ", " +
                 detail::format_number(cell) + " m cells");
  draw_ground(map, scenario);
  const auto shade = [&](std::size_t count) {
    return ramp(most <= 1 ? 1.0 : static_cast<double>(count - 1) / static_cast<double>(most - 1));
  };
  // The truth under the cells: the cells at the sites are what matters.
  const Paint radius_paint{.stroke = "#333333", .width = 1.5, .dash = "6 4"};
  for (const Eigen::Vector2d& v : victims) {
    map.circle(v, scenario.world.match_radius, radius_paint, attr("class", "match-radius"));
  }
  draw_sites(map, scenario);
  map.begin_group(attr("class", "heatmap"));
  for (const auto& [index, count] : counts) {
    const Eigen::Vector2d low(index.first * cell, index.second * cell);
    map.rect(low, low + Eigen::Vector2d(cell, cell),
             {.fill = shade(count), .stroke = "#7a0019", .width = 0.5, .opacity = 0.9},
             attr("class", "heat-cell") + attr("data-count", std::to_string(count)));
  }
  map.end_group();
  draw_labels(map, scenario);

  using Symbol = LegendEntry::Symbol;
  if (!victims.empty()) {
    map.legend({.symbol = Symbol::marker,
                .paint = radius_paint,
                .label = "match radius (" + detail::format_number(scenario.world.match_radius) +
                         " m) of the victim",
                .marker = Marker::dot,
                .size = 16.0});
  }
  // Up to five steps of the ramp, from one report to the most in a cell.
  std::vector<std::size_t> shown;
  for (std::size_t k = 0; k < 5 && most > 0; ++k) {
    const auto count = 1 + static_cast<std::size_t>(std::lround(static_cast<double>(most - 1) *
                                                                static_cast<double>(k) / 4.0));
    if (shown.empty() || shown.back() != count) shown.push_back(count);
  }
  for (const std::size_t count : shown) {
    map.legend({.paint = {.fill = shade(count), .stroke = "#8a8a8a", .width = 0.5},
                .label = counted(count, "report") + (count == most ? " (max)" : "")});
  }
  map.note(counted(reports, "report") + " from " + counted(runs.size(), "run"));
  map.note("cell: " + detail::format_number(cell) + " m x " + detail::format_number(cell) + " m");
  map.write(out);
}


namespace {

// ---- the evaluation's summary ----

/// A guess at a text's width (px) on the wide side (DejaVu Sans, the first
/// font the pictures name, is wider than Helvetica): enough to keep labels
/// apart and inside the picture.
double text_width(std::string_view text, double size, bool bold = false) {
  return static_cast<double>(text.size()) * size * (bold ? 0.68 : 0.62);
}

/// A value axis from 0 at the pixel row `bottom` up to `top_value` at `top`,
/// with a tick every `step`.
struct ValueAxis {
  double top = 0.0;
  double bottom = 0.0;
  double top_value = 1.0;
  double step = 1.0;

  [[nodiscard]] double y(double value) const {
    return bottom - (bottom - top) * value / top_value;
  }
};

/// The modes and sites in the order the cells first name them, and the cell
/// of each pair: null where there is none, the first where there are more.
struct CellTable {
  std::vector<FlightMode> modes;
  std::vector<std::string> sites;
  std::vector<std::vector<const EvaluationCell*>> at;  ///< [site][mode]

  explicit CellTable(std::span<const EvaluationCell> cells) {
    for (const EvaluationCell& c : cells) {
      if (std::find(modes.begin(), modes.end(), c.mode) == modes.end()) modes.push_back(c.mode);
      if (std::find(sites.begin(), sites.end(), c.site) == sites.end()) sites.push_back(c.site);
    }
    at.assign(sites.size(), std::vector<const EvaluationCell*>(modes.size(), nullptr));
    for (const EvaluationCell& c : cells) {
      const auto site = std::find(sites.begin(), sites.end(), c.site) - sites.begin();
      const auto mode = std::find(modes.begin(), modes.end(), c.mode) - modes.begin();
      const EvaluationCell*& slot =
          at[static_cast<std::size_t>(site)][static_cast<std::size_t>(mode)];
      if (slot == nullptr) slot = &c;
    }
  }
};

/// Whether the cell has a time to draw: a run that located the victim.
bool has_time(const EvaluationCell& c) { return c.located > 0 && std::isfinite(c.mean_time); }

/// The half-length of the time's error bar, 2 SE; 0 without an SE (one run).
double time_error(const EvaluationCell& c) {
  return std::isfinite(c.se_time) ? 2.0 * c.se_time : 0.0;
}

void check_summary_cell(const EvaluationCell& c) {
  const std::string where = "abt::sar::write_summary_svg: " + mode_site(c.mode, c.site);
  const std::array<std::pair<std::string_view, double>, 2> shares = {
      {{"true positive", c.true_positive}, {"false positive", c.false_positive}}};
  for (const auto& [name, share] : shares) {
    if (!std::isnan(share) && !(share >= 0.0 && share <= 1.0)) {
      detail::raise<InvalidArgument>(where + ": a " + std::string(name) + " share of " +
                                     detail::format_number(share) + ", not in [0, 1]");
    }
  }
  const std::array<std::pair<std::string_view, double>, 2> times = {
      {{"mean time", c.mean_time}, {"time SE", c.se_time}}};
  for (const auto& [name, time] : times) {
    if (!std::isnan(time) && !(time >= 0.0 && std::isfinite(time))) {
      detail::raise<InvalidArgument>(where + ": a " + std::string(name) + " of " +
                                     detail::format_number(time) + " s");
    }
  }
}

/// "10 runs per mode and site, 60 in all".
std::string runs_text(std::span<const EvaluationCell> cells) {
  if (cells.empty()) return "no runs";
  std::size_t least = std::numeric_limits<std::size_t>::max();
  std::size_t most = 0;
  std::size_t total = 0;
  for (const EvaluationCell& c : cells) {
    least = std::min(least, c.runs);
    most = std::max(most, c.runs);
    total += c.runs;
  }
  const std::string per =
      least == most ? counted(most, "run") : std::to_string(least) + " to " + counted(most, "run");
  return per + " per mode and site, " + std::to_string(total) + " in all";
}

/// The summary chart: a column a site and in it a group of bars a mode, on
/// two value axes shared by all columns (percent of runs above, seconds
/// below), a legend on the right.
class SummaryChart {
 public:
  SummaryChart(const SimScenario& scenario, std::span<const EvaluationCell> cells)
      : table_(cells),
        title_("Evaluation: " + scenario.name),
        subtitle_(runs_text(cells)) {
    const auto modes = static_cast<double>(table_.modes.size());
    content_ = modes == 0.0 ? 0.0 : modes * kModeWidth + (modes - 1.0) * kModeGap;
    double x = kLeft;
    for (const std::string& site : table_.sites) {
      const double width =
          std::max({content_ + kSitePad, kMinPlot / static_cast<double>(table_.sites.size()),
                    text_width(site, kSiteLabel.size, true) + 16.0});
      columns_.push_back({x, width});
      x += width;
    }
    right_ = std::max(x, kLeft + kMinPlot);
    double reach = 0.0;
    for (const EvaluationCell& c : cells) {
      if (has_time(c)) reach = std::max(reach, c.mean_time + time_error(c));
    }
    if (!(reach > 0.0)) reach = 10.0;  // nothing located: an axis all the same
    const double step = nice_length(reach / 3.0);
    time_ = {kTimeTop, kTimeTop + kTimeHeight, std::ceil(reach / step) * step, step};
  }

  void write(std::ostream& out) const {
    SvgCanvas chart;
    draw_axis(chart, percent_, "%", "percent-axis", "Detection outcomes (% of runs)");
    draw_axis(chart, time_, "s", "time-axis", "Time to locate the victim (s)");
    for (std::size_t s = 0; s < table_.sites.size(); ++s) draw_site(chart, s);
    if (table_.sites.empty()) {
      chart.text({(kLeft + right_) / 2.0, percent_.y(50.0)}, "no evaluation cells",
                 {.size = 13.0, .anchor = "middle", .fill = "#555555"});
    }
    for (const ValueAxis* axis : {&percent_, &time_}) {
      chart.line({kLeft, axis->bottom}, {right_, axis->bottom}, {.stroke = "#555555"});
    }

    SvgCanvas legend;
    const double legend_x = right_ + kLegendGap;
    const std::vector<LegendEntry> entries = legend_entries();
    const std::vector<std::string> notes = {"TP, FP: % of the runs, a pair of",
                                            "bars a mode (TP left, FP right)",
                                            "time: mean over the runs that",
                                            "located the victim (n/N below)"};
    const double legend_end =
        draw_legend(legend, {legend_x, percent_.top - kHeadingRise}, entries, notes);
    double legend_width = text_width("Legend", 13.0, true);
    for (const LegendEntry& e : entries) {
      legend_width = std::max(legend_width, 36.0 + text_width(e.label, 12.0));
    }
    for (const std::string& note : notes) {
      legend_width = std::max(legend_width, text_width(note, 12.0));
    }

    const double width = std::max({legend_x + legend_width + kMargin,
                                   kMargin + text_width(title_, kTitle.size, true) + kMargin,
                                   kMargin + text_width(subtitle_, kSubtitle.size) + kMargin});
    const double height = std::max(kSiteLabelBelowTime + time_.bottom, legend_end) + kMargin;
    SvgCanvas svg;
    svg.rect({0.0, 0.0}, {width, height}, {.fill = "#ffffff"});
    svg.text({kMargin, 28.0}, title_, kTitle);
    svg.text({kMargin, 48.0}, subtitle_, kSubtitle);
    svg.append(chart);
    svg.append(legend);
    support::write_svg(out,
                       {.width = width,
                        .height = height,
                        .title = title_ + "; " + subtitle_,
                        .font_family = "DejaVu Sans, Helvetica, Arial, sans-serif"},
                       svg);
  }

 private:
  struct Column {
    double x = 0.0;  ///< left edge (px)
    double width = 0.0;
  };

  static constexpr double kMargin = 16.0;
  static constexpr double kLeft = 64.0;  ///< the charts' left edge: the tick labels before it
  static constexpr double kBar = 18.0;   ///< the width of a TP or FP bar
  static constexpr double kPairGap = 2.0;
  static constexpr double kModeWidth = 2.0 * kBar + kPairGap;  ///< a mode's TP and FP bars
  static constexpr double kModeGap = 12.0;
  static constexpr double kTimeBar = 22.0;
  static constexpr double kSitePad = 40.0;  ///< about a site's bars, within its column
  static constexpr double kMinPlot = 300.0;
  static constexpr double kLegendGap = 36.0;
  static constexpr double kHeadingRise = 24.0;  ///< a chart's heading above its top
  static constexpr double kPercentTop = 104.0;
  static constexpr double kPercentHeight = 200.0;
  static constexpr double kTimeTop = kPercentTop + kPercentHeight + 84.0;
  static constexpr double kTimeHeight = 180.0;
  static constexpr double kSiteLabelBelowPercent = 20.0;
  static constexpr double kCountBelowTime = 14.0;  ///< the n/N labels
  static constexpr double kSiteLabelBelowTime = 32.0;
  static inline const TextStyle kTitle{.size = 17.0, .bold = true};
  static inline const TextStyle kSubtitle{.size = 12.0, .fill = "#555555"};
  static inline const TextStyle kSiteLabel{.size = 12.0, .anchor = "middle", .bold = true};
  static inline const TextStyle kValue{.size = 9.0, .anchor = "middle", .fill = "#333333"};

  /// The grid lines with their values, the axis line and the chart's heading.
  void draw_axis(SvgCanvas& to, const ValueAxis& axis, std::string_view unit,
                 std::string_view name, std::string_view heading) const {
    to.text({kLeft, axis.top - kHeadingRise}, heading, {.size = 13.0, .bold = true});
    to.begin_group(attr("class", name));
    const TextStyle tick{.size = 10.0, .anchor = "end", .fill = "#666666"};
    // A multiple of the step, not a running sum: "0.6", not "0.6000000000000001".
    for (double k = 0.0; k * axis.step <= axis.top_value * (1.0 + 1e-9); ++k) {
      const double value = k * axis.step;
      const double y = axis.y(value);
      to.line({kLeft, y}, {right_, y}, {.stroke = "#e4e4e0"},
              attr("class", "tick") + attr("data-value", detail::format_number(value)));
      to.line({kLeft - 4.0, y}, {kLeft, y}, {.stroke = "#8a8a8a"});
      to.text({kLeft - 7.0, y + 3.5}, detail::format_number(value) + " " + std::string(unit),
              tick);
    }
    to.line({kLeft, axis.top}, {kLeft, axis.bottom}, {.stroke = "#8a8a8a"});
    to.end_group();
  }

  void draw_site(SvgCanvas& to, std::size_t s) const {
    const Column& column = columns_[s];
    const std::string& site = table_.sites[s];
    to.begin_group(attr("class", "site") + attr("data-site", site));
    if (s > 0) {
      for (const ValueAxis* axis : {&percent_, &time_}) {
        to.line({column.x, axis->top}, {column.x, axis->bottom},
                {.stroke = "#c8c8c8", .dash = "4 4"});
      }
    }
    const double first = column.x + (column.width - content_) / 2.0;
    for (std::size_t m = 0; m < table_.modes.size(); ++m) {
      if (const EvaluationCell* cell = table_.at[s][m]) {
        draw_cell(to, *cell, first + static_cast<double>(m) * (kModeWidth + kModeGap));
      }
    }
    const double centre = column.x + column.width / 2.0;
    to.text({centre, percent_.bottom + kSiteLabelBelowPercent}, site, kSiteLabel,
            attr("class", "site-label"));
    to.text({centre, time_.bottom + kSiteLabelBelowTime}, site, kSiteLabel,
            attr("class", "site-label"));
    to.end_group();
  }

  /// One mode at one site, its bars from `x` (px) on.
  void draw_cell(SvgCanvas& to, const EvaluationCell& c, double x) const {
    const std::string colour = mode_colour(c.mode);
    const std::string data = attr("data-mode", to_string(c.mode)) + attr("data-site", c.site);
    const auto share_bar = [&](double share, double left, const Paint& paint,
                               std::string_view name) {
      const double centre = left + kBar / 2.0;
      if (std::isnan(share)) {  // no runs
        to.text({centre, percent_.bottom - 4.0}, "-", kValue);
        return;
      }
      const double top = percent_.y(100.0 * share);
      to.rect({left, top}, {kBar, percent_.bottom - top}, paint,
              attr("class", name) + data + attr("data-value", percent(share)));
      // Whole percents as such; a share like 1 run in 200 with its tenth
      // (0.5, not 0).
      const double value = 100.0 * share;
      const bool whole = std::abs(value - std::round(value)) < 0.05;
      to.text({centre, top - 3.0}, format_finite(value, whole ? 0 : 1), kValue);
    };
    share_bar(c.true_positive, x, {.fill = colour}, "tp-bar");
    share_bar(c.false_positive, x + kBar + kPairGap,
              {.fill = colour, .stroke = colour, .width = 1.0, .fill_opacity = 0.3}, "fp-bar");

    const double centre = x + kModeWidth / 2.0;
    if (has_time(c)) {
      const double top = time_.y(c.mean_time);
      to.rect({centre - kTimeBar / 2.0, top}, {kTimeBar, time_.bottom - top}, {.fill = colour},
              attr("class", "time-bar") + data + attr("data-value", format_finite(c.mean_time, 2)));
      double label = top;
      if (const double error = time_error(c); error > 0.0) {
        const double high = time_.y(c.mean_time + error);
        const double low = time_.y(std::max(0.0, c.mean_time - error));
        const Paint ink{.stroke = "#222222", .width = 1.2};
        to.begin_group(attr("class", "time-error") + data);
        to.line({centre, high}, {centre, low}, ink);
        to.line({centre - 5.0, high}, {centre + 5.0, high}, ink);
        to.line({centre - 5.0, low}, {centre + 5.0, low}, ink);
        to.end_group();
        label = high;
      }
      to.text({centre, label - 4.0}, format_finite(c.mean_time, 0) + " s", kValue);
    } else {
      // Upwards where the bar would stand.
      const SvgPoint at{centre + 3.5, time_.bottom - 6.0};
      to.text(at, "none located", {.size = 10.0, .fill = "#555555"},
              attr("class", "no-time") + data +
                  attr("transform", "rotate(-90 " + support::svg_number(at.x) + " " +
                                        support::svg_number(at.y) + ")"));
    }
    to.text({centre, time_.bottom + kCountBelowTime},
            std::to_string(c.located) + "/" + std::to_string(c.runs), kValue);
  }

  [[nodiscard]] std::vector<LegendEntry> legend_entries() const {
    std::vector<LegendEntry> entries;
    for (const FlightMode mode : table_.modes) {
      entries.push_back(
          {.paint = {.fill = mode_colour(mode)}, .label = std::string(to_string(mode)) + " mode"});
    }
    const std::string grey = "#777777";
    entries.push_back({.paint = {.fill = grey}, .label = "true positive (TP)"});
    entries.push_back({.paint = {.fill = grey, .stroke = grey, .width = 1.0, .fill_opacity = 0.3},
                       .label = "false positive (FP)"});
    entries.push_back({.symbol = LegendEntry::Symbol::line,
                       .paint = {.stroke = "#222222", .width = 1.2},
                       .label = "mean time \u00b1 2 SE"});
    return entries;
  }

  CellTable table_;
  std::string title_;
  std::string subtitle_;
  std::vector<Column> columns_;
  double content_ = 0.0;  ///< the width of a site's bars
  double right_ = 0.0;    ///< the charts' right edge
  ValueAxis percent_{kPercentTop, kPercentTop + kPercentHeight, 100.0, 20.0};
  ValueAxis time_;
};

}  // namespace

void write_summary_svg(std::ostream& out, const SimScenario& scenario,
                       std::span<const EvaluationCell> cells) {
  for (const EvaluationCell& c : cells) check_summary_cell(c);
  SummaryChart(scenario, cells).write(out);
}

}  // namespace abt::sar
