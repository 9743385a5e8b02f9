// abt-sar-node: the onboard runtime of abt::sar (FlightController) as a ROS 1
// node between MAVROS and a person detector.
//
//   in:  ~pose_topic        (/mavros/local_position/pose, geometry_msgs/PoseStamped, ENU)
//        ~detections_topic  (/abt/detections, geometry_msgs/PolygonStamped: one message per
//                            processed camera frame, stamped with the frame's time; each
//                            point one detection, x = u and y = v in pixels, z = score)
//   out: ~setpoint_topic    (/mavros/setpoint_position/local, geometry_msgs/PoseStamped, ENU,
//                            streamed at ~setpoint_rate Hz from the first pose on)
//        /abt/status        (std_msgs/String: a line per planner step and per fault)
//        /abt/victim        (geometry_msgs/PointStamped, MAVROS frame: a confirmed victim)
//
// The planner loop runs on the main thread; the ROS callbacks and the
// setpoint timer on one AsyncSpinner thread. When the run ends (a confirmed
// victim, the survey done, t_max, too long a fault, or SIGINT) the node prints
// a summary, stops streaming and exits: the autopilot's offboard-loss
// failsafe (PX4: COM_OBL_RC_ACT, COM_OBL_ACT before v1.14, after
// COM_OF_LOSS_T) then decides what the UAV does.
//
// Parameters (private): ~config (an onboard YAML file; default: the built-in
// scenario and settings), then overrides ~mode (mission | offboard | hybrid),
// ~step_deadline_ms, ~seed, ~setpoint_rate (Hz, default 10, above 2), ~origin
// (MAVROS's origin in the scenario frame, [x, y, z] m; default: the
// scenario's home on the ground) and the three topic names. A bad value or
// file is logged (ROS_FATAL, naming the parameter or file:line:col and key)
// and the node exits 1. Frames: ros_params.hpp; docs/INTEGRATION.md.

#include <ros/ros.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <exception>
#include <mutex>
#include <optional>
#include <stop_token>
#include <string>
#include <utility>
#include <vector>

#include "abt/sar/geodesy.hpp"
#include "abt/sar/flight/flight.hpp"
#include "abt/sar/flight/onboard_config.hpp"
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

// SIGINT and SIGTERM set this; a wall timer turns it into a stop request.
std::atomic<bool> g_interrupted{false};
static_assert(std::atomic<bool>::is_always_lock_free);

extern "C" void on_signal(int /*signal*/) { g_interrupted.store(true); }

/// Everything the parameters decide.
struct Setup {
  OnboardConfig config;
  FrameLink link;
  double setpoint_rate = 10.0;
  std::string pose_topic = "/mavros/local_position/pose";
  std::string detections_topic = "/abt/detections";
  std::string setpoint_topic = "/mavros/setpoint_position/local";
};

/// ~config first, then the single overrides; throws ParamError naming the
/// parameter (or the file, line and key).
Setup read_setup(const Params& params) {
  Setup s;
  s.config = abt_ros::read_config(params);
  ControllerSettings& settings = s.config.settings;

  if (const auto mode = params.text("mode")) {
    try {
      settings.flight.mode = parse_flight_mode(*mode);
    } catch (const std::exception& e) {
      Params::fail("mode", e.what());
    }
  }
  if (const auto ms = params.integer("step_deadline_ms")) {
    if (*ms <= 0) Params::fail("step_deadline_ms", "must be positive, got " + std::to_string(*ms));
    settings.step_deadline = std::chrono::milliseconds(*ms);
  }
  if (const auto seed = params.integer("seed")) {
    if (*seed < 0) Params::fail("seed", "must be >= 0, got " + std::to_string(*seed));
    s.config.seed = static_cast<std::uint64_t>(*seed);
  }
  if (const auto rate = params.number("setpoint_rate")) s.setpoint_rate = *rate;
  // PX4 leaves offboard mode (COM_OF_LOSS_T) unless setpoints come faster than 2 Hz.
  if (!(s.setpoint_rate > 2.0)) {
    Params::fail("setpoint_rate",
                 "must be above 2 Hz (PX4 needs a faster setpoint stream to "
                 "enter and stay in offboard mode), got " +
                     abt_ros::format_number(s.setpoint_rate));
  }
  for (auto [name, topic] :
       {std::pair{"pose_topic", &s.pose_topic}, std::pair{"detections_topic", &s.detections_topic},
        std::pair{"setpoint_topic", &s.setpoint_topic}}) {
    if (const auto t = params.text(name)) {
      if (t->empty()) Params::fail(name, "must not be empty");
      *topic = *t;
    }
  }
  try {
    settings.validate("onboard");
  } catch (const std::exception& e) {
    throw ParamError(std::string("the onboard settings after the ROS parameters: ") + e.what());
  }
  s.link = abt_ros::read_frame_link(params, s.config.scenario);
  return s;
}

// ---- the onboard interfaces over ROS ----------------------------------------

/// The latest pose, in the scenario frame. A malformed one (NaN) is passed
/// on: the loop checks every pose and reports the fault.
class RosPoseSource final : public PoseSource {
 public:
  explicit RosPoseSource(FrameLink link) : link_(std::move(link)) {}

  /// Returns whether this was the first pose.
  bool on_pose(const PoseStamped& msg) {
    const PoseReading reading{msg.header.stamp.toSec(), link_.to_scenario(msg.pose.position)};
    const std::scoped_lock lock(mutex_);
    const bool first = !latest_;
    latest_ = reading;
    return first;
  }

  [[nodiscard]] std::optional<PoseReading> latest_pose() override {
    const std::scoped_lock lock(mutex_);
    return latest_;
  }

 private:
  FrameLink link_;
  std::mutex mutex_;
  std::optional<PoseReading> latest_;
};

/// The frames that arrived since the loop last asked.
class RosDetectorSource final : public DetectorSource {
 public:
  void on_frame(const PolygonStamped& msg) {
    Frame frame;
    frame.time = msg.header.stamp.toSec();
    frame.detections.reserve(msg.polygon.points.size());
    for (const abt_ros::Point32& p : msg.polygon.points) {
      Detection d;
      d.pixel = {p.x, p.y};
      d.score = p.z;
      frame.detections.push_back(d);
    }
    const std::scoped_lock lock(mutex_);
    // Nobody takes frames before the run starts or after it ends: keep the
    // newest few minutes' worth only.
    if (frames_.size() >= kMaxQueued) frames_.erase(frames_.begin());
    frames_.push_back(std::move(frame));
  }

  [[nodiscard]] std::vector<Frame> take_frames() override {
    std::vector<Frame> out;
    const std::scoped_lock lock(mutex_);
    out.swap(frames_);
    return out;
  }

 private:
  static constexpr std::size_t kMaxQueued = 1000;
  std::mutex mutex_;
  std::vector<Frame> frames_;
};

/// Keeps the latest setpoint; the timer streams it to MAVROS. Until the loop
/// sends one, it streams the first pose as a hold (passed through the
/// guard, so that not even this leaves the survey limits): PX4 only switches
/// to offboard once a stream is running.
class RosSetpointSink final : public SetpointSink {
 public:
  RosSetpointSink(ros::Publisher publisher, FrameLink link, double planner_yaw, SetpointGuard guard)
      : publisher_(std::move(publisher)),
        link_(std::move(link)),
        orientation_(abt_ros::heading_quaternion(planner_yaw)),
        guard_(std::move(guard)) {}

  void send(const Eigen::Vector3d& setpoint) override {
    const std::scoped_lock lock(mutex_);
    latest_ = setpoint;
  }

  void hold_at(const Eigen::Vector3d& pose) {
    const std::scoped_lock lock(mutex_);
    if (!latest_) latest_ = guard_.apply(pose).setpoint;
  }

  /// The timer's callback: the latest setpoint, stamped now.
  void publish(const ros::TimerEvent& /*event*/) {
    std::optional<Eigen::Vector3d> setpoint;
    {
      const std::scoped_lock lock(mutex_);
      setpoint = latest_;
    }
    if (!setpoint) return;  // no pose yet
    PoseStamped msg;
    msg.header.stamp = ros::Time::now();
    msg.header.frame_id = "map";  // MAVROS's local ENU frame
    msg.pose.position = link_.to_mavros(*setpoint);
    msg.pose.orientation = orientation_;
    publisher_.publish(msg);
    published_.fetch_add(1, std::memory_order_relaxed);
  }

  [[nodiscard]] std::size_t published() const { return published_.load(); }

 private:
  ros::Publisher publisher_;
  FrameLink link_;
  abt_ros::Quaternion orientation_;
  std::mutex mutex_;
  SetpointGuard guard_;
  std::optional<Eigen::Vector3d> latest_;
  std::atomic<std::size_t> published_{0};
};

/// ROS time, which is /clock's when /use_sim_time is true. Sleeps in short
/// wall-clock slices so that a stop request, a shutdown or a simulated clock
/// running faster than the wall clock are noticed promptly.
class RosClock final : public RuntimeClock {
 public:
  [[nodiscard]] double now() override { return ros::Time::now().toSec(); }

  void sleep_until(double time, std::stop_token stop) override {
    constexpr double kSlice = 0.005;  // s of wall time
    while (!stop.stop_requested() && !g_interrupted.load() && ros::ok()) {
      const double left = time - now();
      if (left <= 0.0) return;
      ros::WallDuration(std::min(left, kSlice)).sleep();
    }
  }
};

/// Publishes the loop's events on /abt/status and /abt/victim and logs them.
class RosObserver final : public ControllerObserver {
 public:
  RosObserver(ros::NodeHandle& nh, const Scenario& scenario, FrameLink link)
      : status_(nh.advertise<abt_ros::String>("/abt/status", 100)),
        victim_(nh.advertise<PointStamped>("/abt/victim", 10, /*latch=*/true)),
        frame_(scenario.frame),
        link_(std::move(link)) {}

  void on_fault(const FaultRecord& fault) override {
    ROS_WARN("fault at t = %.1f s: %s", fault.time, fault.reason.c_str());
    status("fault: " + fault.reason);
  }

  void on_step(const StepRecord& step) override {
    std::string line = "step " + std::to_string(step.step) + ": " +
                       std::string(to_string(step.action)) + ", " + fixed(step.planning_ms, 1) +
                       " ms, " + std::to_string(step.episodes) + " episodes, " +
                       std::to_string(step.frames) + " frames";
    if (!step.update.empty()) line += ", " + step.update;
    ROS_INFO("%s", line.c_str());
    status(line);
  }

  void on_report(const VictimReport& report) override {
    const Eigen::Vector3d ground(report.position.x(), report.position.y(), 0.0);
    PointStamped msg;
    msg.header.stamp = report.time > 0.0 ? ros::Time(report.time) : ros::Time::now();
    msg.header.frame_id = "map";
    msg.point = link_.to_mavros(ground);
    victim_.publish(msg);
    std::string where;
    try {
      const GeoPoint g = frame_.to_geodetic(ground);
      where = "lat " + fixed(g.latitude_deg, 7) + ", lon " + fixed(g.longitude_deg, 7) + ", ";
    } catch (const std::exception&) {
      // a non-finite estimate: the local position says as much
    }
    const std::string line = "victim: " + where + "local (" + fixed(ground.x(), 1) + ", " +
                             fixed(ground.y(), 1) + ") m, MAVROS (" + fixed(msg.point.x, 1) + ", " +
                             fixed(msg.point.y, 1) + ") m, confidence " +
                             fixed(report.confidence, 2) + ", " + std::to_string(report.frames) +
                             " frames";
    ROS_INFO("%s", line.c_str());
    status(line);
  }

  void status(const std::string& text) {
    abt_ros::String msg;
    msg.data = abt_ros::from_std(text);
    status_.publish(msg);
  }

 private:
  ros::Publisher status_;
  ros::Publisher victim_;
  LocalFrame frame_;
  FrameLink link_;
};

void print_summary(const ControllerRecord& record, const RosSetpointSink& sink, bool interrupted) {
  const FlightRecord& run = record.run;
  std::size_t clamped = 0;
  std::size_t held = 0;
  for (const SetpointRecord& s : record.setpoints) {
    if (s.guard == SetpointGuard::Action::clamped) ++clamped;
    if (s.guard == SetpointGuard::Action::held) ++held;
  }
  std::printf("abt-sar-node: run ended: %s%s\n", run.end_reason.c_str(),
              interrupted ? " (interrupted)" : "");
  std::printf(
      "  %zu reports, %zu planner steps (%zu late), %zu inspections, max response %.1f ms\n",
      run.reports.size(), run.steps.size(), record.late_steps, run.inspections.size(),
      record.max_response_ms);
  std::printf("  %zu setpoints from the loop (%zu clamped, %zu held by the guard), %zu published\n",
              record.setpoints.size(), clamped, held, sink.published());
  std::printf("  %zu faults\n", record.faults.size());
  constexpr std::size_t kShown = 10;
  for (std::size_t i = 0; i < record.faults.size() && i < kShown; ++i) {
    std::printf("    t = %.1f s: %s\n", record.faults[i].time, record.faults[i].reason.c_str());
  }
  if (record.faults.size() > kShown) std::printf("    ...\n");
  for (const VictimReport& r : run.reports) {
    std::printf("  victim at t = %.1f s: local (%.1f, %.1f) m, confidence %.2f\n", r.time,
                r.position.x(), r.position.y(), r.confidence);
  }
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  // Our own signal handler: a stop request lets the loop end the run and
  // report it, where roscpp's would only shut ROS down under it.
  ros::init(argc, argv, "abt_sar_node", ros::init_options::NoSigintHandler);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  ros::NodeHandle nh;
  const Params params(ros::NodeHandle("~"));

  Setup setup;
  std::optional<FlightController> planner;
  std::optional<SetpointGuard> hold_guard;
  try {
    setup = read_setup(params);
    const Scenario& scenario = setup.config.scenario;
    hold_guard.emplace(scenario.area, scenario.settings.z_min, scenario.settings.z_max,
                       setup.config.settings.guard_margin);
    planner.emplace(scenario, setup.config.settings, setup.config.seed);
  } catch (const std::exception& e) {
    ROS_FATAL("%s", e.what());
    ros::shutdown();
    return 1;
  }
  const Scenario& scenario = setup.config.scenario;
  ROS_INFO(
      "abt-sar-node: %s, %s mode, seed %llu, step deadline %lld ms, setpoints at %.1f Hz",
      scenario.name.c_str(), std::string(to_string(setup.config.settings.flight.mode)).c_str(),
      static_cast<unsigned long long>(setup.config.seed),
      static_cast<long long>(setup.config.settings.step_deadline.count()), setup.setpoint_rate);
  ROS_INFO("MAVROS origin in the scenario frame: (%.2f, %.2f, %.2f) m; time: %s",
           setup.link.origin.x(), setup.link.origin.y(), setup.link.origin.z(),
           ros::Time::isSimTime() ? "simulated (/clock)" : "system");

  RosPoseSource pose(setup.link);
  RosDetectorSource detector;
  RosSetpointSink sink(nh.advertise<PoseStamped>(setup.setpoint_topic, 10), setup.link,
                       scenario.settings.yaw, *hold_guard);
  RosObserver observer(nh, scenario, setup.link);
  RosClock clock;
  std::stop_source stop;

  const ros::Subscriber pose_sub = nh.subscribe<PoseStamped>(
      setup.pose_topic, 10, [&](const boost::shared_ptr<const PoseStamped>& msg) {
        if (pose.on_pose(*msg)) {
          sink.hold_at(setup.link.to_scenario(msg->pose.position));
          ROS_INFO("first pose: streaming setpoints on %s", setup.setpoint_topic.c_str());
        }
      });
  const ros::Subscriber frame_sub = nh.subscribe<PolygonStamped>(
      setup.detections_topic, 100,
      [&](const boost::shared_ptr<const PolygonStamped>& msg) { detector.on_frame(*msg); });
  // A ROS-time timer, so that the rate holds in simulated time too.
  const ros::Timer setpoint_timer =
      nh.createTimer(ros::Duration(1.0 / setup.setpoint_rate), &RosSetpointSink::publish, &sink);
  const ros::WallTimer signal_watch =
      nh.createWallTimer(ros::WallDuration(0.05), [&](const ros::WallTimerEvent&) {
        if (g_interrupted.load()) stop.request_stop();
      });
  ros::AsyncSpinner spinner(1);
  spinner.start();

  int status = 0;
  std::optional<ControllerRecord> record;
  try {
    record = planner->run(pose, detector, sink, clock, stop.get_token(), &observer);
  } catch (const std::exception& e) {
    ROS_FATAL("the onboard loop failed: %s", e.what());
    status = 1;
  }
  if (record) {
    observer.status("end: " + record->run.end_reason + ", " +
                    std::to_string(record->run.reports.size()) + " reports, " +
                    std::to_string(record->run.steps.size()) + " steps, " +
                    std::to_string(record->late_steps) + " late, " +
                    std::to_string(record->faults.size()) + " faults");
    print_summary(*record, sink, g_interrupted.load());
  }
  // Let the last messages leave before the connections close.
  ros::WallDuration(0.5).sleep();
  spinner.stop();
  ros::shutdown();
  return status;
}
