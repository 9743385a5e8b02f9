// Embedding abt in a control loop that is not abt's.
//
// A robot's behaviour loop runs at a fixed rate and owns everything: the clock,
// the robot (simulated here), its sensor and the operator's abort button. The
// solver is just an object the loop calls. Every cycle the loop
//   1. reads the sensor and tells the solver what its last action led to
//      (`update`), coping with every status that can come back;
//   2. lets the solver plan for what is left of the cycle (`improve`, with a
//      budget made of a deadline and the host's stop token);
//   3. applies the action the solver recommends (`best_action`), or a safe
//      action when it has none.
//
//   abt-embed [--cycles N] [--period-ms M] [--episodes E] [--seed S] [--abort-after K]
//
// --episodes E plans E episodes per cycle instead of planning to the deadline:
// the run is then the same on every machine (timings aside). --abort-after K
// starts an operator thread that presses abort once K cycles have run.

#include <abt/abt.hpp>

#include <algorithm>
#include <array>
#include <charconv>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <mutex>
#include <optional>
#include <span>
#include <stop_token>
#include <string_view>
#include <thread>

// ---- the model ---------------------------------------------------------------
// A robot on a rail of 12 cells wakes up not knowing where it is and must dock
// at its charger in cell 8. A range finder aimed at the rail's end reads the
// robot's cell: right 60 % of the time, one cell short or long 20 % each. A move
// slips (the robot stays put) 10 % of the time. Moving or waiting (a new reading
// only) costs 1; docking at the charger pays 20 and ends the task, docking
// anywhere else bumps into the rail and costs 10.
struct RailDocking {
  struct State {
    int cell = 0;
    bool docked = false;
    bool operator==(const State&) const = default;
  };
  enum class Action { left, right, wait, dock };
  using Observation = int;  // the range finder's reading: a cell

  static constexpr int kCells = 12;
  static constexpr int kCharger = 8;

  // The robot's physics and its sensor, shared with the simulated robot below.
  static int moved(int cell, Action a, abt::Rng& rng) {
    if (a != Action::left && a != Action::right) return cell;
    if (abt::bernoulli(rng, 0.1)) return cell;  // the wheels slipped
    return std::clamp(cell + (a == Action::right ? 1 : -1), 0, kCells - 1);
  }
  static int range_reading(int cell, abt::Rng& rng) {
    const double u = abt::uniform01(rng);
    const int error = u < 0.2 ? -1 : (u < 0.4 ? 1 : 0);
    return std::clamp(cell + error, 0, kCells - 1);
  }

  double discount() const { return 0.95; }
  State sample_initial_state(abt::Rng& rng) const {
    return {static_cast<int>(abt::uniform_index(rng, kCells)), false};
  }
  bool is_terminal(const State& s) const { return s.docked; }
  std::span<const Action> actions(const State&) const {
    static constexpr std::array kAll{Action::left, Action::right, Action::wait, Action::dock};
    return kAll;
  }
  abt::Step<State, Observation> step(const State& s, const Action& a, abt::Rng& rng) const {
    if (a == Action::dock && s.cell == kCharger) return {{s.cell, true}, s.cell, 20.0, true};
    const State next{moved(s.cell, a, rng), false};
    return {next, range_reading(next.cell, rng), a == Action::dock ? -10.0 : -1.0, false};
  }
  // What the state would be worth if the robot knew it: drive over, then dock.
  double heuristic_value(const State& s) const {
    const int d = std::abs(s.cell - kCharger);
    return 20.0 * std::pow(discount(), d) - d;
  }
};

template <>
struct std::hash<RailDocking::State> {
  std::size_t operator()(const RailDocking::State& s) const noexcept {
    return static_cast<std::size_t>(s.cell * 2 + (s.docked ? 1 : 0));
  }
};

static_assert(abt::check_model<RailDocking>());

// ---- the host ----------------------------------------------------------------
namespace {

using Action = RailDocking::Action;
using Clock = std::chrono::steady_clock;
using Ms = std::chrono::duration<double, std::milli>;

const char* name(Action a) {
  constexpr std::array kNames{"left", "right", "wait", "dock"};
  return kNames[static_cast<std::size_t>(a)];
}

// The robot itself. On hardware these calls are the drivers; here the robot is
// simulated with the model's own physics and noise, from its own random stream.
class SimulatedRobot {
 public:
  explicit SimulatedRobot(std::uint64_t seed)
      : rng_(seed), cell_(static_cast<int>(abt::uniform_index(rng_, RailDocking::kCells))) {}
  int read_range_sensor() { return RailDocking::range_reading(cell_, rng_); }
  void apply(Action a) {
    if (a == Action::dock) {
      docked_ = cell_ == RailDocking::kCharger;
      bumps_ += docked_ ? 0 : 1;
    } else {
      cell_ = RailDocking::moved(cell_, a, rng_);
    }
  }
  bool docked() const { return docked_; }
  int bumps() const { return bumps_; }
  int cell() const { return cell_; }

 private:
  abt::Rng rng_;
  int cell_;
  bool docked_ = false;
  int bumps_ = 0;
};

struct Options {
  int cycles = 40;
  int period_ms = 100;
  std::size_t episodes = 0;  // 0: plan until the cycle's deadline
  std::uint64_t seed = 1;
  int abort_after = 0;  // 0: no operator thread
};

// A whole number in [low, high], or nothing.
std::optional<std::uint64_t> number(std::string_view text, std::uint64_t low, std::uint64_t high) {
  std::uint64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || value < low || value > high) {
    return std::nullopt;
  }
  return value;
}

// The command line, or nothing after a one-line message on stderr.
std::optional<Options> parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string_view flag = argv[i];
    if (flag == "--help" || flag == "-h") {
      std::puts(
          "usage: abt-embed [--cycles N] [--period-ms M] [--episodes E] [--seed S] "
          "[--abort-after K]");
      std::exit(0);
    }
    struct Spec {
      std::string_view flag;
      std::uint64_t low, high;
    };
    constexpr std::array kSpecs{Spec{"--cycles", 1, 1'000'000}, Spec{"--period-ms", 1, 60'000},
                                Spec{"--episodes", 1, 100'000'000}, Spec{"--seed", 0, UINT64_MAX},
                                Spec{"--abort-after", 1, 1'000'000}};
    const auto spec = std::ranges::find(kSpecs, flag, &Spec::flag);
    if (spec == kSpecs.end()) {
      std::fprintf(stderr, "abt-embed: unknown option \"%s\" (try --help)\n", argv[i]);
      return std::nullopt;
    }
    if (i + 1 == argc) {
      std::fprintf(stderr, "abt-embed: %s needs a value (try --help)\n", argv[i]);
      return std::nullopt;
    }
    const std::optional<std::uint64_t> v = number(argv[++i], spec->low, spec->high);
    if (!v) {
      std::fprintf(stderr, "abt-embed: %s needs a whole number from %llu to %llu, got \"%s\"\n",
                   argv[i - 1], static_cast<unsigned long long>(spec->low),
                   static_cast<unsigned long long>(spec->high), argv[i]);
      return std::nullopt;
    }
    if (flag == "--cycles") o.cycles = static_cast<int>(*v);
    if (flag == "--period-ms") o.period_ms = static_cast<int>(*v);
    if (flag == "--episodes") o.episodes = static_cast<std::size_t>(*v);
    if (flag == "--seed") o.seed = *v;
    if (flag == "--abort-after") o.abort_after = static_cast<int>(*v);
  }
  return o;
}

int run(const Options& opt) {
  abt::SolverOptions so;
  so.exploration = 20.0;  // of the order of the spread of the returns
  so.seed = abt::derive_seed(opt.seed, 0);
  abt::Solver<RailDocking> solver(RailDocking{}, so);
  SimulatedRobot robot(abt::derive_seed(opt.seed, 1));

  // The host's abort button: a stop source it owns. Every improve() gets its
  // token, and checks it before each episode, so a stop ends planning at once.
  // Once requested a stop stays requested: the loop ends when it sees one.
  std::stop_source abort;

  // The operator: a thread of the host's. Once K cycles have run it takes half a
  // cycle to react, then presses abort, which in the default wall-clock mode
  // lands in the middle of some cycle's planning. The jthread's own token lets
  // run() end it early; it is declared after what it uses, so it is joined
  // before they go away.
  const auto period = std::chrono::milliseconds(opt.period_ms);
  std::mutex progress_mutex;
  std::condition_variable_any progress;
  int cycles_done = 0;  // guarded by progress_mutex
  std::jthread operator_thread;
  if (opt.abort_after > 0) {
    operator_thread = std::jthread([&](std::stop_token shutdown) {
      std::unique_lock lock(progress_mutex);
      if (!progress.wait(lock, shutdown, [&] { return cycles_done >= opt.abort_after; })) return;
      progress.wait_for(lock, shutdown, period / 2, [] { return false; });  // reacting
      if (!shutdown.stop_requested()) abort.request_stop();
    });
  }

  const auto margin = period / 10;        // kept back for acting, clock reads and jitter
  constexpr Action kSafe = Action::wait;  // stand still: always allowed, never harmful
  std::optional<Action> last;             // what the robot did in the previous cycle
  int cycles = 0, kept = 0, stopped_in = -1;
  double longest_ms = 0.0;

  auto cycle_start = Clock::now();
  for (int cycle = 0; cycle < opt.cycles; ++cycle) {
    const auto deadline = cycle_start + period;

    // 1. Sense, and tell the solver what the last action led to. (Cycle 0 has
    // no last action: the solver starts at its initial belief.)
    char sensed[8] = "-";
    std::string_view belief = "initial";
    if (last) {
      const int reading = robot.read_range_sensor();
      std::snprintf(sensed, sizeof sensed, "%d", reading);
      const abt::UpdateResult u = solver.update(*last, reading);
      belief = abt::to_string(u.status);
      switch (u.status) {
        case abt::UpdateStatus::ok:
        case abt::UpdateStatus::replenished:
          break;  // the usual case: the belief is the subtree planned for
        case abt::UpdateStatus::short_of_particles:
          break;  // usable, only thinner than asked: keep going
        case abt::UpdateStatus::unseen_observation:
          break;  // no episode foresaw this reading: the solver sampled a fresh
                  // belief for it, without a tree yet; this cycle's planning grows one
        case abt::UpdateStatus::depleted:
          // No state explains the reading: the world did something the model
          // does not (the robot was carried, a sensor failed). Start over from
          // "anywhere on the rail".
          solver.reset();
          belief = "depleted, reset";
          break;
      }
    }

    // 2. Plan until the cycle's deadline, less the margin. With no time left
    // (a deadline already past) improve() runs no episode.
    abt::Budget budget = opt.episodes > 0 ? abt::Budget::episodes(opt.episodes)
                                          : abt::Budget::until(deadline - margin);
    const auto plan_start = Clock::now();
    const abt::ImproveResult planned = solver.improve(budget.with_stop(abort.get_token()));
    const double plan_ms = Ms(Clock::now() - plan_start).count();

    // 3. Act. The solver may have nothing to offer (no episode ran from this
    // belief yet, or it lost its particles): the host falls back to its safe action.
    Action action = solver.best_action().value_or(kSafe);
    if (planned.status == abt::ImproveStatus::no_particles) {
      solver.reset();  // nothing to plan from: start over next cycle
      action = kSafe;
    }
    if (planned.status == abt::ImproveStatus::stopped) {
      action = kSafe;  // the operator aborted: halt
      stopped_in = cycle;
    }
    robot.apply(action);
    last = action;

    const double cycle_ms = Ms(Clock::now() - cycle_start).count();
    const bool in_time = cycle_ms <= static_cast<double>(opt.period_ms);
    ++cycles;
    kept += in_time ? 1 : 0;
    longest_ms = std::max(longest_ms, cycle_ms);
    const std::string_view plan = abt::to_string(planned.status);
    std::printf(
        "cycle %2d  sensor %-2s  update %-18.*s  improve %-12.*s %7zu episodes %6.1f ms  -> %-5s  "
        "cycle %6.1f ms %s\n",
        cycle, sensed, static_cast<int>(belief.size()), belief.data(),
        static_cast<int>(plan.size()), plan.data(), planned.episodes, plan_ms, name(action),
        cycle_ms, in_time ? "kept" : "MISSED");
    std::fflush(stdout);
    if (robot.docked() || stopped_in >= 0) break;

    {
      std::lock_guard lock(progress_mutex);
      cycles_done = cycle + 1;
    }
    progress.notify_all();

    // Wait for the next tick. A late cycle does not shorten the next one: the
    // schedule restarts from now.
    cycle_start += period;
    if (Clock::now() < cycle_start) {
      std::this_thread::sleep_until(cycle_start);
    } else {
      cycle_start = Clock::now();
    }
  }

  char outcome[128];
  if (robot.docked()) {
    std::snprintf(outcome, sizeof outcome, "docked at the charger in cycle %d, %d bump%s",
                  cycles - 1, robot.bumps(), robot.bumps() == 1 ? "" : "s");
  } else if (stopped_in >= 0) {
    std::snprintf(outcome, sizeof outcome,
                  "planning stopped by the operator in cycle %d (abort pressed after %d cycle%s)",
                  stopped_in, opt.abort_after, opt.abort_after == 1 ? "" : "s");
  } else {
    std::snprintf(outcome, sizeof outcome, "not docked when the cycles ran out (at cell %d)",
                  robot.cell());
  }
  std::printf(
      "embed: %s; %d cycles, deadline kept in %d, missed in %d, longest cycle %.1f ms of %d ms\n",
      outcome, cycles, kept, cycles - kept, longest_ms, opt.period_ms);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::optional<Options> options = parse(argc, argv);
  if (!options) return 2;
  try {
    return run(*options);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "abt-embed: %s\n", e.what());
    return 1;
  }
}
