// abt-sim-uav: the ROS integration test's UAV, autopilot and detector: the
// mission simulator (abt::sar::SimulatedVehicle) behind the topics that MAVROS
// and a detector node would offer abt-sar-node, and the test's referee.
//
// It owns ROS time: it publishes /clock (the test sets /use_sim_time true)
// and advances the simulation in steps of 1 / ~pose_rate s, ~speedup times
// faster than the wall clock. Each step it publishes the pose (MAVROS frame)
// and one geometry_msgs/PolygonStamped per detector frame, and hands the
// setpoints that arrived to the vehicle. Like PX4, the vehicle obeys
// setpoints only once it has seen a stream of them for 1 s (the switch to
// offboard), and it holds its position when the stream stops for
// COM_OF_LOSS_T (1 s).
//
// It ends on a victim report (once abt-sar-node says its run ended, or 5 s
// later), on a crash, at ~max_time of simulated time, or when the setpoint
// stream stops for 10 s. Exit status 0 only if a victim was reported within
// the scenario's match radius of ~expect (by default ~site, where the victim
// lies; another site makes the test fail on purpose), every setpoint was
// inside the survey polygon and the altitude limits, and no two setpoints
// were more than 0.5 s of ROS time apart.

#include <ros/ros.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "abt/sar/flight/onboard_config.hpp"
#include "abt/sar/sim/vehicle.hpp"
#include "ros_messages.hpp"
#include "ros_params.hpp"

using abt_ros::fixed;
using abt_ros::FrameLink;
using abt_ros::ParamError;
using abt_ros::Params;
using abt_ros::PointStamped;
using abt_ros::PolygonStamped;
using abt_ros::PoseStamped;
using namespace abt::sar;

namespace {

constexpr double kOffboardAfter = 1.0;   // s of setpoint stream before offboard engages
constexpr double kStreamBreak = 0.5;     // s: a longer gap restarts that count
constexpr double kOffboardLoss = 1.0;    // s without a setpoint: PX4's COM_OF_LOSS_T
constexpr double kMaxGap = 0.5;          // s: the test's limit (PX4 needs > 2 Hz)
constexpr double kReportGrace = 5.0;     // s after a report for the planner to end its run
constexpr double kStreamTimeout = 10.0;  // s of silence after the stream started: give up

/// printf to stdout, flushed at once so that the log interleaves with ROS's.
__attribute__((format(printf, 1, 2))) void say(const char* format, ...) {
  std::va_list args;
  va_start(args, format);
  std::vprintf(format, args);
  va_end(args);
  std::fflush(stdout);
}

/// s: the simulation step of the autopilot and the wind (the mission
/// simulator's default).
constexpr double kControlPeriod = 0.1;

struct Setup {
  OnboardConfig config;
  SimScenario world;  // the configuration's scenario with its world section
  FrameLink link;
  std::string site = "L1";  // where the victim lies
  Eigen::Vector2d victim = Eigen::Vector2d::Zero();
  std::string expect;  // where the report must be (default: site)
  Eigen::Vector2d expected = Eigen::Vector2d::Zero();
  std::uint64_t seed = 7;
  double speedup = 4.0;
  double max_time = 900.0;
  double pose_rate = 30.0;
  double connect_timeout = 60.0;  // s of wall time to wait for abt-sar-node
  std::string pose_topic = "/mavros/local_position/pose";
  std::string detections_topic = "/abt/detections";
  std::string setpoint_topic = "/mavros/setpoint_position/local";
};

Setup read_setup(const Params& params) {
  Setup s;
  s.config = abt_ros::read_config(params);
  s.world = with_world(s.config.scenario);
  const SimScenario& scenario = s.world;
  if (const auto site = params.text("site")) s.site = *site;
  s.expect = params.text("expect").value_or(s.site);
  try {
    s.victim = scenario.world.site(s.site).position;
  } catch (const std::exception& e) {
    Params::fail("site", e.what());
  }
  try {
    s.expected = scenario.world.site(s.expect).position;
  } catch (const std::exception& e) {
    Params::fail("expect", e.what());
  }
  if (const auto seed = params.integer("seed")) {
    if (*seed < 0) Params::fail("seed", "must be >= 0, got " + std::to_string(*seed));
    s.seed = static_cast<std::uint64_t>(*seed);
  }
  const auto positive = [&](const char* name, double& field) {
    if (const auto v = params.number(name)) {
      if (!(*v > 0.0)) Params::fail(name, "must be positive, got " + abt_ros::format_number(*v));
      field = *v;
    }
  };
  positive("speedup", s.speedup);
  positive("max_time", s.max_time);
  positive("pose_rate", s.pose_rate);
  positive("connect_timeout", s.connect_timeout);
  for (auto [name, topic] :
       {std::pair{"pose_topic", &s.pose_topic}, std::pair{"detections_topic", &s.detections_topic},
        std::pair{"setpoint_topic", &s.setpoint_topic}}) {
    if (const auto t = params.text(name)) *topic = *t;
  }
  s.link = abt_ros::read_frame_link(params, scenario);
  return s;
}

/// Whether `p` is inside the polygon (even-odd rule; points on an edge may
/// fall either way).
bool inside_polygon(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p) {
  bool in = false;
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      in = !in;
    }
  }
  return in;
}

/// The planning time of a status line "step 12: forward, 41.2 ms, ...".
std::optional<double> step_ms(const std::string& line) {
  if (!line.starts_with("step ")) return std::nullopt;
  const std::size_t action = line.find(": ");
  const std::size_t time = action == std::string::npos ? action : line.find(", ", action);
  if (time == std::string::npos) return std::nullopt;
  const char* begin = line.c_str() + time + 2;
  char* end = nullptr;
  const double ms = std::strtod(begin, &end);
  if (end == begin || std::string_view(end).substr(0, 3) != " ms") return std::nullopt;
  return ms;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// What the referee saw.
struct Tally {
  // setpoints
  std::size_t setpoints = 0;
  std::size_t outside = 0;  // outside the polygon or the altitude limits, or not finite
  std::string first_outside;
  std::optional<double> first_setpoint;
  double last_setpoint = 0.0;
  double max_gap = 0.0;
  double max_gap_at = 0.0;
  // the offboard switch
  std::optional<double> stream_start;
  bool offboard = false;
  std::optional<double> offboard_at;
  std::size_t offboard_losses = 0;
  // the planner's messages
  std::vector<double> step_ms;
  std::size_t faults = 0;
  std::vector<std::string> fault_lines;
  std::optional<std::string> planner_end;
  std::optional<Eigen::Vector2d> victim;  // the first report, scenario frame
  std::optional<double> victim_at;
  std::size_t victims = 0;
};

class Referee {
 public:
  Referee(const Setup& setup, SimulatedVehicle& vehicle) : setup_(setup), vehicle_(vehicle) {}

  void on_setpoint(const PoseStamped& msg) {
    const double now = vehicle_.time();  // when the autopilot gets it
    const Eigen::Vector3d p = setup_.link.to_scenario(msg.pose.position);
    const Scenario& scenario = setup_.config.scenario;
    ++tally_.setpoints;
    const bool finite = p.allFinite();
    const bool in_area = finite && inside_polygon(scenario.area, p.head<2>());
    const bool in_height = finite && p.z() >= scenario.settings.z_min - 1e-9 &&
                           p.z() <= scenario.settings.z_max + 1e-9;
    if (!in_area || !in_height) {
      if (tally_.outside == 0) {
        tally_.first_outside = "t = " + fixed(now, 2) + " s: (" + fixed(p.x(), 2) + ", " +
                               fixed(p.y(), 2) + ", " + fixed(p.z(), 2) + ")" +
                               (in_area ? "" : " outside the area") +
                               (in_height ? "" : " outside the altitude limits");
      }
      ++tally_.outside;
    }
    if (tally_.first_setpoint) {
      const double gap = now - tally_.last_setpoint;
      if (gap > tally_.max_gap) {
        tally_.max_gap = gap;
        tally_.max_gap_at = now;
      }
      if (gap > kStreamBreak) tally_.stream_start = now;
    } else {
      tally_.first_setpoint = now;
      tally_.stream_start = now;
      say("abt-sim-uav: first setpoint at t = %.2f s\n", now);
    }
    tally_.last_setpoint = now;
    if (!tally_.offboard && now - *tally_.stream_start >= kOffboardAfter) {
      tally_.offboard = true;
      if (!tally_.offboard_at) tally_.offboard_at = now;
      say("abt-sim-uav: offboard at t = %.2f s\n", now);
    }
    if (tally_.offboard && finite) vehicle_.send(p);
  }

  /// Called every step: PX4's offboard-loss failsafe (hold where it is).
  void check_stream() {
    if (!tally_.offboard) return;
    const double now = vehicle_.time();
    if (now - tally_.last_setpoint > kOffboardLoss) {
      tally_.offboard = false;
      ++tally_.offboard_losses;
      vehicle_.send(vehicle_.reported());
      say("abt-sim-uav: setpoint stream lost at t = %.2f s: holding\n", now);
    }
  }

  void on_victim(const PointStamped& msg) {
    const Eigen::Vector3d p = setup_.link.to_scenario(msg.point);
    ++tally_.victims;
    say("abt-sim-uav: victim reported at t = %.2f s: local (%.2f, %.2f), %.2f m from %s\n",
        vehicle_.time(), p.x(), p.y(), (p.head<2>() - setup_.expected).norm(),
        setup_.expect.c_str());
    if (!tally_.victim) {
      tally_.victim = p.head<2>();
      tally_.victim_at = vehicle_.time();
    }
  }

  void on_status(const abt_ros::String& msg) {
    const std::string text = abt_ros::to_std(msg.data);
    if (const std::optional<double> ms = step_ms(text)) {
      tally_.step_ms.push_back(*ms);
    } else if (text.starts_with("fault: ")) {
      ++tally_.faults;
      if (tally_.fault_lines.size() < 10) tally_.fault_lines.push_back(text);
    } else if (text.starts_with("end: ")) {
      tally_.planner_end = text.substr(5);
    }
  }

  [[nodiscard]] const Tally& tally() const { return tally_; }

 private:
  const Setup& setup_;
  SimulatedVehicle& vehicle_;
  Tally tally_;
};

PoseStamped pose_message(const Setup& setup, const PoseReading& reading) {
  PoseStamped msg;
  msg.header.stamp = ros::Time(reading.stamp);
  msg.header.frame_id = "map";
  msg.pose.position = setup.link.to_mavros(reading.position);
  msg.pose.orientation = abt_ros::heading_quaternion(setup.config.scenario.settings.yaw);
  return msg;
}

PolygonStamped frame_message(const Frame& frame) {
  PolygonStamped msg;
  msg.header.stamp = ros::Time(frame.time);
  msg.header.frame_id = "camera";
  for (const Detection& d : frame.detections) {
    abt_ros::Point32 p;
    p.x = static_cast<float>(d.pixel.x());
    p.y = static_cast<float>(d.pixel.y());
    p.z = static_cast<float>(d.score);
    msg.polygon.points.push_back(p);
  }
  return msg;
}

void publish_clock(const ros::Publisher& clock, double t) {
  abt_ros::Clock msg;
  msg.clock = ros::Time(t);
  clock.publish(msg);
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "abt_sim_uav");
  ros::NodeHandle nh;
  const Params params(ros::NodeHandle("~"));
  Setup setup;
  std::optional<SimulatedVehicle> vehicle;
  try {
    setup = read_setup(params);
    const FlightSettings& flight = setup.config.settings.flight;
    AutopilotSettings autopilot;
    autopilot.acceptance_radius = flight.acceptance_radius;
    vehicle.emplace(setup.world, flight.detector, autopilot, setup.victim, setup.seed,
                    kControlPeriod);
  } catch (const std::exception& e) {
    ROS_FATAL("%s", e.what());
    return 1;
  }
  const SimScenario& scenario = setup.world;
  const double dt = std::min(kControlPeriod, 1.0 / setup.pose_rate);

  // Latched: a node that starts later still gets the current time.
  const ros::Publisher clock = nh.advertise<abt_ros::Clock>("/clock", 10, /*latch=*/true);
  const ros::Publisher pose = nh.advertise<PoseStamped>(setup.pose_topic, 10);
  const ros::Publisher frames = nh.advertise<PolygonStamped>(setup.detections_topic, 100);
  Referee referee(setup, *vehicle);
  const ros::Subscriber setpoint_sub = nh.subscribe<PoseStamped>(
      setup.setpoint_topic, 100,
      [&](const boost::shared_ptr<const PoseStamped>& msg) { referee.on_setpoint(*msg); });
  const ros::Subscriber victim_sub = nh.subscribe<PointStamped>(
      "/abt/victim", 10,
      [&](const boost::shared_ptr<const PointStamped>& msg) { referee.on_victim(*msg); });
  const ros::Subscriber status_sub = nh.subscribe<abt_ros::String>(
      "/abt/status", 100,
      [&](const boost::shared_ptr<const abt_ros::String>& msg) { referee.on_status(*msg); });

  say("abt-sim-uav: %s, victim at %s (%.1f, %.1f), expected at %s; seed %llu (mean wind %.1f "
      "km/h), speed-up %.1f, max %.0f s\n",
      scenario.name.c_str(), setup.site.c_str(), setup.victim.x(), setup.victim.y(),
      setup.expect.c_str(), static_cast<unsigned long long>(setup.seed),
      vehicle->world().mean_wind_speed() * 3.6, setup.speedup, setup.max_time);

  // Time starts once abt-sar-node listens to the pose and the frames.
  publish_clock(clock, vehicle->time());
  const auto wall_start = std::chrono::steady_clock::now();
  while (ros::ok() && (pose.getNumSubscribers() == 0 || frames.getNumSubscribers() == 0)) {
    const double waited =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    if (waited > setup.connect_timeout) {
      say("abt-sim-uav: FAIL: abt-sar-node did not subscribe within %.0f s\n",
          setup.connect_timeout);
      return 1;
    }
    ros::WallDuration(0.05).sleep();
    ros::spinOnce();
  }
  say("abt-sim-uav: abt-sar-node connected; simulating\n");

  const auto wall_step = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(dt / setup.speedup));
  const auto run_start = std::chrono::steady_clock::now();
  auto next_wall = run_start;
  std::string end;
  while (ros::ok()) {
    vehicle->advance(dt);
    const double t = vehicle->time();
    publish_clock(clock, t);
    if (const auto reading = vehicle->latest_pose()) pose.publish(pose_message(setup, *reading));
    for (const Frame& frame : vehicle->take_frames()) frames.publish(frame_message(frame));
    ros::spinOnce();
    referee.check_stream();

    const Tally& tally = referee.tally();
    if (vehicle->crashed()) {
      end = "crashed";
    } else if (tally.victim && (tally.planner_end || t > *tally.victim_at + kReportGrace)) {
      end = "victim reported";
    } else if (tally.planner_end) {
      end = "abt-sar-node ended its run";
    } else if (t >= setup.max_time) {
      end = "max_time";
    } else if (tally.first_setpoint && t - tally.last_setpoint > kStreamTimeout) {
      end = "the setpoint stream stopped";
    }
    if (!end.empty()) break;

    // Wall-clock pacing; after a stall, carry on from now instead of racing.
    next_wall += wall_step;
    const auto now = std::chrono::steady_clock::now();
    if (next_wall < now - std::chrono::milliseconds(200)) next_wall = now;
    std::this_thread::sleep_until(next_wall);
  }
  if (end.empty()) end = "interrupted";
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - run_start).count();

  // ---- the verdict -------------------------------------------------------
  const Tally& tally = referee.tally();
  const double sim_time = vehicle->time();
  std::vector<std::string> failures;
  const double radius = scenario.world.match_radius;
  std::optional<double> miss;
  if (tally.victim) miss = (*tally.victim - setup.expected).norm();
  if (!tally.victim) {
    failures.push_back("no victim reported");
  } else if (*miss > radius) {
    failures.push_back("the victim was reported " + fixed(*miss, 1) + " m from " + setup.expect +
                       " (match radius " + fixed(radius, 1) + " m)");
  }
  if (vehicle->crashed()) failures.push_back("the UAV crashed");
  if (tally.setpoints == 0) failures.push_back("no setpoints");
  if (tally.outside > 0) {
    failures.push_back(std::to_string(tally.outside) +
                       " setpoints outside the limits, the first at " + tally.first_outside);
  }
  if (tally.max_gap > kMaxGap) {
    failures.push_back("setpoints " + fixed(tally.max_gap, 2) + " s apart at t = " +
                       fixed(tally.max_gap_at, 1) + " s (limit " + fixed(kMaxGap, 1) + " s)");
  }

  const double stream = tally.first_setpoint ? tally.last_setpoint - *tally.first_setpoint : 0.0;
  const double rate = stream > 0.0 ? static_cast<double>(tally.setpoints - 1) / stream : 0.0;
  double max_step = 0.0;
  for (const double ms : tally.step_ms) max_step = std::max(max_step, ms);

  say("abt-sim-uav: end: %s at t = %.1f s of ROS time, %.1f s of wall time (%.1fx)\n", end.c_str(),
      sim_time, wall, wall > 0.0 ? sim_time / wall : 0.0);
  say("  setpoints: %zu, mean rate %.2f Hz, largest gap %.3f s, %zu outside the limits; "
      "offboard from t = %s s, %zu stream losses\n",
      tally.setpoints, rate, tally.max_gap, tally.outside,
      tally.offboard_at ? fixed(*tally.offboard_at, 2).c_str() : "-", tally.offboard_losses);
  say("  planner: %zu steps, step time median %.1f ms, max %.1f ms; %zu faults\n",
      tally.step_ms.size(), median(tally.step_ms), max_step, tally.faults);
  for (const std::string& f : tally.fault_lines) say("    %s\n", f.c_str());
  if (tally.victim) {
    const GeoPoint g = scenario.frame.to_geodetic({tally.victim->x(), tally.victim->y(), 0.0});
    say("  victim: reported at t = %.1f s, local (%.2f, %.2f) m, lat %.7f, lon %.7f; %s at "
        "(%.2f, %.2f): %.2f m off (match radius %.1f m); %zu reports\n",
        *tally.victim_at, tally.victim->x(), tally.victim->y(), g.latitude_deg, g.longitude_deg,
        setup.expect.c_str(), setup.expected.x(), setup.expected.y(), *miss, radius, tally.victims);
  }
  say("  UAV: %.1f m flown, %zu frames, crashed: %s; abt-sar-node: %s\n",
      vehicle->autopilot().distance_flown(), vehicle->frames_taken(),
      vehicle->crashed() ? "yes" : "no",
      tally.planner_end ? tally.planner_end->c_str() : "(no end message)");
  if (failures.empty()) {
    say("abt-sim-uav: PASS\n");
    return 0;
  }
  for (const std::string& f : failures) say("abt-sim-uav: FAIL: %s\n", f.c_str());
  return 1;
}
