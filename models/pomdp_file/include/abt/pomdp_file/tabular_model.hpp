#pragma once
/// A discrete POMDP given by its tables: states, actions and observations by
/// index (with names), sparse transition and observation rows, rewards that
/// may depend on the next state and the observation, and a start belief.
/// The `.pomdp` and `.pomdpx` readers build one (abt/pomdp_file/pomdp_reader.hpp,
/// pomdpx_reader.hpp); a program can build one from a `TabularDefinition` too.
///
/// Conventions, as in Cassandra's format:
/// - T(s' | s, a) is the row of (a, s); O(o | s', a) is conditioned on the
///   state *after* the transition, the row of (a, s').
/// - R(s, a, s', o) is kept only where it can be paid, at the pairs (s', o)
///   with T(s' | s, a) O(o | s', a) > 0. A row whose reward is the same at all
///   of them is stored as one number.
/// - Every row must sum to 1 within `TabularOptions::tolerance` (1e-5, the
///   format's); a row that is off by more than 1e-12 but within the tolerance
///   is renormalised, and `renormalised_rows()` counts them.
///
/// The model satisfies `abt::GenerativeModel`, with `observation_likelihood`
/// (the solver weights particles with it when it must regenerate a belief),
/// `heuristic_value` and `reward_range`.
///
/// Terminal states: the format has none. A state from which every action
/// stays put with probability 1 and pays nothing has value 0 whatever follows,
/// so the model calls it terminal and episodes end there.
///
/// Default heuristic (`TabularOptions::Heuristic::mdp`): the value of the
/// fully observed problem, V(s) = max_a [R(s,a) + gamma sum_s' T(s'|s,a) V(s')]
/// with R(s,a) the expected reward, by value iteration in the constructor.
/// It bounds the value of every belief from above (observing the state can
/// only help) and uses nothing of the POMDP's solution. With discount < 1 it
/// iterates until no value moves by more than 1e-9 times the largest value (at
/// most 100 000 sweeps); with discount 1 it is the value of the next
/// `mdp_horizon` steps (default 100). Either way it stops after 1e9 entry
/// visits (a second or so), which only very large files reach.
/// `Heuristic::zero` values every leaf 0.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <numeric>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "abt/errors.hpp"
#include "abt/model.hpp"
#include "abt/random.hpp"

namespace abt::pomdp_file {

/// A state, an action or an observation: an index into the model's list.
struct State {
  std::uint32_t index = 0;
  friend constexpr bool operator==(const State&, const State&) = default;
};
struct Action {
  std::uint32_t index = 0;
  friend constexpr bool operator==(const Action&, const Action&) = default;
};
struct Observation {
  std::uint32_t index = 0;
  friend constexpr bool operator==(const Observation&, const Observation&) = default;
};

/// One entry of a sparse probability row: the successor (or observation)
/// index and its probability.
struct Outcome {
  std::uint32_t index = 0;
  double probability = 0.0;
  friend constexpr bool operator==(const Outcome&, const Outcome&) = default;
};

/// R(a, s, s', o) by indices.
using RewardFunction = std::function<double(std::uint32_t action, std::uint32_t state,
                                            std::uint32_t next, std::uint32_t observation)>;

/// Everything a tabular model is made of. The counts are the name lists'
/// sizes; names must be unique and non-empty.
struct TabularDefinition {
  std::vector<std::string> state_names;
  std::vector<std::string> action_names;
  std::vector<std::string> observation_names;
  double discount = 0.95;
  /// The start belief: one probability per state.
  std::vector<double> start;
  /// T: row a * |S| + s holds the successors s' of state s under action a,
  /// in increasing index order, each once.
  std::vector<std::vector<Outcome>> transitions;
  /// O: row a * |S| + s' holds the observations after action a into s'.
  std::vector<std::vector<Outcome>> observations;
  /// Asked once for each (a, s, s', o) the rows above make possible.
  RewardFunction reward;
};

struct TabularOptions {
  enum class Heuristic {
    mdp,   ///< the fully observed problem's value (see the header comment)
    zero,  ///< 0 everywhere
  };
  Heuristic heuristic = Heuristic::mdp;
  /// Steps of value iteration when the discount is 1 (ignored below 1).
  std::size_t mdp_horizon = 100;
  /// How far a row's sum may be from 1.
  double tolerance = 1e-5;
};

class TabularModel {
 public:
  using State = pomdp_file::State;
  using Action = pomdp_file::Action;
  using Observation = pomdp_file::Observation;

  /// Checks and compresses `definition`; throws abt::InvalidArgument naming
  /// the row, entry or value that is wrong.
  explicit TabularModel(TabularDefinition definition, TabularOptions options = {});

  // ---- the model concept ------------------------------------------------------

  double discount() const { return discount_; }

  State sample_initial_state(Rng& rng) const {
    const std::size_t k = sample(start_cdf_, 0, start_cdf_.size(), rng);
    return State{start_states_[k]};
  }

  bool is_terminal(const State& s) const { return terminal_[s.index] != 0; }

  std::span<const Action> actions(const State&) const { return action_list_; }

  Step<State, Observation> step(const State& s, const Action& a, Rng& rng) const {
    const std::size_t row = row_of(a.index, s.index);
    const std::size_t k = sample(t_cdf_, t_offset_[row], t_offset_[row + 1], rng);
    const std::uint32_t next = t_next_[k];
    const std::size_t orow = row_of(a.index, next);
    const std::size_t j = sample(o_cdf_, o_offset_[orow], o_offset_[orow + 1], rng);
    const double reward =
        r_varies_[row] != 0 ? r_values_[t_reward_[k] + (j - o_offset_[orow])] : r_expected_[row];
    return {State{next}, Observation{o_obs_[j]}, reward, terminal_[next] != 0};
  }

  double heuristic_value(const State& s) const { return heuristic_[s.index]; }

  RewardRange reward_range() const { return {reward_min_, reward_max_}; }

  /// O(o | s', a).
  double observation_likelihood(const State& next, const Action& a, const Observation& o) const {
    return observation_probability(a, next, o);
  }

  // ---- the tables ------------------------------------------------------------

  std::size_t state_count() const { return state_names_.size(); }
  std::size_t action_count() const { return action_names_.size(); }
  std::size_t observation_count() const { return observation_names_.size(); }

  const std::string& name(State s) const { return state_names_.at(s.index); }
  const std::string& name(Action a) const { return action_names_.at(a.index); }
  const std::string& name(Observation o) const { return observation_names_.at(o.index); }
  std::span<const std::string> state_names() const { return state_names_; }
  std::span<const std::string> action_names() const { return action_names_; }
  std::span<const std::string> observation_names() const { return observation_names_; }

  /// The element with that name, if there is one.
  std::optional<State> find_state(std::string_view n) const { return find<State>(state_names_, n); }
  std::optional<Action> find_action(std::string_view n) const {
    return find<Action>(action_names_, n);
  }
  std::optional<Observation> find_observation(std::string_view n) const {
    return find<Observation>(observation_names_, n);
  }

  /// The start belief, one probability per state.
  std::span<const double> start_belief() const { return start_; }

  /// T(. | s, a) as stored: increasing successor index, no zeros.
  std::vector<Outcome> transition_row(State s, Action a) const {
    check(s, a);
    return row_entries(t_next_, t_prob_, t_offset_, row_of(a.index, s.index));
  }
  /// O(. | s', a) as stored: increasing observation index, no zeros.
  std::vector<Outcome> observation_row(Action a, State next) const {
    check(next, a);
    return row_entries(o_obs_, o_prob_, o_offset_, row_of(a.index, next.index));
  }

  double transition_probability(State s, Action a, State next) const {
    check(s, a);
    const std::size_t row = row_of(a.index, s.index);
    const auto k = position(t_next_, t_offset_[row], t_offset_[row + 1], next.index);
    return k ? t_prob_[*k] : 0.0;
  }

  double observation_probability(Action a, State next, Observation o) const {
    check(next, a);
    const std::size_t row = row_of(a.index, next.index);
    const auto j = position(o_obs_, o_offset_[row], o_offset_[row + 1], o.index);
    return j ? o_prob_[*j] : 0.0;
  }

  /// R(s, a, s', o). Where (s', o) cannot follow (s, a) no reward is kept:
  /// this returns the row's one value if it has one, else 0.
  double reward(State s, Action a, State next, Observation o) const {
    check(s, a);
    const std::size_t row = row_of(a.index, s.index);
    if (r_varies_[row] == 0) return r_expected_[row];
    const auto k = position(t_next_, t_offset_[row], t_offset_[row + 1], next.index);
    if (!k) return 0.0;
    const std::size_t orow = row_of(a.index, next.index);
    const auto j = position(o_obs_, o_offset_[orow], o_offset_[orow + 1], o.index);
    return j ? r_values_[t_reward_[*k] + (*j - o_offset_[orow])] : 0.0;
  }

  /// R(s, a) = sum over s', o of T(s'|s,a) O(o|s',a) R(s,a,s',o).
  double expected_reward(State s, Action a) const {
    check(s, a);
    return r_expected_[row_of(a.index, s.index)];
  }

  /// Whether R(s, a, s', o) depends on s' or o (else it is expected_reward).
  bool reward_depends_on_outcome(State s, Action a) const {
    check(s, a);
    return r_varies_[row_of(a.index, s.index)] != 0;
  }

  /// Rows (start, T or O) whose sum was within the tolerance of 1 but not
  /// within 1e-12, and were renormalised.
  std::size_t renormalised_rows() const { return renormalised_rows_; }
  /// Whether the start belief was one of them.
  bool start_renormalised() const { return start_renormalised_; }

  /// Same tables (names, discount, start, T, O, R), hence the same problem;
  /// how the rows were repaired on the way in does not count.
  friend bool operator==(const TabularModel& x, const TabularModel& y) {
    return x.state_names_ == y.state_names_ && x.action_names_ == y.action_names_ &&
           x.observation_names_ == y.observation_names_ && x.discount_ == y.discount_ &&
           x.start_ == y.start_ && x.t_offset_ == y.t_offset_ && x.t_next_ == y.t_next_ &&
           x.t_prob_ == y.t_prob_ && x.o_offset_ == y.o_offset_ && x.o_obs_ == y.o_obs_ &&
           x.o_prob_ == y.o_prob_ && x.r_expected_ == y.r_expected_ && x.r_varies_ == y.r_varies_ &&
           x.t_reward_ == y.t_reward_ && x.r_values_ == y.r_values_;
  }

 private:
  std::size_t row_of(std::uint32_t a, std::uint32_t s) const {
    return static_cast<std::size_t>(a) * state_count() + s;
  }

  void check(State s, Action a) const {
    if (s.index >= state_count() || a.index >= action_count()) {
      detail::raise<InvalidArgument>(
          "abt::pomdp_file::TabularModel: state " + std::to_string(s.index) + " or action " +
          std::to_string(a.index) + " out of range (" + std::to_string(state_count()) +
          " states, " + std::to_string(action_count()) + " actions)");
    }
  }

  /// The index in [first, last) drawn with the probabilities the cumulative
  /// sums in `cdf` describe.
  static std::size_t sample(const std::vector<double>& cdf, std::size_t first, std::size_t last,
                            Rng& rng) {
    if (last - first == 1) return first;
    const double u = uniform01(rng) * cdf[last - 1];
    if (last - first <= 8) {
      for (std::size_t k = first; k + 1 < last; ++k) {
        if (u < cdf[k]) return k;
      }
      return last - 1;
    }
    const auto it = std::upper_bound(cdf.begin() + static_cast<std::ptrdiff_t>(first),
                                     cdf.begin() + static_cast<std::ptrdiff_t>(last - 1), u);
    return static_cast<std::size_t>(it - cdf.begin());
  }

  static std::optional<std::size_t> position(const std::vector<std::uint32_t>& index,
                                             std::size_t first, std::size_t last,
                                             std::uint32_t value) {
    const auto begin = index.begin() + static_cast<std::ptrdiff_t>(first);
    const auto end = index.begin() + static_cast<std::ptrdiff_t>(last);
    const auto it = std::lower_bound(begin, end, value);
    if (it == end || *it != value) return std::nullopt;
    return static_cast<std::size_t>(it - index.begin());
  }

  static std::vector<Outcome> row_entries(const std::vector<std::uint32_t>& index,
                                          const std::vector<double>& probability,
                                          const std::vector<std::size_t>& offset, std::size_t row) {
    std::vector<Outcome> out;
    for (std::size_t k = offset[row]; k < offset[row + 1]; ++k) {
      out.push_back({index[k], probability[k]});
    }
    return out;
  }

  template <class Id>
  static std::optional<Id> find(const std::vector<std::string>& names, std::string_view n) {
    const auto it = std::find(names.begin(), names.end(), n);
    if (it == names.end()) return std::nullopt;
    return Id{static_cast<std::uint32_t>(it - names.begin())};
  }

  void check_names(const std::vector<std::string>& names, std::string_view kind);
  /// `what()` names the row in messages; it is called only on an error.
  template <class Label>
  double check_row(std::vector<Outcome>& row, std::size_t limit, const Label& what);
  void compress_rows(std::vector<std::vector<Outcome>>& rows, std::size_t limit,
                     std::string_view table, std::vector<std::size_t>& offset,
                     std::vector<std::uint32_t>& index, std::vector<double>& probability,
                     std::vector<double>& cdf);
  std::string row_label(std::string_view table, std::size_t row) const;
  void build_rewards(const RewardFunction& reward);
  void find_terminals();
  void compute_heuristic(const TabularOptions& options);

  std::vector<std::string> state_names_;
  std::vector<std::string> action_names_;
  std::vector<std::string> observation_names_;
  std::vector<Action> action_list_;
  double discount_ = 0.95;
  double tolerance_ = 1e-5;

  std::vector<double> start_;
  std::vector<std::uint32_t> start_states_;
  std::vector<double> start_cdf_;

  // T, row a * |S| + s: entries [t_offset_[row], t_offset_[row + 1]).
  std::vector<std::size_t> t_offset_;
  std::vector<std::uint32_t> t_next_;
  std::vector<double> t_prob_;
  std::vector<double> t_cdf_;
  // O, row a * |S| + s'.
  std::vector<std::size_t> o_offset_;
  std::vector<std::uint32_t> o_obs_;
  std::vector<double> o_prob_;
  std::vector<double> o_cdf_;
  // R: per row (a, s) the expected reward; where the reward depends on
  // (s', o), t_reward_[k] of T entry k starts the rewards of the O row of
  // (a, s'_k) in r_values_, one per O entry.
  std::vector<double> r_expected_;
  std::vector<std::uint8_t> r_varies_;
  std::vector<std::size_t> t_reward_;
  std::vector<double> r_values_;
  double reward_min_ = 0.0;
  double reward_max_ = 0.0;

  std::vector<std::uint8_t> terminal_;
  std::vector<double> heuristic_;
  std::size_t renormalised_rows_ = 0;
  bool start_renormalised_ = false;
};

// ---- construction ---------------------------------------------------------------

inline TabularModel::TabularModel(TabularDefinition definition, TabularOptions options)
    : state_names_(std::move(definition.state_names)),
      action_names_(std::move(definition.action_names)),
      observation_names_(std::move(definition.observation_names)),
      discount_(definition.discount),
      tolerance_(options.tolerance) {
  const std::string who = "abt::pomdp_file::TabularModel: ";
  if (!(options.tolerance >= 0.0 && options.tolerance < 0.5)) {
    detail::raise<InvalidArgument>(who + "tolerance must be in [0, 0.5), got " +
                                   std::to_string(options.tolerance));
  }
  check_names(state_names_, "state");
  check_names(action_names_, "action");
  check_names(observation_names_, "observation");
  const std::size_t S = state_count();
  const std::size_t A = action_count();
  if (!(discount_ > 0.0 && discount_ <= 1.0)) {
    detail::raise<InvalidArgument>(who + "the discount must be in (0, 1], got " +
                                   std::to_string(discount_));
  }
  if (definition.start.size() != S) {
    detail::raise<InvalidArgument>(who + "the start belief has " +
                                   std::to_string(definition.start.size()) + " probabilities for " +
                                   std::to_string(S) + " states");
  }
  if (definition.transitions.size() != A * S || definition.observations.size() != A * S) {
    detail::raise<InvalidArgument>(who + "expected " + std::to_string(A * S) +
                                   " transition and observation rows (" + std::to_string(A) +
                                   " actions x " + std::to_string(S) + " states), got " +
                                   std::to_string(definition.transitions.size()) + " and " +
                                   std::to_string(definition.observations.size()));
  }
  if (!definition.reward) detail::raise<InvalidArgument>(who + "no reward function");
  for (std::uint32_t a = 0; a < A; ++a) action_list_.push_back(Action{a});

  // The start belief, as a row over states.
  std::vector<Outcome> start_row;
  for (std::size_t s = 0; s < S; ++s) {
    const double p = definition.start[s];
    if (p != 0.0 || !std::isfinite(p)) start_row.push_back({static_cast<std::uint32_t>(s), p});
  }
  const std::size_t before = renormalised_rows_;
  check_row(start_row, S, [] { return "the start belief"; });
  start_renormalised_ = renormalised_rows_ != before;
  start_.assign(S, 0.0);
  double sum = 0.0;
  for (const Outcome& e : start_row) {
    start_[e.index] = e.probability;
    start_states_.push_back(e.index);
    sum += e.probability;
    start_cdf_.push_back(sum);
  }

  compress_rows(definition.transitions, S, "T", t_offset_, t_next_, t_prob_, t_cdf_);
  compress_rows(definition.observations, observation_count(), "O", o_offset_, o_obs_, o_prob_,
                o_cdf_);
  build_rewards(definition.reward);
  find_terminals();
  compute_heuristic(options);
}

inline void TabularModel::check_names(const std::vector<std::string>& names,
                                      std::string_view kind) {
  const std::string who = "abt::pomdp_file::TabularModel: ";
  if (names.empty()) {
    detail::raise<InvalidArgument>(who + "no " + std::string(kind) +
                                   "s: there must be at least one");
  }
  if (names.size() > std::numeric_limits<std::uint32_t>::max()) {
    detail::raise<InvalidArgument>(who + "too many " + std::string(kind) + "s (" +
                                   std::to_string(names.size()) + ")");
  }
  std::unordered_map<std::string_view, std::size_t> seen;
  seen.reserve(names.size());
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i].empty()) {
      detail::raise<InvalidArgument>(who + std::string(kind) + " " + std::to_string(i) +
                                     " has an empty name");
    }
    const auto [it, inserted] = seen.emplace(names[i], i);
    if (!inserted) {
      detail::raise<InvalidArgument>(who + std::string(kind) + "s " + std::to_string(it->second) +
                                     " and " + std::to_string(i) + " share the name '" + names[i] +
                                     "'");
    }
  }
}

inline std::string TabularModel::row_label(std::string_view table, std::size_t row) const {
  const std::size_t S = state_count();
  const std::string& action = action_names_[row / S];
  const std::string& state = state_names_[row % S];
  if (table == "T") return "T(. | " + state + ", " + action + ")";
  return "O(. | " + state + ", " + action + ")";
}

/// Checks one row (indices ascending below `limit`, probabilities finite in
/// [0, 1], sum 1 within the tolerance), drops zeros, renormalises a row off
/// by more than 1e-12; returns its sum.
template <class Label>
double TabularModel::check_row(std::vector<Outcome>& row, std::size_t limit, const Label& what) {
  constexpr const char* who = "abt::pomdp_file::TabularModel: ";  // no allocation per row
  double sum = 0.0;
  for (std::size_t k = 0; k < row.size(); ++k) {
    const Outcome& e = row[k];
    if (e.index >= limit) {
      detail::raise<InvalidArgument>(who + std::string(what()) + ": index " +
                                     std::to_string(e.index) + " is out of range (" +
                                     std::to_string(limit) + ")");
    }
    if (k > 0 && e.index <= row[k - 1].index) {
      detail::raise<InvalidArgument>(
          who + std::string(what()) + ": indices must be increasing and distinct, got " +
          std::to_string(row[k - 1].index) + " then " + std::to_string(e.index));
    }
    if (!(e.probability >= 0.0 && e.probability <= 1.0)) {
      detail::raise<InvalidArgument>(who + std::string(what()) + ": probability " +
                                     std::to_string(e.probability) + " at index " +
                                     std::to_string(e.index) + " is not in [0, 1]");
    }
    sum += e.probability;
  }
  if (!(std::abs(sum - 1.0) <= tolerance_)) {
    detail::raise<InvalidArgument>(who + std::string(what()) + " sums to " + std::to_string(sum) +
                                   ", not 1 (within " + std::to_string(tolerance_) + ")");
  }
  std::erase_if(row, [](const Outcome& e) { return e.probability == 0.0; });
  if (std::abs(sum - 1.0) > 1e-12) {
    for (Outcome& e : row) e.probability /= sum;
    ++renormalised_rows_;
    sum = 0.0;
    for (const Outcome& e : row) sum += e.probability;
  }
  return sum;
}

inline void TabularModel::compress_rows(std::vector<std::vector<Outcome>>& rows, std::size_t limit,
                                        std::string_view table, std::vector<std::size_t>& offset,
                                        std::vector<std::uint32_t>& index,
                                        std::vector<double>& probability,
                                        std::vector<double>& cdf) {
  std::size_t entries = 0;
  for (const auto& row : rows) entries += row.size();
  offset.reserve(rows.size() + 1);
  index.reserve(entries);
  probability.reserve(entries);
  cdf.reserve(entries);
  offset.push_back(0);
  for (std::size_t r = 0; r < rows.size(); ++r) {
    std::vector<Outcome>& row = rows[r];
    check_row(row, limit, [&] { return row_label(table, r); });
    double sum = 0.0;
    for (const Outcome& e : row) {
      index.push_back(e.index);
      probability.push_back(e.probability);
      sum += e.probability;
      cdf.push_back(sum);
    }
    offset.push_back(index.size());
    std::vector<Outcome>().swap(row);  // free as we go: large files hold two copies otherwise
  }
}

inline void TabularModel::build_rewards(const RewardFunction& reward) {
  const std::size_t S = state_count();
  const std::size_t A = action_count();
  r_expected_.assign(A * S, 0.0);
  r_varies_.assign(A * S, 0);
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  std::vector<double> values;
  for (std::size_t row = 0; row < A * S; ++row) {
    const auto a = static_cast<std::uint32_t>(row / S);
    const auto s = static_cast<std::uint32_t>(row % S);
    values.clear();
    double expected = 0.0;
    for (std::size_t k = t_offset_[row]; k < t_offset_[row + 1]; ++k) {
      const std::uint32_t next = t_next_[k];
      const std::size_t orow = row_of(a, next);
      for (std::size_t j = o_offset_[orow]; j < o_offset_[orow + 1]; ++j) {
        const double r = reward(a, s, next, o_obs_[j]);
        if (!std::isfinite(r)) {
          detail::raise<InvalidArgument>("abt::pomdp_file::TabularModel: R(" + state_names_[s] +
                                         ", " + action_names_[a] + ", " + state_names_[next] +
                                         ", " + observation_names_[o_obs_[j]] + ") is " +
                                         std::to_string(r) + ", not a finite number");
        }
        values.push_back(r);
        expected += t_prob_[k] * o_prob_[j] * r;
        lo = std::min(lo, r);
        hi = std::max(hi, r);
      }
    }
    const bool varies =
        std::any_of(values.begin(), values.end(), [&](double r) { return r != values.front(); });
    if (!varies) {
      r_expected_[row] = values.front();
      continue;
    }
    if (t_reward_.empty()) t_reward_.assign(t_next_.size(), 0);
    r_varies_[row] = 1;
    r_expected_[row] = expected;
    std::size_t at = 0;
    for (std::size_t k = t_offset_[row]; k < t_offset_[row + 1]; ++k) {
      t_reward_[k] = r_values_.size();
      const std::size_t orow = row_of(a, t_next_[k]);
      const std::size_t n = o_offset_[orow + 1] - o_offset_[orow];
      r_values_.insert(r_values_.end(), values.begin() + static_cast<std::ptrdiff_t>(at),
                       values.begin() + static_cast<std::ptrdiff_t>(at + n));
      at += n;
    }
  }
  reward_min_ = lo;
  reward_max_ = hi;
}

inline void TabularModel::find_terminals() {
  const std::size_t S = state_count();
  terminal_.assign(S, 1);
  for (std::size_t a = 0; a < action_count(); ++a) {
    for (std::size_t s = 0; s < S; ++s) {
      const std::size_t row = a * S + s;
      const bool stays = t_offset_[row + 1] - t_offset_[row] == 1 && t_next_[t_offset_[row]] == s;
      if (!stays || r_varies_[row] != 0 || r_expected_[row] != 0.0) terminal_[s] = 0;
    }
  }
}

inline void TabularModel::compute_heuristic(const TabularOptions& options) {
  const std::size_t S = state_count();
  heuristic_.assign(S, 0.0);
  if (options.heuristic == TabularOptions::Heuristic::zero) return;
  const bool discounted = discount_ < 1.0;
  // At most 1e9 entry visits (about a second), whatever the file asks.
  const std::size_t work_per_sweep = t_next_.size() + state_count() * action_count();
  const std::size_t affordable = std::max<std::size_t>(1, 1'000'000'000 / work_per_sweep);
  const std::size_t sweeps = std::min(discounted ? 100'000 : options.mdp_horizon, affordable);
  std::vector<double> next(S, 0.0);
  for (std::size_t sweep = 0; sweep < sweeps; ++sweep) {
    double change = 0.0;
    double largest = 0.0;
    for (std::size_t s = 0; s < S; ++s) {
      if (terminal_[s] != 0) continue;
      double best = -std::numeric_limits<double>::infinity();
      for (std::size_t a = 0; a < action_count(); ++a) {
        const std::size_t row = a * S + s;
        double future = 0.0;
        for (std::size_t k = t_offset_[row]; k < t_offset_[row + 1]; ++k) {
          future += t_prob_[k] * heuristic_[t_next_[k]];
        }
        best = std::max(best, r_expected_[row] + discount_ * future);
      }
      next[s] = best;
      change = std::max(change, std::abs(best - heuristic_[s]));
      largest = std::max(largest, std::abs(best));
    }
    heuristic_.swap(next);
    if (discounted && change <= 1e-9 * std::max(1.0, largest)) break;
  }
}

}  // namespace abt::pomdp_file

template <>
struct std::hash<abt::pomdp_file::State> {
  std::size_t operator()(const abt::pomdp_file::State& s) const noexcept { return s.index; }
};
template <>
struct std::hash<abt::pomdp_file::Action> {
  std::size_t operator()(const abt::pomdp_file::Action& a) const noexcept { return a.index; }
};
template <>
struct std::hash<abt::pomdp_file::Observation> {
  std::size_t operator()(const abt::pomdp_file::Observation& o) const noexcept { return o.index; }
};

static_assert(abt::check_model<abt::pomdp_file::TabularModel>());
static_assert(abt::HasHeuristic<abt::pomdp_file::TabularModel>);
static_assert(abt::HasObservationLikelihood<abt::pomdp_file::TabularModel>);
static_assert(abt::HasRewardRange<abt::pomdp_file::TabularModel>);
