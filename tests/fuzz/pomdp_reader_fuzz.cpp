// libFuzzer target for the .pomdp reader (scripts/fuzz.sh builds and runs it).
//
// Every input is parsed under tight ReadLimits. Rejecting it with
// abt::InvalidArgument (ParseError included) is the reader working; any other
// exception, a crash, a sanitizer report, a hang or an allocation past the
// fuzzer's limits is a finding. An accepted input must give a model that
// behaves (a few simulated steps stay inside its tables) and that survives
// write-then-read unchanged, as write.hpp promises for every model.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "abt/errors.hpp"
#include "abt/pomdp_file/read.hpp"
#include "abt/pomdp_file/tabular_model.hpp"
#include "abt/pomdp_file/write.hpp"
#include "abt/random.hpp"

namespace {

using abt::pomdp_file::Action;
using abt::pomdp_file::LoadedModel;
using abt::pomdp_file::Observation;
using abt::pomdp_file::ReadOptions;
using abt::pomdp_file::State;
using abt::pomdp_file::TabularModel;
using Heuristic = abt::pomdp_file::TabularOptions::Heuristic;

// What each limit costs, from pomdp_reader.cpp and tabular_model.hpp:
// - max_entries bounds the nonzero T and O entries (16 bytes each) held while
//   parsing and in the model.
// - max_outcomes bounds the pairs (s', o) after each (s, a): the model asks
//   the reward of each once and keeps one double per pair where the reward
//   varies; the writer prints one line per pair whose reward differs from
//   its row's most frequent one. 2^16 keeps the worst case (a 250-byte input
//   can reach 1.6M pairs) to milliseconds; the defaults allow 2^28.
// - max_rows bounds |A| and |A| x |S|: per-row vectors are allocated before
//   any entry is read, and an accepted file needs an entry in every row, so
//   rows beyond max_entries / 2 would only let rejected inputs allocate and
//   loop more.
// - max_states at 512 still admits the largest seed (RockSample_4_4, 257
//   states).
// The limits bound memory, not time: an input that is slow within them is a
// finding (a timeout) like any other.
constexpr abt::pomdp_file::ReadLimits kLimits{
    .max_bytes = std::size_t{1} << 20,
    .max_states = 512,
    .max_rows = std::size_t{1} << 12,
    .max_entries = std::size_t{1} << 13,
    .max_outcomes = std::size_t{1} << 16,
};

// The MDP heuristic's value iteration runs up to 100 000 sweeps over the T
// table whatever the limits, seconds for a few thousand entries under the
// fuzzer's instrumentation: inputs are parsed without it, and again with it
// only when rows x (|S| + 1), a bound on the work of one sweep, is at most
// this.
constexpr std::size_t kHeuristicWork = std::size_t{1} << 11;

[[noreturn]] void fail(const char* what, const std::string& detail = {}) {
  std::fprintf(stderr, "pomdp_reader_fuzz: %s%s%s\n", what, detail.empty() ? "" : ": ",
               detail.c_str());
  std::abort();
}

void require(bool ok, const char* what) {
  if (!ok) fail(what);
}

/// A few short random walks; each step must stay where the tables allow.
void simulate(const TabularModel& model) {
  const std::size_t states = model.state_count();
  const std::span<const double> start = model.start_belief();
  require(start.size() == states, "start belief size differs from the state count");
  const abt::RewardRange range = model.reward_range();
  require(std::isfinite(range.min) && std::isfinite(range.max) && range.min <= range.max,
          "reward range is not a finite interval");
  abt::Rng rng(20240601);
  for (int episode = 0; episode < 3; ++episode) {
    State s = model.sample_initial_state(rng);
    require(s.index < states && start[s.index] > 0.0, "initial state outside the start belief");
    for (int t = 0; t < 8 && !model.is_terminal(s); ++t) {
      const std::span<const Action> actions = model.actions(s);
      require(!actions.empty(), "a non-terminal state has no actions");
      const Action a = actions[abt::uniform_index(rng, actions.size())];
      const auto step = model.step(s, a, rng);
      const State next = step.next_state;
      const Observation o = step.observation;
      require(next.index < states, "step left the state space");
      require(o.index < model.observation_count(), "step gave an unknown observation");
      require(model.transition_probability(s, a, next) > 0.0, "step took an impossible transition");
      require(model.observation_likelihood(next, a, o) > 0.0,
              "step gave an impossible observation");
      require(step.reward >= range.min && step.reward <= range.max,
              "step reward outside reward_range()");
      require(step.reward == model.reward(s, a, next, o), "step reward differs from reward()");
      require(step.terminal == model.is_terminal(next), "step's terminal flag is wrong");
      require(!std::isnan(model.heuristic_value(next)), "heuristic value is NaN");
      s = next;
    }
  }
}

/// Writing an accepted model and reading it back must give the same model,
/// read without repairs, and writing that must give the same text.
void round_trip(const TabularModel& model, const abt::pomdp_file::TabularOptions& model_options) {
  const std::string text = abt::pomdp_file::to_pomdp_text(model);
  // The default limits: the written text may need more than the input's
  // (an MDP gains an explicit O table), and its size is already bounded by a
  // model that fits kLimits.
  ReadOptions options;
  options.model = model_options;
  std::optional<LoadedModel> again;
  try {
    again.emplace(abt::pomdp_file::parse_pomdp(text, "written", options));
  } catch (const abt::InvalidArgument& e) {
    fail("the written model is rejected",
         std::string(e.what()) + "\n--- written text ---\n" + text.substr(0, 4000));
  }
  if (!(again->model == model)) {
    fail("the re-read model differs", "--- written text ---\n" + text.substr(0, 4000));
  }
  if (!again->warnings.empty()) fail("the re-read warns", again->warnings.front().to_string());
  if (abt::pomdp_file::to_pomdp_text(again->model) != text) fail("writing is not stable");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  ReadOptions options;
  options.limits = kLimits;
  options.model.heuristic = Heuristic::zero;
  std::optional<LoadedModel> loaded;
  try {
    loaded.emplace(abt::pomdp_file::parse_pomdp(text, "fuzz-input", options));
  } catch (const abt::InvalidArgument&) {
    return 0;  // rejected, as malformed input should be
  }
  const TabularModel& model = loaded->model;
  simulate(model);
  round_trip(model, options.model);

  // The MDP heuristic again, where it is cheap enough (see kHeuristicWork):
  // the same input must give the same model with it.
  if (model.state_count() * model.action_count() * (model.state_count() + 1) <= kHeuristicWork) {
    options.model.heuristic = Heuristic::mdp;
    std::optional<LoadedModel> with_heuristic;
    try {
      with_heuristic.emplace(abt::pomdp_file::parse_pomdp(text, "fuzz-input", options));
    } catch (const abt::InvalidArgument& e) {
      fail("accepted without the heuristic, rejected with it", e.what());
    }
    require(with_heuristic->model == model, "the heuristic changed the model");
    simulate(with_heuristic->model);
  }
  return 0;
}
