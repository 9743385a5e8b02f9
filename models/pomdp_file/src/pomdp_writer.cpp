// Writes a TabularModel in Cassandra's format, exactly enough that the
// reader gives back an equal model: shortest round-trip numbers, every
// stored T and O entry, and R where it is kept.
#include <algorithm>
#include <ostream>
#include <span>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "abt/pomdp_file/write.hpp"
#include "pomdp_syntax.hpp"

namespace abt::pomdp_file {

namespace {

/// Whether a kind of element can be written by name (else by index).
bool writable_names(std::span<const std::string> names) {
  return std::all_of(names.begin(), names.end(),
                     [](const std::string& n) { return syntax::is_identifier(n); });
}

using syntax::shortest;

class Writer {
 public:
  Writer(std::ostream& out, const TabularModel& model)
      : out_(out),
        model_(model),
        state_names_(writable_names(model.state_names())),
        action_names_(writable_names(model.action_names())),
        observation_names_(writable_names(model.observation_names())) {}

  void write() {
    out_ << "# Written by abt::pomdp_file::write_pomdp: " << model_.state_count() << " states, "
         << model_.action_count() << " actions, " << model_.observation_count()
         << " observations.\n";
    out_ << "discount: " << shortest(model_.discount()) << '\n';
    out_ << "values: reward\n";
    declare("states", model_.state_names(), state_names_);
    declare("actions", model_.action_names(), action_names_);
    declare("observations", model_.observation_names(), observation_names_);
    out_ << "start:";
    for (const double p : model_.start_belief()) out_ << ' ' << shortest(p);
    out_ << "\n\n";

    const auto S = static_cast<std::uint32_t>(model_.state_count());
    const auto A = static_cast<std::uint32_t>(model_.action_count());
    for (std::uint32_t a = 0; a < A; ++a) {
      for (std::uint32_t s = 0; s < S; ++s) {
        for (const Outcome& e : model_.transition_row(State{s}, Action{a})) {
          out_ << "T: " << action(a) << " : " << state(s) << " : " << state(e.index) << ' '
               << shortest(e.probability) << '\n';
        }
      }
    }
    out_ << '\n';
    for (std::uint32_t a = 0; a < A; ++a) {
      for (std::uint32_t s = 0; s < S; ++s) {
        for (const Outcome& e : model_.observation_row(Action{a}, State{s})) {
          out_ << "O: " << action(a) << " : " << state(s) << " : " << observation(e.index) << ' '
               << shortest(e.probability) << '\n';
        }
      }
    }
    out_ << '\n';
    for (std::uint32_t a = 0; a < A; ++a) {
      for (std::uint32_t s = 0; s < S; ++s) write_rewards(Action{a}, State{s});
    }
  }

 private:
  void declare(std::string_view word, std::span<const std::string> names, bool by_name) {
    out_ << word << ':';
    if (by_name) {
      for (const std::string& n : names) out_ << ' ' << n;
    } else {
      out_ << ' ' << names.size();
    }
    out_ << '\n';
  }

  void write_rewards(Action a, State s) {
    if (!model_.reward_depends_on_outcome(s, a)) {
      const double r = model_.expected_reward(s, a);
      if (r != 0.0) {
        out_ << "R: " << action(a.index) << " : " << state(s.index) << " : * : * " << shortest(r)
             << '\n';
      }
      return;
    }
    // Where the reward depends on (s', o): the row's most frequent value for
    // all of them, then the pairs that can occur with another value.
    std::vector<double> values;
    for (const Outcome& t : model_.transition_row(s, a)) {
      for (const Outcome& o : model_.observation_row(a, State{t.index})) {
        values.push_back(model_.reward(s, a, State{t.index}, Observation{o.index}));
      }
    }
    const double common = most_frequent(values);
    if (common != 0.0) {
      out_ << "R: " << action(a.index) << " : " << state(s.index) << " : * : * " << shortest(common)
           << '\n';
    }
    for (const Outcome& t : model_.transition_row(s, a)) {
      for (const Outcome& o : model_.observation_row(a, State{t.index})) {
        const double r = model_.reward(s, a, State{t.index}, Observation{o.index});
        if (r == common) continue;
        out_ << "R: " << action(a.index) << " : " << state(s.index) << " : " << state(t.index)
             << " : " << observation(o.index) << ' ' << shortest(r) << '\n';
      }
    }
  }

  /// The value that occurs most often (the smallest of those, for a tie).
  static double most_frequent(std::vector<double> values) {
    std::sort(values.begin(), values.end());
    double best = values.front();
    std::size_t best_count = 0;
    for (std::size_t i = 0; i < values.size();) {
      std::size_t j = i;
      while (j < values.size() && values[j] == values[i]) ++j;
      if (j - i > best_count) {
        best = values[i];
        best_count = j - i;
      }
      i = j;
    }
    return best;
  }

  std::string state(std::uint32_t i) const {
    return state_names_ ? model_.state_names()[i] : std::to_string(i);
  }
  std::string action(std::uint32_t i) const {
    return action_names_ ? model_.action_names()[i] : std::to_string(i);
  }
  std::string observation(std::uint32_t i) const {
    return observation_names_ ? model_.observation_names()[i] : std::to_string(i);
  }

  std::ostream& out_;
  const TabularModel& model_;
  bool state_names_;
  bool action_names_;
  bool observation_names_;
};

}  // namespace

void write_pomdp(std::ostream& out, const TabularModel& model) { Writer(out, model).write(); }

std::string to_pomdp_text(const TabularModel& model) {
  std::ostringstream out;
  write_pomdp(out, model);
  return out.str();
}

}  // namespace abt::pomdp_file
