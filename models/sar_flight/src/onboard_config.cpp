#include "abt/sar/flight/onboard_config.hpp"

#include <chrono>
#include <cmath>
#include <optional>
#include <string>

#include "abt/sar/detail/format.hpp"
#include "yaml_field.hpp"

namespace abt::sar {

namespace {

using detail::Field;

const auto positive = [](double v) { return v > 0.0; };
const auto non_negative = [](double v) { return v >= 0.0; };

std::size_t read_count(const Field& parent, std::string_view key, std::size_t current,
                       bool zero_allowed) {
  const std::optional<Field> f = parent.get(key);
  if (!f) return current;
  const int value = f->as_int();
  if (value < (zero_allowed ? 0 : 1)) {
    f->fail(std::string("must be ") + (zero_allowed ? ">= 0" : "at least 1") + ", got " +
            std::to_string(value));
  }
  return static_cast<std::size_t>(value);
}

std::chrono::milliseconds read_ms(const Field& parent, std::string_view key,
                                  std::chrono::milliseconds current, bool zero_allowed) {
  return std::chrono::milliseconds(
      read_count(parent, key, static_cast<std::size_t>(current.count()), zero_allowed));
}

void read_planner(const Field& f, PlannerBudget& b) {
  f.only_keys({"boot_episodes", "step_episodes", "boot_wall_ms", "step_wall_ms", "exploration",
               "particles", "max_depth", "paired_root", "default_margin"});
  b.boot_episodes = read_count(f, "boot_episodes", b.boot_episodes, true);
  b.step_episodes = read_count(f, "step_episodes", b.step_episodes, true);
  b.boot_wall = read_ms(f, "boot_wall_ms", b.boot_wall, true);
  b.step_wall = read_ms(f, "step_wall_ms", b.step_wall, true);
  f.number_into("exploration", b.exploration, non_negative, "must be >= 0");
  b.particles = read_count(f, "particles", b.particles, false);
  b.max_depth = read_count(f, "max_depth", b.max_depth, false);
  if (const std::optional<Field> paired = f.get("paired_root")) b.paired_root = paired->as_bool();
  f.number_into("default_margin", b.default_margin, non_negative, "must be >= 0");
  if (b.boot_episodes == 0 && b.boot_wall.count() == 0) {
    f.fail("the boot needs boot_episodes or boot_wall_ms above 0");
  }
  if (b.step_episodes == 0 && b.step_wall.count() == 0) {
    f.fail("a step needs step_episodes or step_wall_ms above 0");
  }
}

void read_hybrid(const Field& f, FlightSettings& m) {
  f.only_keys({"inspection_absent_probability", "discard_belief", "max_inspection_steps",
               "end_at_confirmation"});
  f.number_into(
      "inspection_absent_probability", m.inspection_absent_probability,
      [](double v) { return v >= 0.0 && v < 1.0; }, "must be in [0, 1)");
  f.number_into(
      "discard_belief", m.discard_belief, [](double v) { return v > 0.0 && v <= 1.0; },
      "must be in (0, 1]");
  m.max_inspection_steps = read_count(f, "max_inspection_steps", m.max_inspection_steps, false);
  if (const std::optional<Field> end = f.get("end_at_confirmation")) {
    m.end_at_confirmation = end->as_bool();
  }
}

void read_onboard(const Field& f, ControllerSettings& s) {
  f.only_keys({"step_deadline_ms", "boot_deadline_ms", "tick", "max_pose_age", "min_frame_share",
               "max_hold", "first_pose_timeout", "guard_margin", "acceptance_radius"});
  s.step_deadline = read_ms(f, "step_deadline_ms", s.step_deadline, false);
  s.boot_deadline = read_ms(f, "boot_deadline_ms", s.boot_deadline, false);
  f.number_into("tick", s.tick, positive, "must be positive");
  f.number_into("max_pose_age", s.max_pose_age, positive, "must be positive");
  f.number_into(
      "min_frame_share", s.min_frame_share, [](double v) { return v >= 0.0 && v <= 1.0; },
      "must be in [0, 1]");
  f.number_into("max_hold", s.max_hold, positive, "must be positive");
  f.number_into("first_pose_timeout", s.first_pose_timeout, positive, "must be positive");
  f.number_into("guard_margin", s.guard_margin, non_negative, "must be >= 0");
  f.number_into("acceptance_radius", s.flight.acceptance_radius, positive,
                "must be positive");
}

}  // namespace

OnboardConfig parse_onboard_config(std::string_view yaml, std::string_view source,
                                   const std::filesystem::path& base) {
  const std::string where(source);
  const Field root(detail::load_yaml(yaml, where), where, "");
  if (root.node().IsNull()) return default_onboard_config();
  OnboardConfig config;
  root.only_keys(
      {"scenario", "mode", "detector", "preset", "seed", "planner", "hybrid", "onboard"});
  if (const std::optional<Field> f = root.get("scenario")) {
    std::filesystem::path file = f->as_string();
    if (file.is_relative()) file = base / file;
    try {
      config.scenario = load_scenario(file);
    } catch (const InvalidArgument& e) {
      f->fail(e.what());
    }
  } else {
    config.scenario = default_scenario();
  }
  FlightSettings& mission = config.settings.flight;
  if (const std::optional<Field> f = root.get("mode")) {
    try {
      mission.mode = parse_flight_mode(f->as_string());
    } catch (const InvalidArgument& e) {
      f->fail(e.what());
    }
  }
  if (const std::optional<Field> f = root.get("detector")) {
    const std::string name = f->as_string();
    try {
      if (name == "rgb" || name == "thermal") {
        mission.detector = DetectorProfile::builtin(name);
      } else {
        std::filesystem::path file = name;
        if (file.is_relative()) file = base / file;
        mission.detector = load_detector_profile(file);
      }
    } catch (const InvalidArgument& e) {
      f->fail(e.what());
    }
    // The payload the detector runs on (the thermal detector, the thermal camera).
    if (const std::optional<Camera> camera = preset_camera(mission.detector)) {
      config.scenario.camera = *camera;
    }
  }
  if (const std::optional<Field> f = root.get("preset")) {
    try {
      config.preset = parse_planner_preset(f->as_string(), "");
    } catch (const InvalidArgument& e) {
      f->fail(e.what());
    }
  }
  config.scenario.settings =
      preset_settings(config.scenario, mission.detector, config.preset);
  mission.planner = preset_budget(mission.planner, config.preset);
  if (const std::optional<Field> f = root.get("seed")) {
    const double value = f->as_number();
    if (value < 0.0 || value != std::floor(value) || value > 9.007199254740992e15) {
      f->fail("must be a whole number >= 0, got " + f->as_string());
    }
    config.seed = static_cast<std::uint64_t>(value);
  }
  if (const std::optional<Field> f = root.get("planner")) read_planner(*f, mission.planner);
  if (const std::optional<Field> f = root.get("hybrid")) read_hybrid(*f, mission);
  if (const std::optional<Field> f = root.get("onboard")) read_onboard(*f, config.settings);
  if (config.settings.tick > config.scenario.settings.time_step) {
    root.at("onboard").at("tick").fail("must not exceed the planner's time step (" +
                                       detail::format_number(config.scenario.settings.time_step) +
                                       " s)");
  }
  config.settings.validate(where);
  return config;
}

OnboardConfig load_onboard_config(const std::filesystem::path& path) {
  const std::string text = detail::read_text_file(path, "onboard configuration");
  return parse_onboard_config(text, path.string(), path.parent_path());
}

OnboardConfig default_onboard_config() {
  OnboardConfig config;
  config.scenario = default_scenario();
  config.scenario.settings =
      preset_settings(config.scenario, config.settings.flight.detector, config.preset);
  return config;
}

}  // namespace abt::sar
