// Applying changes to a model that does not describe them must be rejected at
// compile time with abt's own message. CTest compiles this file twice: as it
// is, expecting the static_assert text (tests/compile_fail/CMakeLists.txt),
// and with -DABT_WITH_CHANGES, expecting success, which shows that the change
// members are the only thing the model lacks.

#include <array>
#include <vector>

#include "abt/change.hpp"
#include "abt/solver.hpp"

namespace {

struct Switch {
  using State = int;
  using Action = int;
  using Observation = int;

  [[nodiscard]] double discount() const { return 0.95; }
  [[nodiscard]] State sample_initial_state(abt::Rng& rng) const {
    return static_cast<State>(abt::uniform_index(rng, 2));
  }
  [[nodiscard]] bool is_terminal(const State&) const { return false; }
  [[nodiscard]] std::array<Action, 2> actions(const State&) const { return {0, 1}; }
  [[nodiscard]] State next_state(const State& s, const Action&, abt::Rng&) const { return s; }
  [[nodiscard]] Observation observe(const State& next, const Action&, abt::Rng&) const {
    return next;
  }
  [[nodiscard]] double reward(const State& s, const Action& a, const State&) const {
    return a == s ? 1.0 : 0.0;
  }
  [[nodiscard]] abt::Step<State, Observation> step(const State& s, const Action& a,
                                                   abt::Rng&) const {
    return {.next_state = s, .observation = s, .reward = reward(s, a, s), .terminal = false};
  }

#ifdef ABT_WITH_CHANGES
  struct Change {
    double bonus = 0.0;
  };
  void apply_change(const Change&) {}
  [[nodiscard]] abt::Affected affected(const Change&, const State&) const {
    return abt::Affected::reward;
  }
#else
  struct Change {};
#endif
};

}  // namespace

int main() {
  abt::Solver<Switch> solver(Switch{});
  solver.apply_changes(std::vector<Switch::Change>{});
}
