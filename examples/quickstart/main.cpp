// Quickstart: write a model as a plain class, then plan with abt.
//
// The problem: a robot stands in the middle of a corridor of seven cells. The
// exit is at one end, the other end is a pit, and the robot does not know
// which is which. It may step left or right (cost 1) or listen for the wind
// (cost 1), which blows from the exit's side 80 % of the time. Reaching the
// exit pays 20, falling in the pit costs 50.

#include <abt/abt.hpp>

#include <array>
#include <cstdio>
#include <functional>
#include <span>

struct Corridor {
  // State: where the robot is, and which end is the exit.
  struct State {
    int cell = 3;
    bool exit_right = false;
    bool operator==(const State&) const = default;
  };
  enum class Action { left, right, listen };
  enum class Observation { nothing, wind_left, wind_right };

  static constexpr int kCells = 7;

  double discount() const { return 0.95; }

  State sample_initial_state(abt::Rng& rng) const { return {3, abt::bernoulli(rng, 0.5)}; }

  bool is_terminal(const State& s) const { return s.cell == 0 || s.cell == kCells - 1; }

  std::span<const Action> actions(const State&) const {
    static constexpr std::array kAll{Action::left, Action::right, Action::listen};
    return kAll;
  }

  abt::Step<State, Observation> step(const State& s, const Action& a, abt::Rng& rng) const {
    if (a == Action::listen) {
      const bool truthful = abt::bernoulli(rng, 0.8);
      const bool from_right = truthful ? s.exit_right : !s.exit_right;
      return {s, from_right ? Observation::wind_right : Observation::wind_left, -1.0, false};
    }
    State next = s;
    next.cell += a == Action::right ? 1 : -1;
    double reward = -1.0;
    if (is_terminal(next)) {
      const bool at_exit = (next.cell == kCells - 1) == s.exit_right;
      reward += at_exit ? 20.0 : -50.0;
    }
    return {next, Observation::nothing, reward, is_terminal(next)};
  }
};

// States must be hashable; actions and observations are enums, which std::hash covers.
template <>
struct std::hash<Corridor::State> {
  std::size_t operator()(const Corridor::State& s) const noexcept {
    return static_cast<std::size_t>(s.cell * 2 + (s.exit_right ? 1 : 0));
  }
};

static_assert(abt::GenerativeModel<Corridor>);

int main() {
  const Corridor model;
  abt::SolverOptions options;
  options.exploration = 50.0;  // of the order of the spread of the returns
  options.seed = 42;
  abt::Solver<Corridor> solver(model, options);

  // Play one episode against a world that we simulate with the model itself.
  abt::Rng world(7);
  Corridor::State truth = model.sample_initial_state(world);
  const char* names[] = {"left", "right", "listen"};
  const char* heard[] = {"", " -> wind from the left", " -> wind from the right"};
  double total = 0.0;
  for (int t = 0; t < 30 && !model.is_terminal(truth); ++t) {
    solver.improve(abt::Budget::episodes(10000));
    const Corridor::Action action = solver.best_action().value();
    const auto step = model.step(truth, action, world);
    std::printf("step %2d: %-6s%s\n", t, names[static_cast<int>(action)],
                heard[static_cast<int>(step.observation)]);
    total += step.reward;
    truth = step.next_state;
    if (solver.update(action, step.observation).status == abt::UpdateStatus::depleted) break;
  }
  const bool escaped = truth.cell == (truth.exit_right ? Corridor::kCells - 1 : 0);
  std::printf("%s, total reward %.0f\n", escaped ? "escaped" : "fell in the pit", total);
  return 0;
}
