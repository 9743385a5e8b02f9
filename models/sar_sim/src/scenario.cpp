#include "abt/sar/sim/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <optional>
#include <string>
#include <utility>

#include "abt/errors.hpp"
#include "abt/sar/camera.hpp"
#include "abt/sar/detail/format.hpp"
#include "yaml_field.hpp"

namespace abt::sar {

namespace {

using detail::Field;

const auto positive = [](double v) { return v > 0.0; };
const auto non_negative = [](double v) { return v >= 0.0; };

/// The obstacle (named as the scenario names it) whose shape holds `p` at
/// the victim's height, allowing a voxel for the map's rounding; "an
/// obstacle of the occupancy map" when no shape does (an OctoMap file).
std::string obstacle_at(const Scenario& scenario, const Eigen::Vector2d& p) {
  const double slack = scenario.occupancy.resolution();
  const double z = kVictimBodyHeight;
  for (const Box& b : scenario.scene.boxes) {
    const bool over = (p.array() >= b.min.head<2>().array() - slack).all() &&
                      (p.array() <= b.max.head<2>().array() + slack).all();
    if (over && b.min.z() <= z + slack && b.max.z() >= z - slack) {
      return "the obstacle '" + b.name + "'";
    }
  }
  for (const Cylinder& c : scenario.scene.cylinders) {
    if ((p - c.centre).norm() <= c.radius + slack && c.base <= z + slack &&
        c.base + c.height >= z - slack) {
      return "the obstacle '" + c.name + "'";
    }
  }
  return "an obstacle of the occupancy map";
}

void read_world(const Field& f, const Scenario& scenario, WorldSettings& w) {
  f.only_keys({"sites", "look_alikes", "victim", "match_radius", "wind", "gnss"});
  if (const std::optional<Field> sites = f.get("sites")) {
    w.sites.clear();
    for (std::size_t i = 0; i < sites->size(); ++i) {
      const Field s = sites->item(i);
      s.only_keys({"name", "position"});
      const Field position = s.at("position");
      VictimSite site{s.at("name").as_string(), position.as_vector<2>()};
      for (const VictimSite& other : w.sites) {
        if (other.name == site.name)
          s.at("name").fail("the site '" + site.name + "' is listed twice");
      }
      if (const std::optional<std::string> fault = victim_site_fault(scenario, site.position)) {
        position.fail("the site '" + site.name + "' at " + detail::format_point(site.position) +
                      " " + *fault);
      }
      w.sites.push_back(std::move(site));
    }
  }
  if (const std::optional<Field> look_alikes = f.get("look_alikes")) {
    w.look_alikes.clear();
    for (std::size_t i = 0; i < look_alikes->size(); ++i) {
      const Field l = look_alikes->item(i);
      l.only_keys({"name", "centre", "radius"});
      LookAlike look_alike;
      look_alike.name =
          l.get("name") ? l.at("name").as_string() : "look-alike " + std::to_string(i);
      look_alike.centre = l.at("centre").as_vector<2>();
      l.number_into("radius", look_alike.radius, positive, "must be positive");
      if (const std::optional<std::string> why = beyond_camera_reach(
              scenario, look_alike.centre, look_alike.centre, look_alike.radius)) {
        l.fail("'" + look_alike.name + "' " + *why);
      }
      w.look_alikes.push_back(std::move(look_alike));
    }
  }
  if (const std::optional<Field> victim = f.get("victim")) {
    victim->only_keys({"length", "width"});
    victim->number_into("length", w.victim_length, positive, "must be positive");
    victim->number_into("width", w.victim_width, positive, "must be positive");
  }
  f.number_into("match_radius", w.match_radius, positive, "must be positive");
  if (const std::optional<Field> wind = f.get("wind")) {
    wind->only_keys(
        {"min_speed", "max_speed", "gust_fraction", "correlation_time", "push", "shake_deg"});
    wind->number_into("min_speed", w.wind.min_speed, non_negative, "must be >= 0");
    wind->number_into("max_speed", w.wind.max_speed, non_negative, "must be >= 0");
    if (w.wind.min_speed > w.wind.max_speed) {
      wind->at("max_speed")
          .fail("must be >= min_speed (" + detail::format_number(w.wind.min_speed) + ")");
    }
    wind->number_into("gust_fraction", w.wind.gust_fraction, non_negative, "must be >= 0");
    wind->number_into("correlation_time", w.wind.correlation_time, positive, "must be positive");
    wind->number_into("push", w.wind.push, non_negative, "must be >= 0");
    wind->number_into("shake_deg", w.wind.shake_deg, non_negative, "must be >= 0");
  }
  if (const std::optional<Field> gnss = f.get("gnss")) {
    gnss->only_keys({"horizontal_sd", "vertical_sd", "correlation_time"});
    gnss->number_into("horizontal_sd", w.gnss.horizontal_sd, non_negative, "must be >= 0");
    gnss->number_into("vertical_sd", w.gnss.vertical_sd, non_negative, "must be >= 0");
    gnss->number_into("correlation_time", w.gnss.correlation_time, positive, "must be positive");
  }
}

}  // namespace

SimScenario parse_sim_scenario(std::string_view yaml, std::string_view source,
                               const std::filesystem::path& base) {
  SimScenario out;
  static_cast<Scenario&>(out) = parse_scenario(yaml, source, base);
  const std::string src(source);
  try {
    const Field doc(detail::load_yaml(yaml, src), src, "");
    if (const std::optional<Field> world = doc.get("world")) read_world(*world, out, out.world);
  } catch (const YAML::Exception& e) {
    detail::raise<InvalidArgument>(src + ": " + e.what());
  }
  out.world.validate(src + ": world");
  return out;
}

std::optional<std::string> victim_site_fault(const Scenario& scenario,
                                             const Eigen::Vector2d& position) {
  if (!position.allFinite()) return "is not finite";
  if (!angle_sum_contains(scenario.area, position)) return "is outside the survey area";
  if (scenario.occupancy.collides({position.x(), position.y(), kVictimBodyHeight}, 0.0)) {
    return "is inside " + obstacle_at(scenario, position);
  }
  return std::nullopt;
}

SimScenario load_sim_scenario(const std::filesystem::path& path) {
  return parse_sim_scenario(detail::read_text_file(path, "scenario file"), path.string(),
                            path.parent_path());
}

SimScenario default_sim_scenario() {
  return parse_sim_scenario(default_scenario_yaml(), "<built-in>");
}

SimScenario with_world(const Scenario& scenario) {
  SimScenario out = scenario.source == "<built-in>" ? default_sim_scenario()
                                                    : load_sim_scenario(scenario.source);
  static_cast<Scenario&>(out) = scenario;
  return out;
}

}  // namespace abt::sar
