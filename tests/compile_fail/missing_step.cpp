// A model without `step` must be rejected by abt::check_model with a message
// that names the missing member. CTest compiles this file twice: as it is,
// expecting the static_assert text (tests/compile_fail/CMakeLists.txt), and
// with -DABT_WITH_STEP, expecting success, which shows that `step` is the only
// thing the model lacks.

#include <array>

#include "abt/model.hpp"
#include "abt/random.hpp"

namespace {

struct BadModel {
  using State = int;
  using Action = int;
  using Observation = int;

  [[nodiscard]] double discount() const { return 0.95; }
  [[nodiscard]] State sample_initial_state(abt::Rng& rng) const {
    return static_cast<State>(abt::uniform_index(rng, 2));
  }
  [[nodiscard]] bool is_terminal(const State& s) const { return s < 0; }
  [[nodiscard]] std::array<Action, 2> actions(const State&) const { return {0, 1}; }

#ifdef ABT_WITH_STEP
  [[nodiscard]] abt::Step<State, Observation> step(const State& s, const Action& a,
                                                   abt::Rng&) const {
    return {.next_state = s, .observation = a, .reward = a == s ? 1.0 : 0.0, .terminal = false};
  }
#endif
};

static_assert(abt::check_model<BadModel>());

}  // namespace
