#pragma once
// What both ROS nodes of examples/ros share: reading typed parameters from
// the parameter server with errors that name the parameter, the onboard
// configuration (~config), and the link between MAVROS's local frame and the
// scenario's.
//
// Frames: both are ENU (x east, y north, z up). The scenario's frame is
// anchored at the survey's first corner, on the ground; MAVROS's local frame
// (/mavros/local_position/pose, /mavros/setpoint_position/local) is anchored
// at the EKF origin, normally where the autopilot was powered on or took off.
// `~origin` is that origin's position in the scenario frame. PX4 works in NED
// internally; MAVROS converts to and from ENU, so nothing here sees NED.

#include <ros/ros.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include <Eigen/Core>

#include "abt/sar/detail/format.hpp"
#include "abt/sar/flight/onboard_config.hpp"
#include "ros_messages.hpp"

namespace abt_ros {

/// A bad parameter or configuration file: the node logs it and exits 1.
class ParamError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

using abt::detail::format_number;

/// `v` with `decimals` digits after the point, for the nodes' logs.
inline std::string fixed(double v, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
  return buffer;
}

/// A parameter's value as the message shows it.
inline std::string describe(XmlRpc::XmlRpcValue v) {
  switch (v.getType()) {
    case XmlRpc::XmlRpcValue::TypeBoolean:
      return static_cast<bool>(v) ? "true" : "false";
    case XmlRpc::XmlRpcValue::TypeInt:
      return std::to_string(static_cast<int>(v));
    case XmlRpc::XmlRpcValue::TypeDouble:
      return format_number(static_cast<double>(v));
    case XmlRpc::XmlRpcValue::TypeString:
      return "\"" + static_cast<std::string>(v) + "\"";
    case XmlRpc::XmlRpcValue::TypeArray:
      return "a list of " + std::to_string(v.size());
    case XmlRpc::XmlRpcValue::TypeStruct:
      return "a dictionary";
    default:
      return "a value of another type";
  }
}

/// Reads the private parameters (~name) of one node.
class Params {
 public:
  explicit Params(ros::NodeHandle private_handle) : nh_(std::move(private_handle)) {}

  [[nodiscard]] std::optional<XmlRpc::XmlRpcValue> raw(const std::string& name) const {
    XmlRpc::XmlRpcValue v;
    if (!nh_.getParam(name, v)) return std::nullopt;
    return v;
  }

  [[nodiscard]] std::optional<std::string> text(const std::string& name) const {
    auto v = raw(name);
    if (!v) return std::nullopt;
    if (v->getType() != XmlRpc::XmlRpcValue::TypeString) fail(name, "expected a string", *v);
    return static_cast<std::string>(*v);
  }

  [[nodiscard]] std::optional<double> number(const std::string& name) const {
    auto v = raw(name);
    if (!v) return std::nullopt;
    const double d = as_number(*v);
    if (!std::isfinite(d)) fail(name, "expected a number", *v);
    return d;
  }

  [[nodiscard]] std::optional<std::int64_t> integer(const std::string& name) const {
    auto v = raw(name);
    if (!v) return std::nullopt;
    if (v->getType() == XmlRpc::XmlRpcValue::TypeInt) return static_cast<int>(*v);
    // Integers beyond 32 bits (XML-RPC's limit) may be given as strings.
    if (v->getType() == XmlRpc::XmlRpcValue::TypeString) {
      const std::string s = static_cast<std::string>(*v);
      std::size_t used = 0;
      try {
        const long long parsed = std::stoll(s, &used);
        if (used == s.size()) return parsed;
      } catch (const std::exception&) {
      }
    }
    fail(name, "expected an integer", *v);
  }

  /// [x, y, z] in metres: a list (rosparam, a launch file's <rosparam>) or,
  /// since roscpp reads `_name:=value` arguments as scalars only, the text
  /// "[x, y, z]" or "x,y,z".
  [[nodiscard]] std::optional<Eigen::Vector3d> point(const std::string& name) const {
    auto v = raw(name);
    if (!v) return std::nullopt;
    if (v->getType() == XmlRpc::XmlRpcValue::TypeString) {
      if (auto p = parse_point(static_cast<std::string>(*v))) return p;
      fail(name, "expected [x, y, z] in metres", *v);
    }
    if (v->getType() != XmlRpc::XmlRpcValue::TypeArray || v->size() != 3) {
      fail(name, "expected [x, y, z] in metres", *v);
    }
    Eigen::Vector3d p;
    for (int i = 0; i < 3; ++i) {
      p[i] = as_number((*v)[i]);
      if (!std::isfinite(p[i])) fail(name, "expected [x, y, z] in metres", (*v)[i]);
    }
    return p;
  }

  /// "~name: what, got value".
  [[noreturn]] static void fail(const std::string& name, const std::string& what,
                                const XmlRpc::XmlRpcValue& got) {
    throw ParamError("~" + name + ": " + what + ", got " + describe(got));
  }
  [[noreturn]] static void fail(const std::string& name, const std::string& what) {
    throw ParamError("~" + name + ": " + what);
  }

 private:
  /// "[x, y, z]" or "x, y, z": three finite numbers.
  static std::optional<Eigen::Vector3d> parse_point(std::string text) {
    for (char& c : text) {
      if (c == '[' || c == ']' || c == ',') c = ' ';
    }
    std::istringstream in(text);
    Eigen::Vector3d p;
    if (!(in >> p.x() >> p.y() >> p.z()) || !p.allFinite()) return std::nullopt;
    std::string rest;
    if (in >> rest) return std::nullopt;
    return p;
  }

  /// NaN for a value that is not a number.
  static double as_number(XmlRpc::XmlRpcValue v) {
    if (v.getType() == XmlRpc::XmlRpcValue::TypeInt) return static_cast<int>(v);
    if (v.getType() == XmlRpc::XmlRpcValue::TypeDouble) return static_cast<double>(v);
    return std::nan("");
  }

  ros::NodeHandle nh_;
};

/// ~config (an onboard YAML file), or the built-in scenario with the
/// default settings.
inline abt::sar::OnboardConfig read_config(const Params& params) {
  const std::optional<std::string> path = params.text("config");
  if (!path || path->empty()) return abt::sar::default_onboard_config();
  try {
    return abt::sar::load_onboard_config(*path);
  } catch (const std::exception& e) {
    // The reader's message names the file, line, column and key.
    throw ParamError(std::string("~config: ") + e.what());
  }
}

/// MAVROS's local frame and the scenario's: both ENU, `origin` apart.
struct FrameLink {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  ///< MAVROS's origin in the scenario frame

  [[nodiscard]] Eigen::Vector3d to_scenario(const abt_ros::Point& p) const {
    return Eigen::Vector3d(p.x, p.y, p.z) + origin;
  }
  [[nodiscard]] abt_ros::Point to_mavros(const Eigen::Vector3d& p) const {
    abt_ros::Point out;
    out.x = p.x() - origin.x();
    out.y = p.y() - origin.y();
    out.z = p.z() - origin.z();
    return out;
  }
};

/// ~origin, by default the scenario's home (take-off point) on the ground.
inline FrameLink read_frame_link(const Params& params, const abt::sar::Scenario& scenario) {
  FrameLink link;
  if (const auto origin = params.point("origin")) {
    link.origin = *origin;
  } else {
    link.origin = scenario.frame.to_local(scenario.home);
    link.origin.z() = 0.0;
  }
  return link;
}

/// The UAV's fixed heading as an ENU orientation. The planner's yaw
/// (SearchSettings::yaw) is counter-clockwise from north (forward is north at
/// yaw 0); ROS's ENU yaw (REP 103) is counter-clockwise from east, so it is a
/// quarter turn more.
inline abt_ros::Quaternion heading_quaternion(double planner_yaw) {
  const double yaw = planner_yaw + std::numbers::pi / 2.0;
  abt_ros::Quaternion q;
  q.w = std::cos(yaw / 2.0);
  q.x = 0.0;
  q.y = 0.0;
  q.z = std::sin(yaw / 2.0);
  return q;
}

}  // namespace abt_ros
