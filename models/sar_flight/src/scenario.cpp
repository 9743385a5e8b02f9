#include "abt/sar/flight/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <utility>

#include "abt/errors.hpp"
#include "abt/sar/detail/format.hpp"
#include "abt/sar/flight/qgc_plan.hpp"
#include "abt/sar/polygon.hpp"
#include "yaml_field.hpp"

namespace abt::sar {

// Generated from models/sar_flight/scenarios/paper_field_trial.yaml by the build.
extern const char* const kDefaultScenarioYaml;

namespace {

using detail::Field;

const auto any = [](double) { return true; };
const auto positive = [](double v) { return v > 0.0; };
const auto non_negative = [](double v) { return v >= 0.0; };
const auto unit_open = [](double v) { return v >= 0.0 && v < 1.0; };

GeoPoint read_geo(const Field& f, bool with_altitude) {
  if (with_altitude) {
    f.only_keys({"lat", "lon", "alt"});
  } else {
    f.only_keys({"lat", "lon"});
  }
  GeoPoint p;
  const Field lat = f.at("lat");
  const Field lon = f.at("lon");
  p.latitude_deg = lat.as_number();
  p.longitude_deg = lon.as_number();
  if (p.latitude_deg < -90.0 || p.latitude_deg > 90.0) {
    lat.fail("latitude must be in [-90, 90], got " + detail::format_number(p.latitude_deg));
  }
  if (p.longitude_deg < -180.0 || p.longitude_deg > 180.0) {
    lon.fail("longitude must be in [-180, 180], got " + detail::format_number(p.longitude_deg));
  }
  if (with_altitude) {
    f.number_into("alt", p.altitude_m, non_negative, "must be >= 0 (above ground)");
  }
  return p;
}

void read_survey(const Field& f, const std::filesystem::path& base, Scenario& out) {
  f.only_keys({"corners", "plan", "altitude", "speed", "overlap"});
  const std::optional<Field> corners = f.get("corners");
  const std::optional<Field> plan = f.get("plan");
  if (corners && plan) plan->fail("give either survey.corners or survey.plan, not both");
  std::filesystem::path file;
  if (corners) {
    const std::size_t n = corners->size();
    if (n < 3) corners->fail("a survey polygon needs at least 3 corners, got " + std::to_string(n));
    for (std::size_t i = 0; i < n; ++i) out.corners.push_back(read_geo(corners->item(i), false));
  } else if (plan) {
    file = plan->as_string();
    if (file.is_relative()) file = base / file;
    try {
      out.corners = read_plan_polygon(file);
    } catch (const InvalidArgument& e) {
      plan->fail(e.what());
    }
  } else {
    f.fail("needs corners (a list of {lat, lon}) or plan (a QGroundControl .plan file)");
  }
  out.frame = LocalFrame(out.corners.front());
  for (const GeoPoint& corner : out.corners)
    out.area.push_back(out.frame.to_local(corner).head<2>());
  // The model refuses such an area too; here the message points at the
  // corner in the file, or names the plan the polygon came from. A fault at
  // one corner names a point, in the local frame rather than the file's
  // degrees.
  if (const std::optional<PolygonFault> fault = simple_polygon_fault(out.area)) {
    const bool one = fault->corner != PolygonFault::kNoCorner;
    const std::string what =
        fault->what + (one ? "; points are metres east and north of corner 0" : "");
    if (!corners) plan->fail(file.string() + ": the survey polygon: " + what);
    (one ? corners->item(fault->corner) : *corners).fail(what);
  }
  f.number_into("altitude", out.survey.altitude, positive, "must be positive");
  f.number_into("speed", out.survey.speed, positive, "must be positive");
  f.number_into("overlap", out.survey.overlap, unit_open, "must be in [0, 1)");
}

Camera read_camera(const Field& f) {
  if (f.node().IsScalar()) {
    const std::string preset = f.as_string();
    if (preset == "rgb") return Camera::rgb();
    if (preset == "thermal") return Camera::thermal();
    f.fail("unknown camera preset '" + preset + "' (known: rgb, thermal)");
  }
  f.only_keys({"preset", "name", "sensor_width_mm", "sensor_height_mm", "focal_length_mm",
               "width_px", "height_px", "pitch_deg", "roll_deg", "yaw_deg"});
  Camera camera;
  if (const std::optional<Field> preset = f.get("preset")) {
    camera = read_camera(*preset);
  } else {
    for (const char* key :
         {"sensor_width_mm", "sensor_height_mm", "focal_length_mm", "width_px", "height_px"}) {
      (void)f.at(key);  // a camera without a preset needs all of these
    }
  }
  if (const std::optional<Field> name = f.get("name")) camera.name = name->as_string();
  f.number_into("sensor_width_mm", camera.sensor_width_mm, positive, "must be positive");
  f.number_into("sensor_height_mm", camera.sensor_height_mm, positive, "must be positive");
  f.number_into("focal_length_mm", camera.focal_length_mm, positive, "must be positive");
  if (const std::optional<Field> w = f.get("width_px")) camera.width_px = w->as_int();
  if (const std::optional<Field> h = f.get("height_px")) camera.height_px = h->as_int();
  f.number_into("pitch_deg", camera.pitch_deg, any, "");
  f.number_into("roll_deg", camera.roll_deg, any, "");
  f.number_into("yaw_deg", camera.yaw_deg, any, "");
  camera.validate(f.where());
  return camera;
}

void read_planner(const Field& f, Scenario& out) {
  f.only_keys({"z_min", "z_max", "climb_step", "overlap", "threshold", "zeta_min",
               "confidence_reading", "discount", "time_step", "max_time", "heading_deg",
               "uav_radius", "clearance", "position_noise", "victim_position_noise", "confidence_noise",
               "position_bucket", "victim_bucket", "confidence_bucket", "footprint_cell"});
  SearchSettings& s = out.settings;
  f.number_into("z_min", s.z_min, non_negative, "must be >= 0");
  f.number_into("z_max", s.z_max, positive, "must be positive");
  if (s.z_min >= s.z_max) {
    const Field bad = f.get("z_min") ? f.at("z_min") : f.at("z_max");
    bad.fail("planner.z_min must be below planner.z_max, got z_min " +
             detail::format_number(s.z_min) + " and z_max " + detail::format_number(s.z_max));
  }
  f.number_into("climb_step", s.climb_step, positive, "must be positive");
  f.number_into("overlap", s.overlap, unit_open, "must be in [0, 1)");
  f.number_into(
      "threshold", s.threshold, [](double v) { return v > 0.0 && v <= 1.0; }, "must be in (0, 1]");
  f.number_into("zeta_min", s.zeta_min, unit_open, "must be in [0, 1)");
  if (const std::optional<Field> reading = f.get("confidence_reading")) {
    s.confidence_reading = parse_confidence_reading(reading->as_string(), reading->where());
  }
  f.number_into(
      "discount", s.discount, [](double v) { return v > 0.0 && v <= 1.0; }, "must be in (0, 1]");
  f.number_into("time_step", s.time_step, positive, "must be positive");
  f.number_into("max_time", s.max_time, positive, "must be positive");
  double heading = 0.0;
  f.number_into("heading_deg", heading, any, "");
  s.yaw = -heading * std::numbers::pi / 180.0;  // compass (clockwise) to counter-clockwise
  f.number_into("uav_radius", s.uav_radius, non_negative, "must be >= 0");
  f.number_into("clearance", s.clearance, non_negative, "must be >= 0");
  f.number_into("position_noise", s.position_noise, non_negative, "must be >= 0");
  f.number_into("victim_position_noise", s.victim_position_noise, non_negative, "must be >= 0");
  f.number_into("confidence_noise", s.confidence_noise, positive, "must be positive");
  f.number_into("position_bucket", s.position_bucket, positive, "must be positive");
  f.number_into("victim_bucket", s.victim_bucket, positive, "must be positive");
  f.number_into(
      "confidence_bucket", s.confidence_bucket, [](double v) { return v > 0.0 && v <= 1.0; },
      "must be in (0, 1]");
  f.number_into("footprint_cell", out.footprint_cell, positive, "must be positive");
}

void read_reward(const Field& f, RewardConstants& k) {
  f.only_keys({"crash", "out_of_region", "detection", "confirmation", "action", "overlap"});
  f.number_into("crash", k.crash, any, "");
  f.number_into("out_of_region", k.out_of_region, any, "");
  f.number_into("detection", k.detection, any, "");
  f.number_into("confirmation", k.confirmation, any, "");
  f.number_into("action", k.action, any, "");
  f.number_into("overlap", k.overlap, any, "");
}

/// An obstacle beyond the camera's reach of the area is refused at its entry.
void check_reach(const Field& f, const Scenario& out, const std::string& name,
                 const Eigen::Vector2d& low, const Eigen::Vector2d& high, double radius) {
  if (const std::optional<std::string> why = beyond_camera_reach(out, low, high, radius)) {
    f.fail("'" + name + "' " + *why);
  }
}

void read_obstacles(const Field& f, const std::filesystem::path& base, Scenario& out) {
  f.only_keys({"resolution", "octomap", "boxes", "cylinders"});
  f.number_into("resolution", out.scene.resolution, positive, "must be positive");
  if (const std::optional<Field> file = f.get("octomap")) {
    if (f.get("boxes") || f.get("cylinders")) {
      file->fail("give either an OctoMap file or shapes (boxes, cylinders), not both");
    }
    out.octomap_file = file->as_string();
    if (out.octomap_file.is_relative()) out.octomap_file = base / out.octomap_file;
  }
  if (const std::optional<Field> boxes = f.get("boxes")) {
    for (std::size_t i = 0; i < boxes->size(); ++i) {
      const Field b = boxes->item(i);
      b.only_keys({"name", "min", "max"});
      Box box;
      box.name = b.get("name") ? b.at("name").as_string() : "box " + std::to_string(i);
      box.min = b.at("min").as_vector<3>();
      box.max = b.at("max").as_vector<3>();
      if ((box.min.array() > box.max.array()).any()) {
        b.at("max").fail("every coordinate of max must be >= min");
      }
      check_reach(b, out, box.name, box.min.head<2>(), box.max.head<2>(), 0.0);
      out.scene.boxes.push_back(std::move(box));
    }
  }
  if (const std::optional<Field> cylinders = f.get("cylinders")) {
    for (std::size_t i = 0; i < cylinders->size(); ++i) {
      const Field c = cylinders->item(i);
      c.only_keys({"name", "centre", "radius", "base", "height"});
      Cylinder cylinder;
      cylinder.name = c.get("name") ? c.at("name").as_string() : "cylinder " + std::to_string(i);
      cylinder.centre = c.at("centre").as_vector<2>();
      cylinder.radius = c.at("radius").as_number();
      if (cylinder.radius <= 0.0) c.at("radius").fail("must be positive");
      c.number_into("base", cylinder.base, any, "");
      cylinder.height = c.at("height").as_number();
      if (cylinder.height <= 0.0) c.at("height").fail("must be positive");
      check_reach(c, out, cylinder.name, cylinder.centre, cylinder.centre, cylinder.radius);
      out.scene.cylinders.push_back(std::move(cylinder));
    }
  }
}

void read_prior(const Field& f, Scenario& out) {
  f.only_keys({"kind", "footprint_at", "absent_probability"});
  if (const std::optional<Field> kind = f.get("kind")) {
    const std::string text = kind->as_string();
    if (text == "area") {
      out.prior.kind = VictimPrior::Kind::area;
    } else if (text == "footprint") {
      out.prior.kind = VictimPrior::Kind::footprint;
    } else {
      kind->fail("unknown prior kind '" + text + "' (known: area, footprint)");
    }
  }
  if (const std::optional<Field> at = f.get("footprint_at")) {
    out.prior.footprint_at = at->as_vector<3>();
    if (out.prior.footprint_at.z() < 0.0) at->fail("altitude must be >= 0");
  } else if (out.prior.kind == VictimPrior::Kind::footprint) {
    f.fail("kind footprint needs footprint_at: [x, y, z]");
  }
  f.number_into("absent_probability", out.prior.absent_probability, unit_open, "must be in [0, 1)");
}

}  // namespace

Scenario parse_scenario(std::string_view yaml, std::string_view source,
                        const std::filesystem::path& base) {
  const std::string src(source);
  const YAML::Node root = detail::load_yaml(yaml, src);
  const Field doc(root, src, "");
  if (!root.IsMap()) {
    detail::raise<InvalidArgument>(src +
                                   ": a scenario must be a YAML mapping (see "
                                   "models/sar_flight/scenarios/paper_field_trial.yaml)");
  }
  doc.only_keys({"name", "survey", "home", "start", "camera", "planner", "reward", "obstacles",
                 "victim_prior", "world"});

  Scenario out;
  out.source = src;
  out.name = doc.get("name") ? doc.at("name").as_string() : src;
  try {
    read_survey(doc.at("survey"), base, out);
    if (const std::optional<Field> home = doc.get("home")) {
      out.home = read_geo(*home, true);
    } else {
      out.home = out.corners.front();
    }
    if (const std::optional<Field> planner = doc.get("planner")) read_planner(*planner, out);
    if (const std::optional<Field> reward = doc.get("reward")) {
      read_reward(*reward, out.settings.reward);
    }
    out.settings.validate(src + ": planner");
    out.start = {0.0, 0.0, out.settings.z_max};
    if (const std::optional<Field> start = doc.get("start")) {
      start->only_keys({"x", "y", "z"});
      start->number_into("x", out.start.x(), any, "");
      start->number_into("y", out.start.y(), any, "");
      start->number_into("z", out.start.z(), any, "");
      if (out.start.z() < out.settings.z_min || out.start.z() > out.settings.z_max) {
        start->fail("z must be within planner.z_min and planner.z_max (" +
                    detail::format_number(out.settings.z_min) + ", " +
                    detail::format_number(out.settings.z_max) + "), got " +
                    detail::format_number(out.start.z()));
      }
    }
    if (const std::optional<Field> camera = doc.get("camera")) out.camera = read_camera(*camera);
    if (const std::optional<Field> obstacles = doc.get("obstacles")) {
      read_obstacles(*obstacles, base, out);
    }
    if (const std::optional<Field> prior = doc.get("victim_prior")) read_prior(*prior, out);
    out.occupancy = out.octomap_file.empty() ? OccupancyMap::from_scene(out.scene)
                                             : OccupancyMap::load(out.octomap_file);
    // The model checks the rest (the start inside the polygon, the map);
    // build one now so that a bad scenario fails here, named by its file.
    (void)VictimSearchModel(make_problem(out));
  } catch (const YAML::Exception& e) {
    detail::raise<InvalidArgument>(src + ": " + e.what());
  } catch (const InvalidArgument& e) {
    const std::string what = e.what();
    if (what.rfind(src, 0) == 0) throw;
    detail::raise<InvalidArgument>(src + ": " + what);
  }
  return out;
}

Scenario load_scenario(const std::filesystem::path& path) {
  return parse_scenario(detail::read_text_file(path, "scenario file"), path.string(),
                        path.parent_path());
}

std::string_view default_scenario_yaml() { return kDefaultScenarioYaml; }

Scenario default_scenario() { return parse_scenario(kDefaultScenarioYaml, "<built-in>"); }

double camera_reach(const Scenario& scenario) {
  const FootprintExtent e = footprint_extent(scenario.camera, scenario.settings.z_max);
  return std::hypot(std::max(std::abs(e.left), std::abs(e.right)),
                    std::max(std::abs(e.back), std::abs(e.front)));
}

std::optional<std::string> beyond_camera_reach(const Scenario& scenario, const Eigen::Vector2d& low,
                                               const Eigen::Vector2d& high, double radius) {
  if (scenario.area.empty()) return std::nullopt;
  Eigen::Vector2d area_low = scenario.area.front();
  Eigen::Vector2d area_high = area_low;
  for (const Eigen::Vector2d& corner : scenario.area) {
    area_low = area_low.cwiseMin(corner);
    area_high = area_high.cwiseMax(corner);
  }
  const Eigen::Vector2d apart =
      (area_low - high).cwiseMax(low - area_high).cwiseMax(Eigen::Vector2d::Zero());
  const double gap = apart.norm() - radius;
  const double reach = camera_reach(scenario);
  if (!(gap > reach)) return std::nullopt;
  const auto metres = [](double v) { return detail::format_number(std::round(v * 10.0) / 10.0); };
  return "lies " + metres(gap) + " m outside the survey area's bounding box, beyond the " +
         metres(reach) + " m the camera sees past its edge at planner.z_max (" +
         detail::format_number(scenario.settings.z_max) + " m): is a coordinate wrong?";
}

SearchProblem make_problem(const Scenario& scenario) {
  SearchProblem problem;
  problem.area = scenario.area;
  problem.camera = scenario.camera;
  problem.settings = scenario.settings;
  problem.occupancy = scenario.occupancy;
  problem.seen = std::make_shared<const FootprintMap>(scenario.area, scenario.footprint_cell);
  problem.prior = scenario.prior;
  problem.start = scenario.start;
  return problem;
}

}  // namespace abt::sar
