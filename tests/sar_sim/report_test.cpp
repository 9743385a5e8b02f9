// What a mission leaves for people: the tables beside the paper's figures,
// the reported locations as GeoJSON and CSV, the run log, and the SVG
// pictures, each read back (JSON by nlohmann, SVG by a small XML reader that
// checks well-formedness) from runs built by hand.
#include "abt/sar/sim/report.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <set>
#include <optional>
#include <ostream>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "abt/sar/camera.hpp"
#include "abt/sar/detail/format.hpp"
#include "sar/sar_test_support.hpp"

namespace {

using abt::sar::DetectionRecord;
using abt::sar::EvaluationCell;
using abt::sar::FlightMode;
using abt::sar::GeoPoint;
using abt::sar::InspectionRecord;
using abt::sar::ParticleSnapshot;
using abt::sar::PathSample;
using abt::sar::RunRecord;
using abt::sar::SimScenario;
using abt::sar::StepRecord;
using abt::sar::VictimReport;
using abt::sar::test::error_of;
using Source = abt::sar::Detection::Source;
using nlohmann::json;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
/// The pictures' scale for an area as small as the paper's.
constexpr double kPxPerMetre = 10.0;

const Eigen::Vector2d kL1(20.0, 8.0);
const Eigen::Vector2d kL2(9.0, 45.0);

/// The paper's field trial with the world's sites and look-alike set here,
/// so that the tests do not depend on what the default scenario ships.
SimScenario field_trial() {
  SimScenario s = abt::sar::default_sim_scenario();
  s.world.sites = {{"L1", kL1}, {"L2", kL2}};
  s.world.look_alikes = {{"car", {15.9, 19.25}, 2.4}};
  s.world.match_radius = 3.0;
  return s;
}

RunRecord run(FlightMode mode, std::string site, std::uint64_t seed,
              std::optional<Eigen::Vector2d> victim, std::vector<VictimReport> reports = {}) {
  RunRecord r;
  r.mode = mode;
  r.site = std::move(site);
  r.seed = seed;
  r.victim = victim;
  r.reports = std::move(reports);
  return r;
}

VictimReport report(double x, double y, double confidence = 0.9, std::size_t frames = 4,
                    double time = 100.0) {
  return {time, {x, y}, confidence, frames};
}

/// A straight path from `from` to `to`, one sample a second, with the planner
/// in control from `planning_from` to `planning_to` (s).
std::vector<PathSample> path(const Eigen::Vector2d& from, const Eigen::Vector2d& to, int seconds,
                             double planning_from = kInf, double planning_to = kInf) {
  std::vector<PathSample> samples;
  for (int t = 0; t <= seconds; ++t) {
    const double f = static_cast<double>(t) / seconds;
    const Eigen::Vector2d p = from + f * (to - from);
    samples.push_back(
        {static_cast<double>(t), {p.x(), p.y(), 16.0}, t >= planning_from && t <= planning_to});
  }
  return samples;
}

// ---- a small XML reader ----

struct Element {
  std::string name;
  std::map<std::string, std::string> attributes;
  std::string text;  ///< the element's own character data, unescaped
  std::ptrdiff_t parent = -1;
};

/// Elements in document order, or the first thing that makes the text not
/// well-formed XML: an unbalanced or mismatched tag, an unquoted or repeated
/// attribute, a raw '<' or an unknown entity, no single root, text outside it.
struct XmlDocument {
  std::vector<Element> elements;
  std::string error;
};

class XmlReader {
 public:
  explicit XmlReader(std::string_view text) : text_(text) {}

  XmlDocument read() {
    parse();
    return std::move(doc_);
  }

 private:
  /// False at the first error (in doc_.error).
  bool parse() {
    skip_space();
    if (text_.substr(at_, 5) == "<?xml") {
      const std::size_t end = text_.find("?>", at_);
      if (end == std::string_view::npos) return fail("unterminated XML declaration");
      at_ = end + 2;
    }
    std::vector<std::size_t> open;
    bool root_done = false;
    while (at_ < text_.size()) {
      if (text_.substr(at_, 4) == "<!--") {
        const std::size_t end = text_.find("-->", at_);
        if (end == std::string_view::npos) return fail("unterminated comment");
        at_ = end + 3;
      } else if (text_.substr(at_, 2) == "</") {
        at_ += 2;
        const std::string name = read_name();
        skip_space();
        if (open.empty() || doc_.elements[open.back()].name != name || !eat('>')) {
          return fail("unexpected </" + name + ">");
        }
        open.pop_back();
        root_done = open.empty();
      } else if (text_[at_] == '<') {
        if (root_done) return fail("a second root element");
        ++at_;
        Element e;
        e.name = read_name();
        if (e.name.empty()) return fail("a '<' without a tag name");
        e.parent = open.empty() ? -1 : static_cast<std::ptrdiff_t>(open.back());
        if (!read_attributes(e)) return false;
        const bool empty = eat('/');
        if (!eat('>')) return fail("<" + e.name + " not closed by '>'");
        doc_.elements.push_back(std::move(e));
        if (empty) {
          root_done = open.empty();
        } else {
          open.push_back(doc_.elements.size() - 1);
        }
      } else {
        const std::size_t end = std::min(text_.find('<', at_), text_.size());
        std::string data;
        if (!unescape(text_.substr(at_, end - at_), data)) return false;
        if (open.empty()) {
          for (const char c : data) {
            if (!std::isspace(static_cast<unsigned char>(c))) return fail("text outside the root");
          }
        } else {
          doc_.elements[open.back()].text += data;
        }
        at_ = end;
      }
    }
    if (!open.empty()) return fail("<" + doc_.elements[open.back()].name + "> never closed");
    if (doc_.elements.empty()) return fail("no root element");
    return true;
  }

  /// Records the first error; false, for the callers that return it.
  bool fail(const std::string& what) {
    if (doc_.error.empty()) doc_.error = what + " at offset " + std::to_string(at_);
    return false;
  }

  bool eat(char c) {
    if (at_ < text_.size() && text_[at_] == c) {
      ++at_;
      return true;
    }
    return false;
  }

  void skip_space() {
    while (at_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[at_]))) ++at_;
  }

  std::string read_name() {
    const std::size_t start = at_;
    while (at_ < text_.size() &&
           (std::isalnum(static_cast<unsigned char>(text_[at_])) ||
            std::string_view("-_:.").find(text_[at_]) != std::string_view::npos)) {
      ++at_;
    }
    return std::string(text_.substr(start, at_ - start));
  }

  bool read_attributes(Element& e) {
    for (;;) {
      const std::size_t before = at_;
      skip_space();
      if (at_ < text_.size() && (text_[at_] == '/' || text_[at_] == '>')) return true;
      if (at_ == before) return fail("no space before an attribute of <" + e.name + ">");
      const std::string name = read_name();
      if (name.empty() || !eat('=')) return fail("a malformed attribute in <" + e.name + ">");
      if (at_ >= text_.size() || (text_[at_] != '"' && text_[at_] != '\'')) {
        return fail("attribute " + name + " is not quoted");
      }
      const char quote = text_[at_++];
      const std::size_t end = text_.find(quote, at_);
      if (end == std::string_view::npos) return fail("unterminated attribute " + name);
      std::string value;
      if (!unescape(text_.substr(at_, end - at_), value)) return false;
      if (!e.attributes.emplace(name, value).second) return fail("attribute " + name + " repeated");
      at_ = end + 1;
    }
  }

  /// Character data with the five predefined entities and numeric references.
  bool unescape(std::string_view raw, std::string& out) {
    static const std::map<std::string_view, char> kEntities = {
        {"amp", '&'}, {"lt", '<'}, {"gt", '>'}, {"quot", '"'}, {"apos", '\''}};
    for (std::size_t i = 0; i < raw.size(); ++i) {
      if (raw[i] == '<') return fail("a raw '<' in character data");
      if (raw[i] != '&') {
        out += raw[i];
        continue;
      }
      const std::size_t end = raw.find(';', i);
      if (end == std::string_view::npos) return fail("a bare '&'");
      const std::string_view entity = raw.substr(i + 1, end - i - 1);
      if (const auto known = kEntities.find(entity); known != kEntities.end()) {
        out += known->second;
      } else if (entity.size() > 1 && entity[0] == '#') {
        out += '?';  // a character reference: its value does not matter here
      } else {
        return fail("unknown entity &" + std::string(entity) + ";");
      }
      i = end;
    }
    return true;
  }

  std::string_view text_;
  std::size_t at_ = 0;
  XmlDocument doc_;
};

/// The SVG's elements; a malformed picture fails the calling test.
std::vector<Element> parse_svg(const std::string& svg) {
  XmlDocument doc = XmlReader(svg).read();
  EXPECT_EQ(doc.error, "") << "not well-formed XML";
  if (!doc.error.empty()) return {};
  EXPECT_EQ(doc.elements.front().name, "svg");
  EXPECT_EQ(doc.elements.front().attributes["xmlns"], "http://www.w3.org/2000/svg");
  return std::move(doc.elements);
}

bool has_class(const Element& e, std::string_view name) {
  const auto found = e.attributes.find("class");
  if (found == e.attributes.end()) return false;
  std::istringstream words(found->second);
  for (std::string word; words >> word;) {
    if (word == name) return true;
  }
  return false;
}

std::vector<const Element*> with_class(const std::vector<Element>& doc, std::string_view name) {
  std::vector<const Element*> found;
  for (const Element& e : doc) {
    if (has_class(e, name)) found.push_back(&e);
  }
  return found;
}

/// Whether element `index` lies inside element `ancestor`.
bool inside(const std::vector<Element>& doc, std::size_t index, const Element* ancestor) {
  for (std::ptrdiff_t p = doc[index].parent; p >= 0; p = doc[static_cast<std::size_t>(p)].parent) {
    if (&doc[static_cast<std::size_t>(p)] == ancestor) return true;
  }
  return false;
}

std::vector<const Element*> descendants(const std::vector<Element>& doc, const Element* ancestor,
                                        std::string_view name) {
  std::vector<const Element*> found;
  for (std::size_t i = 0; i < doc.size(); ++i) {
    if (doc[i].name == name && inside(doc, i, ancestor)) found.push_back(&doc[i]);
  }
  return found;
}

bool has_text(const std::vector<Element>& doc, std::string_view text) {
  for (const Element& e : doc) {
    if (e.name == "text" && e.text.find(text) != std::string::npos) return true;
  }
  return false;
}

double number(const Element& e, const std::string& attribute) {
  const auto found = e.attributes.find(attribute);
  EXPECT_NE(found, e.attributes.end()) << "<" << e.name << "> has no " << attribute;
  return found == e.attributes.end() ? kNan : std::stod(found->second);
}

std::vector<Eigen::Vector2d> points(const Element& e) {
  std::vector<Eigen::Vector2d> list;
  std::istringstream in(e.attributes.at("points"));
  double x = 0.0;
  double y = 0.0;
  char comma = 0;
  while (in >> x >> comma >> y) list.emplace_back(x, y);
  return list;
}

/// The pixel position of a local point, from where the survey polygon's
/// first corner (the frame's origin) is drawn.
class PixelFrame {
 public:
  explicit PixelFrame(const std::vector<Element>& doc) {
    const auto area = with_class(doc, "survey-area");
    EXPECT_EQ(area.size(), 1u);
    if (!area.empty()) origin_ = points(*area.front()).front();
  }
  [[nodiscard]] Eigen::Vector2d operator()(const Eigen::Vector2d& local) const {
    return origin_ + kPxPerMetre * Eigen::Vector2d(local.x(), -local.y());
  }

 private:
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
};

template <class Write>
std::string written(Write&& write) {
  std::ostringstream out;
  write(out);
  return out.str();
}

// ---- the XML reader itself ----

TEST(ReportXmlReader, RejectsWhatIsNotWellFormed) {
  EXPECT_EQ(XmlReader("<svg><g/></svg>").read().error, "");
  for (const char* bad : {"<svg><g></svg>", "<svg>", "<svg a=1/>", "<svg a=\"1\" a=\"2\"/>",
                          "<svg>&nbsp;</svg>", "<svg/><svg/>", "<svg>a < b</svg>", "text<svg/>"}) {
    EXPECT_NE(XmlReader(bad).read().error, "") << bad;
  }
}

// ---- tables ----

EvaluationCell cell(FlightMode mode, std::string site, std::size_t runs, double tp, double fp,
                    double fn) {
  EvaluationCell c;
  c.mode = mode;
  c.site = std::move(site);
  c.runs = runs;
  c.true_positive = tp;
  c.false_positive = fp;
  c.false_negative = fn;
  c.mean_time = c.sd_time = c.se_time = c.silent_over_victim = kNan;
  return c;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::size_t line_index(const std::vector<std::string>& lines, const std::string& line,
                       std::size_t from = 0) {
  for (std::size_t i = from; i < lines.size(); ++i) {
    if (lines[i] == line) return i;
  }
  ADD_FAILURE() << "no line \"" << line << "\"";
  return lines.size();
}

TEST(ReportTables, RowsInThePapersOrderBesideItsFigures) {
  // Given out of order, with a row the paper does not have.
  std::vector<EvaluationCell> cells = {
      cell(FlightMode::hybrid, "L2", 7, 0.714, 0.286, 0.286),
      cell(FlightMode::hybrid, "random", 4, 0.5, 0.25, 0.5),
      cell(FlightMode::offboard, "L1", 10, 0.6, 0.1, 0.4),
      cell(FlightMode::mission, "L2", 5, 0.6, 0.0, 0.4),
      cell(FlightMode::hybrid, "L1", 5, 0.8, 0.0, 0.2),
      cell(FlightMode::mission, "L1", 5, 1.0, 0.2, 0.0),
      cell(FlightMode::offboard, "L2", 5, 0.8, 0.0, 0.2),
  };
  cells[1].mean_inspections = 1.25;
  cells[1].max_planning_ms = 12.0;
  cells[1].crashes = 1;
  cells[1].silent_over_victim = 0.0625;
  cells[2].located = 6;
  cells[2].mean_time = 150.123;
  cells[2].sd_time = 20.5;
  cells[2].se_time = 8.369;
  cells[2].max_planning_ms = 123.456;
  cells[5].located = 5;
  cells[5].mean_time = 166.0;
  cells[5].sd_time = 1.0;
  cells[5].se_time = 0.447;

  const std::string text = abt::sar::format_tables(cells);
  const std::vector<std::string> lines = lines_of(text);
  const std::size_t accuracy = line_index(
      lines,
      "| mode (site) | runs | TP % | FP % | FN % | crashes | paper runs | paper TP % | paper FP % "
      "| paper FN % | inspections / run | silent over victim % |");
  const std::size_t timing = line_index(
      lines,
      "| mode (site) | located | mean (s) | SD | SE | paper mean | paper SD | paper SE | max "
      "planning (ms) |",
      accuracy);
  EXPECT_EQ(lines.at(accuracy + 1),
            "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | "
            "---: | ---: | ---: |");

  // Both tables: the paper's row order, then the others.
  const std::vector<std::string> order = {"mission (L1)",   "offboard (L1)", "hybrid (L1)",
                                          "mission (L2)",   "offboard (L2)", "hybrid (L2)",
                                          "hybrid (random)"};
  for (const std::size_t header : {accuracy, timing}) {
    for (std::size_t i = 0; i < order.size(); ++i) {
      EXPECT_EQ(lines.at(header + 2 + i).rfind("| " + order[i] + " |", 0), 0u)
          << lines.at(header + 2 + i);
    }
  }
  EXPECT_EQ(lines.at(accuracy + 2 + 1),
            "| offboard (L1) | 10 | 60.0 | 10.0 | 40.0 | 0 | 7 | 57.1 | 0.0 | 42.9 | 0.00 | - |");
  EXPECT_EQ(lines.at(accuracy + 2 + 5),
            "| hybrid (L2) | 7 | 71.4 | 28.6 | 28.6 | 0 | 7 | 71.4 | 28.6 | 28.6 | 0.00 | - |");
  EXPECT_EQ(lines.at(accuracy + 2 + 6),
            "| hybrid (random) | 4 | 50.0 | 25.0 | 50.0 | 1 | - | - | - | - | 1.25 | 6.2 |");
  EXPECT_EQ(lines.at(timing + 2 + 0),
            "| mission (L1) | 5/5 | 166.00 | 1.00 | 0.45 | 169.67 | - | - | 0.00 |");
  EXPECT_EQ(lines.at(timing + 2 + 1),
            "| offboard (L1) | 6/10 | 150.12 | 20.50 | 8.37 | 146.24 | 128.70 | 64.35 | 123.46 |");
  EXPECT_EQ(lines.at(timing + 2 + 6), "| hybrid (random) | 0/4 | - | - | - | - | - | - | 12.00 |");
  EXPECT_EQ(lines.size(), timing + 2 + order.size());  // no confidence measured: no third table
}

TEST(ReportTables, TheConfidenceOverTheVictimIsTabledByHeightOverAllCells) {
  std::vector<EvaluationCell> cells = {cell(FlightMode::offboard, "L1", 2, 1.0, 0.0, 0.0),
                                       cell(FlightMode::hybrid, "L2", 2, 1.0, 0.0, 0.0)};
  cells[0].confidence_by_height[16].add(0.2);
  cells[0].confidence_by_height[10].add(0.6);
  cells[1].confidence_by_height[16].add(0.4);
  const std::vector<std::string> lines = lines_of(abt::sar::format_tables(cells));
  const std::size_t header = line_index(lines, "| height (m) | steps | mean | SD |");
  EXPECT_EQ(lines.at(header + 2), "| 10 | 1 | 0.600 | - |");
  EXPECT_EQ(lines.at(header + 3), "| 16 | 2 | 0.300 | 0.141 |");  // sd of 0.2 and 0.4
  EXPECT_EQ(lines.size(), header + 4);
}

TEST(ReportTables, WithoutCellsTheHeadersRemain) {
  const std::vector<std::string> lines = lines_of(abt::sar::format_tables({}));
  std::size_t rows = 0;
  for (const std::string& line : lines) rows += line.rfind("|", 0) == 0 ? 1 : 0;
  EXPECT_EQ(rows, 4u);  // two headers and two rules
}

// ---- GeoJSON and CSV ----

/// Reports at L1, at the car, at L2 and in a run without a victim.
std::vector<RunRecord> reporting_runs() {
  std::vector<RunRecord> runs;
  runs.push_back(run(FlightMode::mission, "L1", 11, kL1,
                     {report(20.5, 8.4, 0.8, 12, 170.25), report(15.9, 19.3, 0.6, 3, 170.25)}));
  runs.push_back(run(FlightMode::offboard, "L2", 12, kL2, {report(9.2, 44.1, 0.87, 2, 98.5)}));
  runs.push_back(run(FlightMode::hybrid, "none", 13, std::nullopt, {report(10.0, 10.0)}));
  runs.push_back(run(FlightMode::hybrid, "L1", 14, kL1));
  return runs;
}

TEST(ReportGeoJson, PointsInLonLatRoundTripThroughTheFrame) {
  const SimScenario scenario = field_trial();
  const std::vector<RunRecord> runs = reporting_runs();
  const json doc = json::parse(
      written([&](std::ostream& out) { abt::sar::write_reports_geojson(out, scenario, runs); }));
  EXPECT_EQ(doc.at("type"), "FeatureCollection");
  const json& features = doc.at("features");
  ASSERT_EQ(features.size(), 4u);

  struct Expected {
    const RunRecord* run;
    const VictimReport* report;
    bool true_victim;
  };
  const std::vector<Expected> expected = {{&runs[0], &runs[0].reports[0], true},
                                          {&runs[0], &runs[0].reports[1], false},
                                          {&runs[1], &runs[1].reports[0], true},
                                          {&runs[2], &runs[2].reports[0], false}};
  for (std::size_t i = 0; i < expected.size(); ++i) {
    SCOPED_TRACE(i);
    const json& f = features[i];
    EXPECT_EQ(f.at("type"), "Feature");
    EXPECT_EQ(f.at("geometry").at("type"), "Point");
    const json& coordinates = f.at("geometry").at("coordinates");
    ASSERT_EQ(coordinates.size(), 2u);
    const double lon = coordinates[0].get<double>();
    const double lat = coordinates[1].get<double>();
    // SERF: longitude first.
    EXPECT_NEAR(lon, 152.873, 0.001);
    EXPECT_NEAR(lat, -27.389, 0.001);
    const Eigen::Vector3d back = scenario.frame.to_local(GeoPoint{lat, lon, 0.0});
    EXPECT_NEAR(back.x(), expected[i].report->position.x(), 1e-6);
    EXPECT_NEAR(back.y(), expected[i].report->position.y(), 1e-6);

    const json& p = f.at("properties");
    EXPECT_EQ(p.at("mode"), std::string(to_string(expected[i].run->mode)));
    EXPECT_EQ(p.at("site"), expected[i].run->site);
    EXPECT_EQ(p.at("seed"), expected[i].run->seed);
    EXPECT_DOUBLE_EQ(p.at("time_s").get<double>(), expected[i].report->time);
    EXPECT_DOUBLE_EQ(p.at("confidence").get<double>(), expected[i].report->confidence);
    EXPECT_EQ(p.at("frames"), expected[i].report->frames);
    EXPECT_EQ(p.at("true_victim"), expected[i].true_victim);
  }
}

TEST(ReportGeoJson, NoReportsIsAnEmptyCollection) {
  const json doc = json::parse(
      written([&](std::ostream& out) { abt::sar::write_reports_geojson(out, field_trial(), {}); }));
  EXPECT_EQ(doc.at("type"), "FeatureCollection");
  EXPECT_TRUE(doc.at("features").empty());
}

TEST(ReportGeoJson, ANonFiniteReportIsRefusedNamingTheRun) {
  const std::vector<RunRecord> runs = {run(FlightMode::hybrid, "L1", 42, kL1, {report(kNan, 3.0)})};
  std::ostringstream out;
  const std::string message =
      error_of([&] { abt::sar::write_reports_geojson(out, field_trial(), runs); });
  EXPECT_NE(message.find("write_reports_geojson"), std::string::npos) << message;
  EXPECT_NE(message.find("hybrid L1 seed 42"), std::string::npos) << message;
  EXPECT_NE(message.find("(nan, 3)"), std::string::npos) << message;
  EXPECT_NE(error_of([&] { abt::sar::write_reports_csv(out, field_trial(), runs); }), "");
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::istringstream in(line);
  for (std::string field; std::getline(in, field, ',');) fields.push_back(field);
  return fields;
}

bool seven_decimals(const std::string& text) {
  const std::size_t point = text.find('.');
  return point != std::string::npos && text.size() - point - 1 == 7;
}

TEST(ReportCsv, HeaderAndOneRowPerReport) {
  const SimScenario scenario = field_trial();
  const std::vector<RunRecord> runs = reporting_runs();
  const std::vector<std::string> lines = lines_of(
      written([&](std::ostream& out) { abt::sar::write_reports_csv(out, scenario, runs); }));
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_EQ(lines[0],
            "mode,site,seed,time_s,latitude,longitude,x_m,y_m,confidence,frames,true_victim");
  const std::vector<std::string> first = split(lines[1]);
  ASSERT_EQ(first.size(), 11u);
  EXPECT_EQ(first[0], "mission");
  EXPECT_EQ(first[1], "L1");
  EXPECT_EQ(first[2], "11");
  EXPECT_EQ(first[3], "170.25");
  EXPECT_EQ(first[6], "20.500");
  EXPECT_EQ(first[7], "8.400");
  EXPECT_EQ(first[8], "0.800");
  EXPECT_EQ(first[9], "12");
  EXPECT_EQ(first[10], "true");
  const GeoPoint geo = scenario.frame.to_geodetic({20.5, 8.4, 0.0});
  EXPECT_NEAR(std::stod(first[4]), geo.latitude_deg, 0.6e-7);
  EXPECT_TRUE(seven_decimals(first[4])) << first[4];
  EXPECT_TRUE(seven_decimals(first[5])) << first[5];
  EXPECT_NEAR(std::stod(first[5]), geo.longitude_deg, 0.6e-7);
  // 1e-7 degrees is about a centimetre: the local point comes back to that.
  const Eigen::Vector3d back =
      scenario.frame.to_local(GeoPoint{std::stod(first[4]), std::stod(first[5]), 0.0});
  EXPECT_NEAR(back.x(), 20.5, 0.01);
  EXPECT_NEAR(back.y(), 8.4, 0.01);

  EXPECT_EQ(split(lines[2])[10], "false");  // the car
  EXPECT_EQ(split(lines[3])[0], "offboard");
  EXPECT_EQ(split(lines[4])[1], "none");
  EXPECT_EQ(split(lines[4])[10], "false");  // nobody to find
}

TEST(ReportCsv, QuotesSiteNamesWithSeparators) {
  const std::vector<RunRecord> runs = {
      run(FlightMode::mission, "gate, \"north\"", 1, kL1, {report(20.0, 8.0, kNan)})};
  const std::vector<std::string> lines = lines_of(
      written([&](std::ostream& out) { abt::sar::write_reports_csv(out, field_trial(), runs); }));
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[1].rfind("mission,\"gate, \"\"north\"\"\",1,100.00,", 0), 0u) << lines[1];
  EXPECT_NE(lines[1].find(",20.000,8.000,,4,true"), std::string::npos) << lines[1];
}

// ---- the run log ----

TEST(ReportRunJson, HoldsTheOutcomeStepsAndPath) {
  const SimScenario scenario = field_trial();
  RunRecord r = run(FlightMode::hybrid, "L1", 7, kL1, {report(20.4, 8.3, 0.88, 3, 88.5)});
  r.mean_wind = 3.2;
  r.flight_time = 321.5;
  r.distance = 410.0;
  r.end_reason = "survey complete";
  r.true_positive = true;
  r.time_to_locate = 88.5;
  r.max_planning_ms = 42.0;
  r.frames = 3215;
  r.inspections.push_back({60.0, 88.5, {19.0, 9.0}, 7, true});
  r.detections.push_back({58.0, {19.0, 9.0}, 0.7, Source::victim});
  r.detections.push_back({120.0, {15.8, 19.0}, 0.6, Source::look_alike});
  StepRecord step;
  step.step = 15;
  step.time = 60.0;
  step.action = abt::sar::Move::left;
  step.observation.x = 19.1;
  step.observation.detected = true;
  step.observation.confidence = 0.7;
  step.frames = 40;
  step.planning_ms = 42.0;
  step.episodes = 2000;
  step.particles = 1000;
  step.update = "ok";
  r.steps.push_back(step);
  step.step = 16;
  step.action = abt::sar::Move::down;
  step.planning_ms = kNan;
  r.steps.push_back(step);
  r.path = path({0.0, 0.0}, {20.0, 8.0}, 3, 1.0, 2.0);

  const json log =
      json::parse(written([&](std::ostream& out) { abt::sar::write_run_json(out, scenario, r); }));
  EXPECT_EQ(log.at("mode"), "hybrid");
  EXPECT_EQ(log.at("site"), "L1");
  EXPECT_EQ(log.at("seed"), 7u);
  const GeoPoint victim = scenario.frame.to_geodetic({20.0, 8.0, 0.0});
  EXPECT_DOUBLE_EQ(log.at("victim").at("x").get<double>(), 20.0);
  EXPECT_DOUBLE_EQ(log.at("victim").at("lat").get<double>(), victim.latitude_deg);
  EXPECT_DOUBLE_EQ(log.at("victim").at("lon").get<double>(), victim.longitude_deg);
  EXPECT_DOUBLE_EQ(log.at("mean_wind").get<double>(), 3.2);
  EXPECT_DOUBLE_EQ(log.at("flight_time").get<double>(), 321.5);
  EXPECT_DOUBLE_EQ(log.at("distance").get<double>(), 410.0);
  EXPECT_EQ(log.at("end_reason"), "survey complete");
  EXPECT_EQ(log.at("crashed"), false);
  const json& outcome = log.at("outcome");
  EXPECT_EQ(outcome.at("true_positive"), true);
  EXPECT_EQ(outcome.at("false_positive"), false);
  EXPECT_EQ(outcome.at("false_negative"), false);
  EXPECT_DOUBLE_EQ(outcome.at("time_to_locate").get<double>(), 88.5);
  EXPECT_DOUBLE_EQ(log.at("max_planning_ms").get<double>(), 42.0);
  EXPECT_EQ(log.at("frames"), 3215u);

  ASSERT_EQ(log.at("reports").size(), 1u);
  EXPECT_DOUBLE_EQ(log.at("reports")[0].at("x").get<double>(), 20.4);
  EXPECT_EQ(log.at("reports")[0].at("true_victim"), true);
  ASSERT_EQ(log.at("inspections").size(), 1u);
  EXPECT_EQ(log.at("inspections")[0].at("steps"), 7u);
  EXPECT_EQ(log.at("inspections")[0].at("confirmed"), true);
  ASSERT_EQ(log.at("detections").size(), 2u);
  EXPECT_EQ(log.at("detections")[1].at("source"), "look_alike");

  const json& steps = log.at("steps");
  ASSERT_EQ(steps.size(), 2u);
  EXPECT_EQ(steps[0].at("step"), 15u);
  EXPECT_EQ(steps[0].at("action"), "left");
  EXPECT_EQ(steps[0].at("observation").at("detected"), true);
  EXPECT_DOUBLE_EQ(steps[0].at("observation").at("x").get<double>(), 19.1);
  EXPECT_DOUBLE_EQ(steps[0].at("observation").at("confidence").get<double>(), 0.7);
  EXPECT_EQ(steps[0].at("frames"), 40u);
  EXPECT_EQ(steps[0].at("episodes"), 2000u);
  EXPECT_EQ(steps[0].at("particles"), 1000u);
  EXPECT_EQ(steps[0].at("update"), "ok");
  EXPECT_EQ(steps[1].at("action"), "down");
  EXPECT_TRUE(steps[1].at("planning_ms").is_null());  // NaN

  const json& samples = log.at("path");
  ASSERT_EQ(samples.size(), 4u);
  EXPECT_DOUBLE_EQ(samples[1].at("t").get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(samples[3].at("x").get<double>(), 20.0);
  EXPECT_DOUBLE_EQ(samples[3].at("z").get<double>(), 16.0);
  EXPECT_EQ(samples[0].at("planning"), false);
  EXPECT_EQ(samples[1].at("planning"), true);
}

TEST(ReportRunJson, NoVictimAndNoTimeAreNull) {
  RunRecord r = run(FlightMode::offboard, "none", 3, std::nullopt, {report(kInf, 2.0)});
  r.end_reason = "t_max";
  r.false_positive = true;
  const json log = json::parse(
      written([&](std::ostream& out) { abt::sar::write_run_json(out, field_trial(), r); }));
  EXPECT_TRUE(log.at("victim").is_null());
  EXPECT_TRUE(log.at("outcome").at("time_to_locate").is_null());
  EXPECT_EQ(log.at("outcome").at("false_positive"), true);
  const json& logged = log.at("reports").at(0);
  EXPECT_TRUE(logged.at("x").is_null());
  EXPECT_TRUE(logged.at("lat").is_null());
  EXPECT_TRUE(logged.at("lon").is_null());
  EXPECT_EQ(logged.at("true_victim"), false);
}

TEST(ReportRunJson, JsonLinesHoldOneRunLogALine) {
  const SimScenario scenario = field_trial();
  RunRecord a = run(FlightMode::hybrid, "L1", 1, kL1, {report(20.4, 8.3, 0.88, 3, 88.5)});
  a.end_reason = "a \"quoted\"\nreason";
  const RunRecord b = run(FlightMode::mission, "L2", 2, kL2, {});
  const std::vector<RunRecord> runs = {a, b};
  const std::string text =
      written([&](std::ostream& out) { abt::sar::write_runs_jsonl(out, scenario, runs); });
  std::istringstream in(text);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  ASSERT_EQ(lines.size(), 2u) << text;
  EXPECT_EQ(text.back(), '\n');
  for (std::size_t i = 0; i < runs.size(); ++i) {
    // Each line is the run's own log, read back whole.
    const std::string alone =
        written([&](std::ostream& out) { abt::sar::write_run_json(out, scenario, runs[i]); });
    EXPECT_EQ(json::parse(lines[i]), json::parse(alone)) << lines[i];
  }
  EXPECT_EQ(json::parse(lines[0]).at("end_reason"), "a \"quoted\"\nreason");
  EXPECT_EQ(json::parse(lines[1]).at("site"), "L2");
  EXPECT_EQ(written([&](std::ostream& out) { abt::sar::write_runs_jsonl(out, scenario, {}); }), "");
}

// ---- pictures ----

TEST(ReportSvg, MapDrawsTheAreaObstaclesAndSitesToScale) {
  const SimScenario scenario = field_trial();
  const std::vector<Element> doc =
      parse_svg(written([&](std::ostream& out) { abt::sar::write_map_svg(out, scenario); }));
  ASSERT_FALSE(doc.empty());
  const PixelFrame px(doc);

  // The survey polygon, north up, 10 px per metre.
  const auto area = with_class(doc, "survey-area");
  ASSERT_EQ(area.size(), 1u);
  EXPECT_EQ(area.front()->name, "polygon");
  const std::vector<Eigen::Vector2d> corners = points(*area.front());
  ASSERT_EQ(corners.size(), scenario.area.size());
  for (std::size_t i = 0; i < corners.size(); ++i) {
    EXPECT_LT((corners[i] - px(scenario.area[i])).norm(), 0.01) << i;
  }
  EXPECT_GT(corners[0].y(), corners[2].y());  // north is up

  // The tree (cylinder at (12, 44), r 2.5) and the car (box x 15..16.8, y 17..21.5).
  const auto trees = with_class(doc, "cylinder");
  ASSERT_EQ(trees.size(), 1u);
  EXPECT_EQ(trees.front()->name, "circle");
  EXPECT_EQ(trees.front()->attributes.at("data-name"), "tree");
  EXPECT_NEAR(number(*trees.front(), "cx"), px({12.0, 44.0}).x(), 0.01);
  EXPECT_NEAR(number(*trees.front(), "cy"), px({12.0, 44.0}).y(), 0.01);
  EXPECT_NEAR(number(*trees.front(), "r"), 25.0, 0.01);
  const auto cars = with_class(doc, "box");
  ASSERT_EQ(cars.size(), 1u);
  EXPECT_EQ(cars.front()->name, "rect");
  EXPECT_NEAR(number(*cars.front(), "x"), px({15.0, 21.5}).x(), 0.01);
  EXPECT_NEAR(number(*cars.front(), "y"), px({15.0, 21.5}).y(), 0.01);
  EXPECT_NEAR(number(*cars.front(), "width"), 18.0, 0.01);
  EXPECT_NEAR(number(*cars.front(), "height"), 45.0, 0.01);
  EXPECT_TRUE(has_text(doc, "tree"));
  EXPECT_TRUE(has_text(doc, "car"));

  const auto look_alikes = with_class(doc, "look-alike");
  ASSERT_EQ(look_alikes.size(), 1u);
  EXPECT_NEAR(number(*look_alikes.front(), "r"), 24.0, 0.01);
  EXPECT_TRUE(look_alikes.front()->attributes.contains("stroke-dasharray"));

  const auto sites = with_class(doc, "victim-site");
  ASSERT_EQ(sites.size(), 2u);
  EXPECT_EQ(sites[0]->attributes.at("data-name"), "L1");
  EXPECT_EQ(sites[1]->attributes.at("data-name"), "L2");
  EXPECT_TRUE(has_text(doc, "L1"));
  EXPECT_TRUE(has_text(doc, "L2"));

  // A 10 m scale bar, a north arrow, a title and a legend.
  const auto bars = with_class(doc, "scale-bar");
  ASSERT_EQ(bars.size(), 1u);
  double bar = 0.0;
  for (const Element* r : descendants(doc, bars.front(), "rect")) bar += number(*r, "width");
  EXPECT_NEAR(bar, 10.0 * kPxPerMetre, 0.01);
  bool ten_metres = false;
  for (const Element* t : descendants(doc, bars.front(), "text")) ten_metres |= t->text == "10 m";
  EXPECT_TRUE(ten_metres);
  EXPECT_EQ(with_class(doc, "north-arrow").size(), 1u);
  EXPECT_EQ(with_class(doc, "legend").size(), 1u);
  EXPECT_TRUE(has_text(doc, "Survey area"));
  EXPECT_TRUE(has_text(doc, "survey area"));  // the legend's entry
  EXPECT_TRUE(has_text(doc, "victim site"));
  EXPECT_EQ(doc[1].name, "title");
}

TEST(ReportSvg, PathsDrawOneTrackPerRunInItsModesColour) {
  const SimScenario scenario = field_trial();
  std::vector<RunRecord> runs;
  runs.push_back(run(FlightMode::mission, "L1", 1, kL1, {report(20.3, 8.2), report(15.9, 19.3)}));
  runs.back().path = path({0.0, 0.0}, {24.0, 60.0}, 10);
  runs.back().detections = {{10.0, {20.1, 8.2}, 0.8, Source::victim},
                            {20.0, {16.0, 19.0}, 0.6, Source::look_alike},
                            {30.0, {5.0, 30.0}, 0.55, Source::spurious}};
  runs.push_back(run(FlightMode::hybrid, "L2", 2, kL2, {report(9.1, 45.2)}));
  runs.back().path = path({0.0, 0.0}, {20.0, 50.0}, 10, 3.0, 6.0);
  runs.push_back(run(FlightMode::offboard, "L2", 3, kL2));
  runs.back().path = path({0.0, 0.0}, {10.0, 40.0}, 5, 0.0, 5.0);
  runs.push_back(run(FlightMode::mission, "L2", 4, kL2));
  runs.back().path = path({1.0, 0.0}, {23.0, 60.0}, 10);

  const std::vector<Element> doc = parse_svg(
      written([&](std::ostream& out) { abt::sar::write_paths_svg(out, scenario, runs); }));
  ASSERT_FALSE(doc.empty());
  const PixelFrame px(doc);
  const auto tracks = with_class(doc, "run");
  ASSERT_EQ(tracks.size(), runs.size());
  std::vector<std::string> colours;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    EXPECT_EQ(tracks[i]->attributes.at("data-mode"), std::string(to_string(runs[i].mode)));
    EXPECT_EQ(tracks[i]->attributes.at("data-seed"), std::to_string(runs[i].seed));
    const auto lines = descendants(doc, tracks[i], "polyline");
    ASSERT_FALSE(lines.empty()) << i;
    for (const Element* line : lines) {
      EXPECT_EQ(line->attributes.at("stroke"), lines.front()->attributes.at("stroke"));
    }
    colours.push_back(lines.front()->attributes.at("stroke"));
  }
  EXPECT_NE(colours[0], colours[1]);
  EXPECT_NE(colours[0], colours[2]);
  EXPECT_NE(colours[1], colours[2]);
  EXPECT_EQ(colours[0], colours[3]);  // both mission

  // The hybrid run: survey, inspection by the planner (thicker), survey, joined.
  const auto hybrid = descendants(doc, tracks[1], "polyline");
  ASSERT_EQ(hybrid.size(), 3u);
  EXPECT_TRUE(has_class(*hybrid[0], "track-survey"));
  EXPECT_TRUE(has_class(*hybrid[1], "track-planner"));
  EXPECT_TRUE(has_class(*hybrid[2], "track-survey"));
  EXPECT_GT(number(*hybrid[1], "stroke-width"), number(*hybrid[0], "stroke-width"));
  EXPECT_LT((points(*hybrid[0]).back() - points(*hybrid[1]).front()).norm(), 1e-9);
  EXPECT_LT((points(*hybrid[1]).back() - points(*hybrid[2]).front()).norm(), 1e-9);
  EXPECT_LT((points(*hybrid[0]).front() - px({0.0, 0.0})).norm(), 0.01);
  EXPECT_LT((points(*hybrid[2]).back() - px({20.0, 50.0})).norm(), 0.01);
  const auto offboard = descendants(doc, tracks[2], "polyline");
  ASSERT_EQ(offboard.size(), 1u);
  EXPECT_TRUE(has_class(*offboard[0], "track-planner"));
  EXPECT_EQ(points(*offboard[0]).size(), 6u);

  const auto detections = with_class(doc, "detection");
  ASSERT_EQ(detections.size(), 3u);
  EXPECT_EQ(detections[0]->attributes.at("data-source"), "victim");
  EXPECT_EQ(detections[1]->attributes.at("data-source"), "look_alike");
  EXPECT_EQ(detections[2]->attributes.at("data-source"), "spurious");
  EXPECT_NE(detections[0]->attributes.at("fill"), detections[1]->attributes.at("fill"));
  EXPECT_NE(detections[1]->attributes.at("fill"), detections[2]->attributes.at("fill"));
  EXPECT_NEAR(number(*detections[0], "cx"), px({20.1, 8.2}).x(), 0.01);

  EXPECT_EQ(with_class(doc, "report").size(), 3u);
  EXPECT_EQ(with_class(doc, "true-report").size(), 2u);   // at L1 and at L2
  EXPECT_EQ(with_class(doc, "false-report").size(), 1u);  // the car
  for (const char* entry :
       {"mission mode", "offboard mode", "hybrid mode", "planner in control", "survey (autopilot)",
        "detection of a look-alike", "report elsewhere"}) {
    EXPECT_TRUE(has_text(doc, entry)) << entry;
  }
}

TEST(ReportSvg, PathsWithoutRunsShowTheMap) {
  const std::vector<Element> doc = parse_svg(
      written([&](std::ostream& out) { abt::sar::write_paths_svg(out, field_trial(), {}); }));
  EXPECT_EQ(with_class(doc, "survey-area").size(), 1u);
  EXPECT_TRUE(with_class(doc, "run").empty());
}

TEST(ReportSvg, ParticlesShowTheBeliefTheUavAndItsFootprint) {
  const SimScenario scenario = field_trial();
  RunRecord r = run(FlightMode::offboard, "L2", 5, kL2);
  r.path = path({0.0, 0.0}, {12.0, 30.0}, 40, 0.0, 40.0);
  ParticleSnapshot snapshot;
  snapshot.step = 7;
  snapshot.time = 28.0;
  snapshot.uav = {12.0, 30.0, 10.0};
  for (int i = 0; i < 30; ++i) snapshot.victims.emplace_back(5.0 + 0.5 * i, 40.0 + 0.2 * i);
  snapshot.absent = 10;

  const std::vector<Element> doc = parse_svg(written(
      [&](std::ostream& out) { abt::sar::write_particles_svg(out, scenario, r, snapshot); }));
  ASSERT_FALSE(doc.empty());
  const PixelFrame px(doc);
  const auto particles = with_class(doc, "particle");
  ASSERT_EQ(particles.size(), 30u);
  EXPECT_NEAR(number(*particles[3], "cx"), px(snapshot.victims[3]).x(), 0.01);
  EXPECT_NEAR(number(*particles[3], "cy"), px(snapshot.victims[3]).y(), 0.01);
  EXPECT_LT(number(*particles[3], "opacity"), 1.0);

  const auto footprints = with_class(doc, "footprint");
  ASSERT_EQ(footprints.size(), 1u);
  const abt::sar::Footprint expected =
      abt::sar::project_footprint(scenario.camera, snapshot.uav, scenario.settings.yaw);
  const std::vector<Eigen::Vector2d> drawn = points(*footprints.front());
  ASSERT_EQ(drawn.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_LT((drawn[i] - px(expected.corners[i])).norm(), 0.01) << i;
  }
  const auto uav = with_class(doc, "uav");
  ASSERT_EQ(uav.size(), 1u);
  EXPECT_NEAR(number(*uav.front(), "cx"), px({12.0, 30.0}).x(), 0.01);
  EXPECT_EQ(with_class(doc, "true-victim").size(), 1u);

  // The path up to the snapshot only: t = 0..28 of 0..40.
  const auto track = with_class(doc, "track-planner");
  ASSERT_EQ(track.size(), 1u);
  EXPECT_EQ(points(*track.front()).size(), 29u);

  EXPECT_TRUE(has_text(doc, "step 7"));
  EXPECT_TRUE(has_text(doc, "t = 28.0 s"));
  EXPECT_TRUE(has_text(doc, "(25.0 %)"));  // 10 of 40 particles absent
}

TEST(ReportSvg, ParticlesRefuseANonFiniteUav) {
  ParticleSnapshot snapshot;
  snapshot.uav = {kNan, 1.0, 10.0};
  std::ostringstream out;
  const std::string message = error_of([&] {
    abt::sar::write_particles_svg(out, field_trial(), run(FlightMode::offboard, "L1", 9, kL1),
                                  snapshot);
  });
  EXPECT_NE(message.find("UAV position (nan, 1, 10)"), std::string::npos) << message;
}

double count_of(const Element& e) { return number(e, "data-count"); }

TEST(ReportSvg, HeatmapCellsCountTheReports) {
  const SimScenario scenario = field_trial();
  std::vector<RunRecord> runs;
  runs.push_back(run(FlightMode::mission, "L1", 1, kL1, {report(20.2, 8.3), report(20.7, 8.9)}));
  runs.push_back(run(FlightMode::hybrid, "L1", 2, kL1, {report(20.4, 8.1), report(15.9, 19.3)}));
  runs.push_back(run(FlightMode::offboard, "L2", 3, kL2, {report(9.5, 45.5)}));
  runs.push_back(run(FlightMode::offboard, "L2", 4, kL2));

  const std::vector<Element> doc = parse_svg(
      written([&](std::ostream& out) { abt::sar::write_heatmap_svg(out, scenario, runs); }));
  ASSERT_FALSE(doc.empty());
  const PixelFrame px(doc);
  const auto cells = with_class(doc, "heat-cell");
  ASSERT_EQ(cells.size(), 3u);
  double total = 0.0;
  const Element* busiest = cells.front();
  for (const Element* c : cells) {
    total += count_of(*c);
    if (count_of(*c) > count_of(*busiest)) busiest = c;
    EXPECT_NEAR(number(*c, "width"), kPxPerMetre, 0.01);
    EXPECT_NEAR(number(*c, "height"), kPxPerMetre, 0.01);
  }
  EXPECT_EQ(total, 5.0);
  // Three reports in the metre square [20, 21] x [8, 9] by L1.
  EXPECT_EQ(count_of(*busiest), 3.0);
  EXPECT_NEAR(number(*busiest, "x"), px({20.0, 9.0}).x(), 0.01);
  EXPECT_NEAR(number(*busiest, "y"), px({20.0, 9.0}).y(), 0.01);
  for (const Element* c : cells) {
    if (c != busiest) {
      EXPECT_NE(c->attributes.at("fill"), busiest->attributes.at("fill"));
    }
  }

  // The match radius about each run's victim, dashed, and the sites.
  const auto radii = with_class(doc, "match-radius");
  ASSERT_EQ(radii.size(), 2u);
  for (const Element* c : radii) {
    EXPECT_NEAR(number(*c, "r"), 3.0 * kPxPerMetre, 0.01);
    EXPECT_TRUE(c->attributes.contains("stroke-dasharray"));
  }
  EXPECT_NEAR(number(*radii[0], "cx"), px(kL1).x(), 0.01);
  EXPECT_NEAR(number(*radii[1], "cy"), px(kL2).y(), 0.01);
  EXPECT_EQ(with_class(doc, "victim-site").size(), 2u);
  EXPECT_TRUE(has_text(doc, "3 reports (max)"));
  EXPECT_TRUE(has_text(doc, "5 reports from 4 runs"));

  // Coarser cells: fewer of them, the same reports.
  const std::vector<Element> coarse = parse_svg(
      written([&](std::ostream& out) { abt::sar::write_heatmap_svg(out, scenario, runs, 25.0); }));
  double coarse_total = 0.0;
  for (const Element* c : with_class(coarse, "heat-cell")) {
    coarse_total += count_of(*c);
    EXPECT_NEAR(number(*c, "width"), 25.0 * kPxPerMetre, 0.01);
  }
  EXPECT_EQ(coarse_total, 5.0);
  EXPECT_EQ(with_class(coarse, "heat-cell").size(), 2u);  // [0, 25) x [0, 25) and x [25, 50)
}

TEST(ReportSvg, HeatmapRefusesABadCell) {
  std::ostringstream out;
  for (const double cell : {0.0, -1.0, kNan, kInf}) {
    const std::string message =
        error_of([&] { abt::sar::write_heatmap_svg(out, field_trial(), {}, cell); });
    EXPECT_NE(message.find("cell " + abt::detail::format_number(cell)), std::string::npos)
        << message;
  }
}

/// A cell of the summary as the evaluation fills it: `located` runs with a
/// time of mean `mean` and standard error `se`.
EvaluationCell timed(FlightMode mode, std::string site, std::size_t runs, double tp, double fp,
                     std::size_t located, double mean, double se) {
  EvaluationCell c = cell(mode, std::move(site), runs, tp, fp, 1.0 - tp);
  c.located = located;
  c.mean_time = mean;
  c.se_time = se;
  return c;
}

/// The summary's element of class `name` for one mode at one site, or null.
const Element* summary_element(const std::vector<Element>& doc, std::string_view name,
                               FlightMode mode, std::string_view site) {
  const Element* found = nullptr;
  for (const Element* e : with_class(doc, name)) {
    if (e->attributes.at("data-mode") == to_string(mode) && e->attributes.at("data-site") == site) {
      EXPECT_EQ(found, nullptr) << "two " << name << " for " << to_string(mode) << " " << site;
      found = e;
    }
  }
  return found;
}

/// An axis of the summary: the pixel row of each tick's value.
std::map<double, double> axis_ticks(const std::vector<Element>& doc, std::string_view axis) {
  std::map<double, double> ticks;
  const auto groups = with_class(doc, axis);
  EXPECT_EQ(groups.size(), 1u) << axis;
  if (groups.empty()) return ticks;
  for (const Element* line : descendants(doc, groups.front(), "line")) {
    if (!has_class(*line, "tick")) continue;
    EXPECT_EQ(number(*line, "y1"), number(*line, "y2"));  // across the chart
    ticks[number(*line, "data-value")] = number(*line, "y1");
  }
  return ticks;
}

/// The pixels a unit of the axis spans, from its 0 tick to its last.
double pixels_per_unit(const std::map<double, double>& ticks) {
  EXPECT_TRUE(ticks.contains(0.0));
  if (ticks.size() < 2 || !ticks.contains(0.0)) return kNan;
  return (ticks.at(0.0) - ticks.rbegin()->second) / ticks.rbegin()->first;
}

TEST(ReportSvg, SummaryLabelsAShareOfNoWholePercentWithItsTenth) {
  // One false positive in 200 runs is 0.5 %: labelled so, not rounded to 0.
  const std::vector<EvaluationCell> cells = {
      timed(FlightMode::offboard, "random", 200, 1.0, 0.0, 200, 119.2, 5.0),
      timed(FlightMode::hybrid, "random", 200, 0.99, 0.005, 198, 100.2, 3.5),
  };
  const std::vector<Element> doc = parse_svg(written(
      [&](std::ostream& out) { abt::sar::write_summary_svg(out, field_trial(), cells); }));
  std::multiset<std::string> labels;
  for (const Element& e : doc) {
    if (e.name == "text") labels.insert(e.text);
  }
  EXPECT_EQ(labels.count("100"), 1u);  // offboard TP
  EXPECT_EQ(labels.count("99"), 1u);   // hybrid TP
  EXPECT_EQ(labels.count("0.5"), 1u);  // hybrid FP
  EXPECT_EQ(labels.count("0"), 1u);    // offboard FP
}

TEST(ReportSvg, SummaryBarsAreToScaleOnTheirAxes) {
  const SimScenario scenario = field_trial();
  const std::vector<EvaluationCell> cells = {
      timed(FlightMode::mission, "L1", 5, 1.0, 0.2, 5, 166.0, 0.45),
      timed(FlightMode::mission, "L2", 5, 0.6, 0.0, 3, 170.0, 1.5),
      timed(FlightMode::hybrid, "L1", 5, 0.8, 0.0, 4, 150.0, 20.0),
      timed(FlightMode::hybrid, "L2", 5, 0.4, 0.6, 2, 310.0, 50.0),
  };
  const std::vector<Element> doc = parse_svg(
      written([&](std::ostream& out) { abt::sar::write_summary_svg(out, scenario, cells); }));
  ASSERT_FALSE(doc.empty());

  // The percent axis: 0 to 100 % in steps of 20, labelled with the unit.
  const std::map<double, double> percent = axis_ticks(doc, "percent-axis");
  ASSERT_EQ(percent.size(), 6u);
  EXPECT_EQ(percent.rbegin()->first, 100.0);
  EXPECT_TRUE(has_text(doc, "100 %"));
  const double per_percent = pixels_per_unit(percent);
  EXPECT_GT(per_percent, 0.0);
  // The time axis: from 0 s past the longest mean and its error bar, 310 + 2 x 50 s.
  const std::map<double, double> time = axis_ticks(doc, "time-axis");
  ASSERT_GE(time.size(), 3u);
  EXPECT_GE(time.rbegin()->first, 410.0);
  EXPECT_LT(time.rbegin()->first, 2.0 * 410.0);
  EXPECT_TRUE(has_text(doc, "0 s"));
  const double per_second = pixels_per_unit(time);
  EXPECT_GT(per_second, 0.0);
  for (const auto& [value, y] : time) EXPECT_NEAR(time.at(0.0) - y, value * per_second, 0.02);

  std::map<FlightMode, std::string> colours;
  for (const EvaluationCell& c : cells) {
    const std::string what = std::string(to_string(c.mode)) + " " + c.site;
    const Element* tp = summary_element(doc, "tp-bar", c.mode, c.site);
    const Element* fp = summary_element(doc, "fp-bar", c.mode, c.site);
    const Element* bar = summary_element(doc, "time-bar", c.mode, c.site);
    const Element* error = summary_element(doc, "time-error", c.mode, c.site);
    ASSERT_TRUE(tp && fp && bar && error) << what;
    // From the axis' 0 up, as high as the share or the mean time.
    EXPECT_NEAR(number(*tp, "height"), 100.0 * c.true_positive * per_percent, 0.02) << what;
    EXPECT_NEAR(number(*fp, "height"), 100.0 * c.false_positive * per_percent, 0.02) << what;
    EXPECT_NEAR(number(*tp, "y") + number(*tp, "height"), percent.at(0.0), 0.02) << what;
    EXPECT_NEAR(number(*fp, "y") + number(*fp, "height"), percent.at(0.0), 0.02) << what;
    EXPECT_NEAR(number(*bar, "height"), c.mean_time * per_second, 0.02) << what;
    EXPECT_NEAR(number(*bar, "y") + number(*bar, "height"), time.at(0.0), 0.02) << what;
    // The error bar spans the mean +-2 SE, within the axis.
    double high = kInf;
    double low = -kInf;
    for (const Element* line : descendants(doc, error, "line")) {
      high = std::min({high, number(*line, "y1"), number(*line, "y2")});
      low = std::max({low, number(*line, "y1"), number(*line, "y2")});
    }
    EXPECT_NEAR(time.at(0.0) - high, (c.mean_time + 2.0 * c.se_time) * per_second, 0.02) << what;
    EXPECT_NEAR(time.at(0.0) - low, (c.mean_time - 2.0 * c.se_time) * per_second, 0.02) << what;
    EXPECT_GE(high, time.rbegin()->second);
    // Each bar in its site's group, in its mode's colour.
    const Element* site = nullptr;
    for (const Element* g : with_class(doc, "site")) {
      if (g->attributes.at("data-site") == c.site) site = g;
    }
    ASSERT_NE(site, nullptr) << c.site;
    EXPECT_TRUE(inside(doc, static_cast<std::size_t>(tp - doc.data()), site)) << what;
    EXPECT_TRUE(inside(doc, static_cast<std::size_t>(bar - doc.data()), site)) << what;
    const auto [known, fresh] = colours.emplace(c.mode, tp->attributes.at("fill"));
    EXPECT_EQ(known->second, tp->attributes.at("fill")) << what;
    EXPECT_EQ(fp->attributes.at("fill"), tp->attributes.at("fill")) << what;
    EXPECT_EQ(bar->attributes.at("fill"), tp->attributes.at("fill")) << what;
    EXPECT_TRUE(has_text(doc, std::to_string(c.located) + "/5")) << what;
  }
  EXPECT_NE(colours.at(FlightMode::mission), colours.at(FlightMode::hybrid));
  // The FP bar is the pale one of the pair.
  EXPECT_LT(number(*summary_element(doc, "fp-bar", FlightMode::hybrid, "L2"), "fill-opacity"), 1.0);

  // The sites in the cells' order, named; the legend names the modes drawn.
  const auto sites = with_class(doc, "site");
  ASSERT_EQ(sites.size(), 2u);
  EXPECT_EQ(sites[0]->attributes.at("data-site"), "L1");
  EXPECT_EQ(sites[1]->attributes.at("data-site"), "L2");
  EXPECT_EQ(with_class(doc, "site-label").size(), 4u);  // under each chart
  const auto legend = with_class(doc, "legend");
  ASSERT_EQ(legend.size(), 1u);
  std::vector<std::string> entries;
  for (const Element* t : descendants(doc, legend.front(), "text")) entries.push_back(t->text);
  for (const char* entry : {"mission mode", "hybrid mode", "true positive (TP)",
                            "false positive (FP)", "mean time \u00b1 2 SE"}) {
    EXPECT_NE(std::find(entries.begin(), entries.end(), entry), entries.end()) << entry;
  }
  EXPECT_FALSE(has_text(doc, "offboard mode"));
  EXPECT_TRUE(has_text(doc, scenario.name));
  EXPECT_TRUE(has_text(doc, "5 runs per mode and site, 20 in all"));
  EXPECT_TRUE(with_class(doc, "no-time").empty());
}

TEST(ReportSvg, SummaryShowsNoTimeWhereNothingWasLocated) {
  const std::vector<EvaluationCell> cells = {
      timed(FlightMode::offboard, "random", 4, 0.5, 0.25, 2, 120.0, 10.0),
      timed(FlightMode::hybrid, "random", 4, 0.0, 0.5, 0, kNan, kNan),
      timed(FlightMode::mission, "random", 4, 0.25, 0.0, 1, 90.0, kNan),  // no SE
  };
  const std::vector<Element> doc = parse_svg(
      written([&](std::ostream& out) { abt::sar::write_summary_svg(out, field_trial(), cells); }));
  ASSERT_FALSE(doc.empty());
  EXPECT_EQ(summary_element(doc, "time-bar", FlightMode::hybrid, "random"), nullptr);
  EXPECT_EQ(summary_element(doc, "time-error", FlightMode::hybrid, "random"), nullptr);
  const Element* none = summary_element(doc, "no-time", FlightMode::hybrid, "random");
  ASSERT_NE(none, nullptr);
  EXPECT_EQ(none->name, "text");
  EXPECT_EQ(none->text, "none located");
  EXPECT_TRUE(has_text(doc, "0/4"));
  // Its shares still show: a TP bar of nothing, an FP bar of half the runs.
  ASSERT_NE(summary_element(doc, "tp-bar", FlightMode::hybrid, "random"), nullptr);
  EXPECT_EQ(number(*summary_element(doc, "tp-bar", FlightMode::hybrid, "random"), "height"), 0.0);
  // One located run: a bar without an error bar.
  EXPECT_NE(summary_element(doc, "time-bar", FlightMode::mission, "random"), nullptr);
  EXPECT_EQ(summary_element(doc, "time-error", FlightMode::mission, "random"), nullptr);
  EXPECT_GE(axis_ticks(doc, "time-axis").rbegin()->first, 140.0);

  // Nothing located anywhere, and a cell without runs: the axes, no bars.
  const std::vector<EvaluationCell> empty = {
      timed(FlightMode::hybrid, "L1", 3, 0.0, 0.0, 0, kNan, kNan),
      timed(FlightMode::mission, "L1", 0, kNan, kNan, 0, kNan, kNan)};
  const std::vector<Element> blank = parse_svg(
      written([&](std::ostream& out) { abt::sar::write_summary_svg(out, field_trial(), empty); }));
  EXPECT_TRUE(with_class(blank, "time-bar").empty());
  EXPECT_EQ(with_class(blank, "no-time").size(), 2u);
  EXPECT_EQ(with_class(blank, "tp-bar").size(), 1u);  // none for the cell without runs
  EXPECT_GT(axis_ticks(blank, "time-axis").size(), 1u);
  EXPECT_TRUE(has_text(blank, "0 to 3 runs per mode and site, 3 in all"));
  EXPECT_EQ(parse_svg(written([&](std::ostream& out) {
              abt::sar::write_summary_svg(out, field_trial(), {});
            })).front().name,
            "svg");
}

TEST(ReportSvg, SummaryKeepsSixSitesOfThreeModesApart) {
  const std::vector<std::string> sites = {"L1", "L2", "random", "open", "tree", "beside the car"};
  std::vector<EvaluationCell> cells;
  for (const FlightMode mode : {FlightMode::mission, FlightMode::offboard, FlightMode::hybrid}) {
    for (std::size_t s = 0; s < sites.size(); ++s) {
      cells.push_back(timed(mode, sites[s], 100, 0.1 * static_cast<double>(s), 0.05, 60,
                            100.0 + 20.0 * static_cast<double>(s), 5.0));
    }
  }
  const std::vector<Element> doc = parse_svg(
      written([&](std::ostream& out) { abt::sar::write_summary_svg(out, field_trial(), cells); }));
  ASSERT_FALSE(doc.empty());
  const double width = number(doc.front(), "width");
  ASSERT_EQ(with_class(doc, "site").size(), sites.size());
  // Every bar inside the picture, and each site's bars right of the last site's.
  double last_right = 0.0;
  for (const std::string& site : sites) {
    double left = kInf;
    double right = -kInf;
    for (const FlightMode mode : {FlightMode::mission, FlightMode::offboard, FlightMode::hybrid}) {
      for (const char* name : {"tp-bar", "fp-bar", "time-bar"}) {
        const Element* bar = summary_element(doc, name, mode, site);
        ASSERT_NE(bar, nullptr) << name << " " << site;
        left = std::min(left, number(*bar, "x"));
        right = std::max(right, number(*bar, "x") + number(*bar, "width"));
      }
    }
    EXPECT_GT(left, last_right) << site;
    EXPECT_LE(right, width) << site;
    last_right = right;
  }
  // The legend right of the charts.
  const auto legend = with_class(doc, "legend");
  ASSERT_EQ(legend.size(), 1u);
  for (const Element* t : descendants(doc, legend.front(), "text")) {
    EXPECT_GT(number(*t, "x"), last_right) << t->text;
  }
}

TEST(ReportSvg, SummaryRefusesAShareOutsideZeroToOne) {
  std::ostringstream out;
  const std::vector<EvaluationCell> cells = {
      timed(FlightMode::hybrid, "L2", 5, 1.2, 0.0, 0, kNan, kNan)};
  const std::string message =
      error_of([&] { abt::sar::write_summary_svg(out, field_trial(), cells); });
  EXPECT_NE(message.find("hybrid (L2)"), std::string::npos) << message;
  EXPECT_NE(message.find("not in [0, 1]"), std::string::npos) << message;
  const std::vector<EvaluationCell> negative = {
      timed(FlightMode::mission, "L1", 5, 1.0, 0.0, 5, -3.0, 1.0)};
  EXPECT_NE(error_of([&] { abt::sar::write_summary_svg(out, field_trial(), negative); })
                .find("mean time of -3 s"),
            std::string::npos);
}

TEST(ReportSvg, NamesAreEscaped) {
  SimScenario scenario = field_trial();
  scenario.name = "Paddock <north> & \"south\"";
  scenario.world.sites.push_back({"<L&3>", {5.0, 5.0}});
  RunRecord r = run(FlightMode::hybrid, "<L&3>", 1, Eigen::Vector2d(5.0, 5.0), {report(5.0, 5.0)});
  r.path = path({0.0, 0.0}, {5.0, 5.0}, 4);
  const std::vector<RunRecord> runs = {r};
  ParticleSnapshot snapshot;
  snapshot.uav = {5.0, 5.0, 12.0};
  const std::vector<EvaluationCell> cells = {
      abt::sar::summarise(FlightMode::hybrid, "<L&3>", runs)};
  const std::vector<std::string> pictures = {
      written([&](std::ostream& out) { abt::sar::write_map_svg(out, scenario); }),
      written([&](std::ostream& out) { abt::sar::write_paths_svg(out, scenario, runs); }),
      written(
          [&](std::ostream& out) { abt::sar::write_particles_svg(out, scenario, r, snapshot); }),
      written([&](std::ostream& out) { abt::sar::write_heatmap_svg(out, scenario, runs); }),
      written([&](std::ostream& out) { abt::sar::write_summary_svg(out, scenario, cells); })};
  for (const std::string& svg : pictures) {
    const std::vector<Element> doc = parse_svg(svg);
    EXPECT_TRUE(has_text(doc, "<L&3>"));
    EXPECT_TRUE(has_text(doc, "Paddock <north> & \"south\""));
  }
}

}  // namespace
