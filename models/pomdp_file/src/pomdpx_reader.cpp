// Reading APPL's POMDPX format (docs/POMDP_FILES.md) into a TabularModel.
//
// A POMDPX file describes a factored model; the reader flattens it into one discrete POMDP:
// - A state is one value of every state variable. States are numbered in mixed radix with the
//   FIRST declared variable most significant, index = ((v0 * n1 + v1) * n2 + v2) ..., the order
//   APPL and DESPOT number joint states in. A state's name joins its values with '_' (with one
//   state variable the names are its value names as they are).
// - Actions: the same over the action variables.
// - Observations: the same over the observation variables followed by the fully observed
//   (fullyObs="true") state variables, whose next value the agent sees; so the flattened POMDP
//   sees what the MOMDP sees after every step. (A MOMDP also sees the first value of a fully
//   observed variable; the flattened POMDP does not, and a warning says so when that value is
//   uncertain.) With neither there is one observation, "none".
// - T(s' | s, a) is the product of the next-state variables' tables, O(o | s', a) the product of
//   the observation variables' tables, the start belief the product of the <InitialStateBelief>
//   tables, and R(s, a, s', o) the sum of every reward <Func>.
// Only type="TBL" tables are read; decision diagrams (type="DD") are refused.
//
// Table semantics (APPL's): an <Instance> gives one token per parent, then one for the child
// (none for the child of a reward <Func>). A value name (or its index) fixes that variable, '*'
// stands for every value with the same number, and '-' enumerates the variable's values in the
// table, row-major with the last '-' fastest. A <ProbTable> may instead be "uniform" (1 / the
// child's size everywhere it writes) or "identity" ('-' for the child and for one parent of as
// many values). Entries are applied in file order, so later ones overwrite earlier ones; what no
// entry sets is 0.
#include <pugixml.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <unordered_map>
#include <utility>
#include <vector>

#include "abt/pomdp_file/read.hpp"

namespace abt::pomdp_file {

namespace {

using Index = std::uint32_t;

constexpr std::string_view kBlanks = " \t\r\n";
constexpr std::size_t kMaxIndex = std::numeric_limits<Index>::max();

/// The blank-separated words of `text` (owned: the text is often a temporary).
std::vector<std::string> split(std::string_view text) {
  std::vector<std::string> out;
  std::size_t i = text.find_first_not_of(kBlanks);
  while (i != std::string_view::npos) {
    const std::size_t j = text.find_first_of(kBlanks, i);
    out.emplace_back(text.substr(i, j == std::string_view::npos ? j : j - i));
    if (j == std::string_view::npos) break;
    i = text.find_first_not_of(kBlanks, j);
  }
  return out;
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  return out;
}

/// a * b, or nothing when it overflows.
std::optional<std::size_t> times(std::size_t a, std::size_t b) {
  if (b != 0 && a > std::numeric_limits<std::size_t>::max() / b) return std::nullopt;
  return a * b;
}

std::optional<double> parse_number(std::string_view token) {
  std::string_view digits = token;
  if (digits.size() > 1 && digits.front() == '+') digits.remove_prefix(1);  // atof takes it
  double value = 0.0;
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (error != std::errc() || end != digits.data() + digits.size()) return std::nullopt;
  return value;
}

std::optional<std::size_t> parse_count(std::string_view token) {
  std::size_t value = 0;
  const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (error != std::errc() || end != token.data() + token.size()) return std::nullopt;
  return value;
}

std::string number_text(double x) {
  char buffer[32];
  const auto [end, error] = std::to_chars(buffer, buffer + sizeof buffer, x);
  return error == std::errc() ? std::string(buffer, end) : std::to_string(x);
}

/// Byte offsets to 1-based line and column.
class Locator {
 public:
  explicit Locator(std::string_view text) {
    line_starts_.push_back(0);
    for (std::size_t i = 0; i < text.size(); ++i) {
      if (text[i] == '\n') line_starts_.push_back(i + 1);
    }
  }

  std::pair<std::size_t, std::size_t> at(std::size_t offset) const {
    const auto it = std::upper_bound(line_starts_.begin(), line_starts_.end(), offset);
    const auto line = static_cast<std::size_t>(it - line_starts_.begin());
    return {line, offset - *(it - 1) + 1};
  }

 private:
  std::vector<std::size_t> line_starts_;
};

enum class Role { state, action, observation, reward };
/// Which time slice a state variable's name denotes (vnamePrev or vnameCurr).
enum class Slice { none, prev, curr };

/// A variable as one table's argument.
struct Ref {
  Role role = Role::state;
  Slice slice = Slice::none;
  std::size_t var = 0;
};

struct Variable {
  std::string name;       ///< vname, or vnameCurr for a state variable
  std::string prev_name;  ///< vnamePrev, for a state variable
  bool fully_observed = false;
  std::vector<std::string> values;
  std::unordered_map<std::string, Index> lookup;
  pugi::xml_node node;
};

/// One <CondProb> or <Func>, as a dense table over its arguments.
struct Factor {
  pugi::xml_node node;
  std::vector<Ref> scope;  ///< the parents in their order, then (for a CondProb) the child
  std::vector<std::size_t> sizes;
  std::vector<std::size_t> strides;  ///< row-major: the last argument (the child) fastest
  std::vector<double> table;
  bool conditional = true;  ///< a CondProb, whose last argument is the child
  // The nonzero entries of each block (one block per assignment of the parents), so that
  // enumerating a product visits only what is possible.
  std::vector<std::size_t> nz_offset;
  std::vector<Index> nz_value;
  std::vector<double> nz_prob;
};

/// The value of every variable at one (a, s, s', o).
struct Values {
  std::vector<Index> action, prev, curr, obs;

  std::vector<Index>& of(Role role, Slice slice) {
    if (role == Role::action) return action;
    if (role == Role::observation) return obs;
    return slice == Slice::curr ? curr : prev;
  }
  Index get(const Ref& r) const {
    if (r.role == Role::action) return action[r.var];
    if (r.role == Role::observation) return obs[r.var];
    return r.slice == Slice::curr ? curr[r.var] : prev[r.var];
  }
};

void decode(std::size_t flat, const std::vector<std::size_t>& sizes, std::vector<Index>& out) {
  out.resize(sizes.size());
  for (std::size_t k = sizes.size(); k-- > 0;) {
    out[k] = static_cast<Index>(flat % sizes[k]);
    flat /= sizes[k];
  }
}

/// The next joint value after `digits` in the same mixed radix (last digit fastest).
void increment(std::vector<Index>& digits, const std::vector<std::size_t>& sizes) {
  for (std::size_t k = digits.size(); k-- > 0;) {
    if (++digits[k] < sizes[k]) return;
    digits[k] = 0;
  }
}

std::size_t table_index(const Factor& f, const Values& values) {
  std::size_t index = 0;
  for (std::size_t i = 0; i < f.scope.size(); ++i) index += values.get(f.scope[i]) * f.strides[i];
  return index;
}

/// The joint distribution of a group of variables (the next state, the observation, the start
/// state) as the product of one table per variable, enumerated depth-first in flattened order
/// so that the outcomes come out in increasing index. A table may also depend on other
/// variables of the group; it is then multiplied in at the depth where all of them are set.
class Product {
 public:
  /// `factors[k]` is the table of the group's variable k; the group is the variables of `role`
  /// (and `slice`), of `sizes`.
  Product(const std::vector<const Factor*>& factors, Role role, Slice slice,
          std::vector<std::size_t> sizes)
      : role_(role), slice_(slice), sizes_(std::move(sizes)), checks_(sizes_.size()) {
    for (std::size_t k = 0; k < factors.size(); ++k) {
      Part part;
      part.factor = factors[k];
      part.level = k;
      const Factor& f = *factors[k];
      for (std::size_t i = 0; i + 1 < f.scope.size(); ++i) {
        const Ref& r = f.scope[i];
        if (inner(r)) {
          part.inner.push_back({r, f.strides[i]});
          part.level = std::max(part.level, r.var);
        } else {
          part.fixed.push_back({r, f.strides[i]});
        }
      }
      parts_.push_back(std::move(part));
    }
    for (std::size_t k = 0; k < parts_.size(); ++k) {
      if (parts_[k].level != k) checks_[parts_[k].level].push_back(k);
    }
  }

  /// Appends every joint value with nonzero probability, given the variables outside the group.
  void enumerate(Values& values, std::vector<Outcome>& out) {
    for (Part& part : parts_) {
      part.base = 0;
      for (const Term& t : part.fixed) part.base += values.get(t.ref) * t.stride;
    }
    std::vector<Index>& group = values.of(role_, slice_);
    group.assign(sizes_.size(), 0);
    descend(0, 0, 1.0, values, group, out);
  }

 private:
  struct Term {
    Ref ref;
    std::size_t stride = 0;
  };
  struct Part {
    const Factor* factor = nullptr;
    std::vector<Term> fixed;  ///< arguments outside the group
    std::vector<Term> inner;  ///< parents inside the group
    std::size_t level = 0;    ///< the depth at which all its arguments are set
    std::size_t base = 0;     ///< the fixed arguments' share of the index, for this call
  };

  bool inner(const Ref& r) const {
    return r.role == role_ && (role_ != Role::state || r.slice == slice_);
  }

  /// The index into part k's table of its parents' values, with the child at 0.
  std::size_t block_start(const Part& part, const std::vector<Index>& group) const {
    std::size_t index = part.base;
    for (const Term& t : part.inner) index += group[t.ref.var] * t.stride;
    return index;
  }

  void descend(std::size_t depth, std::size_t flat, double p, Values& values,
               std::vector<Index>& group, std::vector<Outcome>& out) {
    if (depth == sizes_.size()) {
      out.push_back({static_cast<Index>(flat), p});
      return;
    }
    const std::size_t n = sizes_[depth];
    const auto visit = [&](Index v, double q) {
      group[depth] = v;
      double r = p * q;
      for (const std::size_t k : checks_[depth]) {
        const Part& other = parts_[k];
        r *= other.factor->table[block_start(other, group) + group[k]];
        if (r == 0.0) return;
      }
      if (r != 0.0) descend(depth + 1, flat * n + v, r, values, group, out);
    };
    const Part& own = parts_[depth];
    if (own.level == depth) {
      const Factor& f = *own.factor;
      const std::size_t block = block_start(own, group) / n;
      for (std::size_t k = f.nz_offset[block]; k < f.nz_offset[block + 1]; ++k) {
        visit(f.nz_value[k], f.nz_prob[k]);
      }
    } else {
      for (std::size_t v = 0; v < n; ++v) visit(static_cast<Index>(v), 1.0);
    }
  }

  Role role_;
  Slice slice_;
  std::vector<std::size_t> sizes_;
  std::vector<Part> parts_;
  std::vector<std::vector<std::size_t>> checks_;  ///< per depth: other parts complete there
};

/// R(a, s, s', o): the sum of the reward tables.
struct RewardContext {
  std::vector<Factor> funcs;
  std::vector<std::size_t> action_sizes, state_sizes, obs_sizes;
  std::size_t observed_state_size = 1;  ///< the fully observed part of an observation
  Values values;
  // The model asks row by row, so the last arguments' values are kept rather than decoded again.
  Index last_a = kNone, last_s = kNone, last_next = kNone, last_o = kNone;
  static constexpr Index kNone = std::numeric_limits<Index>::max();

  double operator()(Index a, Index s, Index next, Index o) {
    if (a != last_a) decode(last_a = a, action_sizes, values.action);
    if (s != last_s) decode(last_s = s, state_sizes, values.prev);
    if (next != last_next) decode(last_next = next, state_sizes, values.curr);
    if (o != last_o) decode((last_o = o) / observed_state_size, obs_sizes, values.obs);
    double sum = 0.0;
    for (const Factor& f : funcs) sum += f.table[table_index(f, values)];
    return sum;
  }
};

enum class Section { belief, transition, observation, reward };

std::string_view section_name(Section section) {
  switch (section) {
    case Section::belief:
      return "InitialStateBelief";
    case Section::transition:
      return "StateTransitionFunction";
    case Section::observation:
      return "ObsFunction";
    case Section::reward:
      return "RewardFunction";
  }
  return "";
}

class Reader {
 public:
  Reader(std::string_view text, std::string_view source, const ReadOptions& options)
      : text_(text), file_(source), options_(options), locator_(text) {}

  LoadedModel run() {
    const double tolerance = options_.model.tolerance;
    if (!(tolerance >= 0.0 && tolerance < 0.5)) {
      detail::raise<InvalidArgument>(
          "abt::pomdp_file::parse_pomdpx: TabularOptions::tolerance must be in [0, 0.5), got " +
          std::to_string(tolerance));
    }
    parse_xml();
    read_sections();
    read_discount();
    read_variables();
    check_sizes();
    read_functions();
    return build();
  }

 private:
  // ---- locations and errors ------------------------------------------------------

  std::pair<std::size_t, std::size_t> where(pugi::xml_node node) const {
    if (!node) return {0, 0};
    const std::ptrdiff_t at = node.offset_debug();
    if (at < 0 || static_cast<std::size_t>(at) > text_.size()) return {0, 0};
    auto offset = static_cast<std::size_t>(at);
    // An element's offset is its name's; point at its '<'.
    if (node.type() == pugi::node_element && offset > 0 && text_[offset - 1] == '<') --offset;
    return locator_.at(offset);
  }

  std::string line_of(pugi::xml_node node) const { return std::to_string(where(node).first); }

  [[noreturn]] void fail(pugi::xml_node node, const std::string& message) const {
    const auto [line, column] = where(node);
    throw ParseError(file_, line, column, message);
  }

  void warn(pugi::xml_node node, std::string message) {
    const auto [line, column] = where(node);
    warnings_.push_back(Warning{file_, line, column, std::move(message)});
  }

  /// An element's text: its text and CDATA children, joined by blanks.
  static std::string text_of(pugi::xml_node node) {
    std::string out;
    for (const pugi::xml_node child : node.children()) {
      if (child.type() == pugi::node_pcdata || child.type() == pugi::node_cdata) {
        out += child.value();
        out += ' ';
      }
    }
    return out;
  }

  /// The one child element `name` of `node`, failing when there is none or several.
  pugi::xml_node only_child(pugi::xml_node node, const char* name) const {
    const pugi::xml_node child = node.child(name);
    if (!child) {
      fail(node, "<" + std::string(node.name()) + "> needs a <" + name + ">");
    }
    if (const pugi::xml_node again = child.next_sibling(name)) {
      fail(again, "<" + std::string(node.name()) + "> has a second <" + name +
                      "> (the first is on line " + line_of(child) + ")");
    }
    return child;
  }

  // ---- the document --------------------------------------------------------------

  void parse_xml() {
    // Offsets are only meaningful in the bytes as given, so the text is read as UTF-8 and never
    // converted: ASCII files, and Latin-1 ones such as APPL's, keep their bytes as they are.
    const auto byte = [&](std::size_t i) {
      return i < text_.size() ? static_cast<unsigned char>(text_[i]) : 0x20u;
    };
    if ((byte(0) == 0xFE && byte(1) == 0xFF) || (byte(0) == 0xFF && byte(1) == 0xFE) ||
        (!text_.empty() && (byte(0) == 0 || byte(1) == 0))) {
      throw ParseError(file_, 1, 1,
                       "the file looks like UTF-16 or UTF-32, which this reader does not "
                       "take: convert it to UTF-8");
    }
    const pugi::xml_parse_result result =
        document_.load_buffer(text_.data(), text_.size(), pugi::parse_default, pugi::encoding_utf8);
    if (!result) {
      const auto offset = std::min(
          static_cast<std::size_t>(std::max<std::ptrdiff_t>(result.offset, 0)), text_.size());
      const auto [line, column] = locator_.at(offset);
      throw ParseError(file_, line, column, std::string("malformed XML: ") + result.description());
    }
    root_ = document_.document_element();
    if (std::string_view(root_.name()) != "pomdpx") {
      fail(root_, "the root element is <" + std::string(root_.name()) + ">, expected <pomdpx>");
    }
  }

  void read_sections() {
    for (const pugi::xml_node child : root_.children()) {
      if (child.type() != pugi::node_element) continue;
      const std::string_view name = child.name();
      if (name == "Description") continue;
      if (name == "Discount" || name == "Variable") {
        pugi::xml_node& slot = name == "Discount" ? discount_node_ : variable_node_;
        if (slot) {
          fail(child,
               "a second <" + std::string(name) + "> (the first is on line " + line_of(slot) + ")");
        }
        slot = child;
        continue;
      }
      bool known = false;
      for (const Section s :
           {Section::belief, Section::transition, Section::observation, Section::reward}) {
        if (name == section_name(s)) {
          sections_[static_cast<std::size_t>(s)].push_back(child);
          known = true;
        }
      }
      if (!known)
        warn(child, "ignored <" + std::string(name) + ">, which this reader does not use");
    }
    if (!discount_node_) fail(root_, "missing <Discount>: a POMDPX file needs one");
    if (!variable_node_) fail(root_, "missing <Variable>: a POMDPX file needs one");
  }

  void read_discount() {
    const auto tokens = split(text_of(discount_node_));
    const std::optional<double> value = tokens.size() == 1 ? parse_number(tokens[0]) : std::nullopt;
    if (!value || !(*value > 0.0 && *value <= 1.0)) {
      fail(discount_node_, "<Discount> must be one number in (0, 1], got '" +
                               text_of(discount_node_).substr(0, 40) + "'");
    }
    discount_ = *value;
  }

  // ---- variables -------------------------------------------------------------------

  void add_name(const std::string& name, Ref ref, pugi::xml_node node, const char* attribute) {
    if (name.empty() || name.find_first_of(kBlanks) != std::string::npos || name == "null" ||
        name == "*" || name == "-") {
      fail(node, std::string("the ") + attribute + " '" + name +
                     "' is not a usable variable name (empty, with blanks, or null, * or -)");
    }
    const auto [it, inserted] = names_.emplace(name, ref);
    if (!inserted) {
      fail(node, "the variable name '" + name + "' is declared twice (the first is on line " +
                     line_of(variable_of(it->second).node) + ")");
    }
  }

  const Variable& variable_of(const Ref& r) const {
    switch (r.role) {
      case Role::state:
        return states_[r.var];
      case Role::action:
        return actions_[r.var];
      case Role::observation:
        return observations_[r.var];
      case Role::reward:
        return rewards_[r.var];
    }
    return states_[r.var];
  }

  /// The name a table uses for `r` (vnamePrev or vnameCurr for a state variable).
  std::string name_of(const Ref& r) const {
    const Variable& v = variable_of(r);
    return r.role == Role::state && r.slice == Slice::prev ? v.prev_name : v.name;
  }

  std::string attribute(pugi::xml_node node, const char* name) const {
    const pugi::xml_attribute a = node.attribute(name);
    if (!a) fail(node, "<" + std::string(node.name()) + "> needs the attribute " + name);
    return a.value();
  }

  /// A variable's values, from <ValueEnum> or <NumValues> (named prefix0, prefix1, ... as APPL
  /// names them); at most `limit` of them, checked before they are made.
  void read_values(Variable& v, const char* prefix, std::size_t limit, const char* limit_name) {
    const pugi::xml_node list = v.node.child("ValueEnum");
    const pugi::xml_node count = v.node.child("NumValues");
    if (list && count) fail(count, "a variable has <ValueEnum> or <NumValues>, not both");
    if (!list && !count) {
      fail(v.node, "<" + std::string(v.node.name()) + "> needs <ValueEnum> or <NumValues>");
    }
    const auto too_many = [&](pugi::xml_node at, std::size_t n) {
      fail(at, "variable '" + v.name + "' has " + std::to_string(n) +
                   " values, more than the limit of " + std::to_string(limit) + " (" + limit_name +
                   ")");
    };
    if (list) {
      const auto tokens = split(text_of(list));
      if (tokens.empty()) fail(list, "<ValueEnum> of '" + v.name + "' lists no values");
      if (tokens.size() > limit) too_many(list, tokens.size());
      for (const std::string& t : tokens) v.values.push_back(t);
    } else {
      const auto tokens = split(text_of(count));
      const std::optional<std::size_t> n =
          tokens.size() == 1 ? parse_count(tokens[0]) : std::nullopt;
      if (!n || *n == 0) {
        fail(count, "<NumValues> must be a whole number of at least 1, got '" +
                        text_of(count).substr(0, 40) + "'");
      }
      if (*n > limit) too_many(count, *n);
      for (std::size_t i = 0; i < *n; ++i) v.values.push_back(prefix + std::to_string(i));
    }
    for (std::size_t i = 0; i < v.values.size(); ++i) {
      if (!v.lookup.emplace(v.values[i], static_cast<Index>(i)).second) {
        fail(list, "<ValueEnum> of '" + v.name + "' lists '" + v.values[i] + "' twice");
      }
    }
  }

  void read_variables() {
    const ReadLimits& limits = options_.limits;
    const std::size_t max_states = std::min(limits.max_states, kMaxIndex);
    const std::size_t max_rows = std::min(limits.max_rows, kMaxIndex);
    for (const pugi::xml_node node : variable_node_.children()) {
      if (node.type() != pugi::node_element) continue;
      const std::string_view kind = node.name();
      Variable v;
      v.node = node;
      if (kind == "StateVar") {
        v.prev_name = attribute(node, "vnamePrev");
        v.name = attribute(node, "vnameCurr");
        const std::string observed = lower(node.attribute("fullyObs").as_string("false"));
        if (observed != "true" && observed != "false" && observed != "1" && observed != "0") {
          fail(node, "fullyObs must be true or false, got '" + observed + "'");
        }
        v.fully_observed = observed == "true" || observed == "1";
        read_values(v, "s", max_states, "ReadLimits::max_states");
        const std::size_t k = states_.size();
        add_name(v.prev_name, {Role::state, Slice::prev, k}, node, "vnamePrev");
        add_name(v.name, {Role::state, Slice::curr, k}, node, "vnameCurr");
        states_.push_back(std::move(v));
      } else if (kind == "ObsVar" || kind == "ActionVar") {
        const bool obs = kind == "ObsVar";
        v.name = attribute(node, "vname");
        read_values(v, obs ? "o" : "a", max_rows, "ReadLimits::max_rows");
        auto& list = obs ? observations_ : actions_;
        add_name(v.name, {obs ? Role::observation : Role::action, Slice::none, list.size()}, node,
                 "vname");
        list.push_back(std::move(v));
      } else if (kind == "RewardVar") {
        v.name = attribute(node, "vname");
        add_name(v.name, {Role::reward, Slice::none, rewards_.size()}, node, "vname");
        rewards_.push_back(std::move(v));
      } else {
        fail(node, "unknown element <" + std::string(kind) +
                       "> in <Variable>: expected <StateVar>, <ObsVar>, <ActionVar> or "
                       "<RewardVar>");
      }
    }
    if (states_.empty()) fail(variable_node_, "no <StateVar>: a POMDPX file needs at least one");
    if (actions_.empty()) {
      fail(variable_node_, "no <ActionVar>: a POMDPX file needs at least one");
    }
    if (rewards_.empty()) {
      fail(variable_node_, "no <RewardVar>: a POMDPX file needs at least one");
    }
  }

  static std::vector<std::size_t> sizes_of(const std::vector<Variable>& vars) {
    std::vector<std::size_t> sizes;
    for (const Variable& v : vars) sizes.push_back(v.values.size());
    return sizes;
  }

  /// The product of the variables' sizes, or failing (naming them and the limit) when it is
  /// above `limit`. Nothing of that size has been made yet.
  std::size_t product_within(const std::vector<const Variable*>& vars, std::size_t limit,
                             const std::string& what, const char* limit_name) const {
    std::optional<std::size_t> n = 1;
    std::string factors;
    for (const Variable* v : vars) {
      if (n) n = times(*n, v->values.size());
      if (!factors.empty()) factors += " x ";
      factors += v->name + ": " + std::to_string(v->values.size());
    }
    if (!n || *n > limit) {
      const std::string count =
          n ? std::to_string(*n)
            : "more than " + std::to_string(std::numeric_limits<std::size_t>::max());
      std::string message = "the flattened " + what + " has " + count + " elements (" + factors +
                            "), more than the limit of " + std::to_string(limit) + " (" +
                            limit_name + ")";
      if (limit == kMaxIndex) message += ", the most a TabularModel can number";
      fail(variable_node_, message);
    }
    return *n;
  }

  void check_sizes() {
    const ReadLimits& limits = options_.limits;
    std::vector<const Variable*> state_vars, action_vars, obs_vars;
    for (const Variable& v : states_) state_vars.push_back(&v);
    for (const Variable& v : actions_) action_vars.push_back(&v);
    for (const Variable& v : observations_) obs_vars.push_back(&v);
    for (const Variable& v : states_) {
      if (v.fully_observed) obs_vars.push_back(&v);
    }
    const std::size_t max_rows = std::min(limits.max_rows, kMaxIndex);
    state_count_ = product_within(state_vars, std::min(limits.max_states, kMaxIndex), "state space",
                                  "ReadLimits::max_states");
    action_count_ = product_within(action_vars, max_rows, "action space", "ReadLimits::max_rows");
    observation_count_ = product_within(obs_vars, max_rows,
                                        "observation space (observation variables and fully "
                                        "observed state variables)",
                                        "ReadLimits::max_rows");
    const std::optional<std::size_t> rows = times(action_count_, state_count_);
    if (!rows || *rows > limits.max_rows) {
      fail(variable_node_,
           "the flattened model needs |A| x |S| = " + std::to_string(action_count_) + " x " +
               std::to_string(state_count_) + " transition rows, more than the limit of " +
               std::to_string(limits.max_rows) + " (ReadLimits::max_rows)");
    }
  }

  // ---- tables ----------------------------------------------------------------------

  /// The variable `name` as the child (`parent` false) or a parent of a table in `section`.
  Ref resolve(const std::string& name, Section section, bool parent, pugi::xml_node at) const {
    const auto it = names_.find(name);
    const std::string where_text = std::string(parent ? "<Parent>" : "<Var>") + " of a <" +
                                   (section == Section::reward ? "Func" : "CondProb") + "> in <" +
                                   std::string(section_name(section)) + ">";
    if (it == names_.end()) fail(at, "unknown variable '" + name + "' in " + where_text);
    Ref r = it->second;
    const auto refuse = [&](const std::string& expected) {
      fail(at, "'" + name + "' cannot be the " + where_text + ": expected " + expected);
    };
    switch (section) {
      case Section::belief:
        if (r.role != Role::state) refuse("a state variable");
        r.slice = Slice::prev;  // either name denotes the variable's first value
        break;
      case Section::transition:
        if (!parent) {
          if (r.role != Role::state || r.slice != Slice::curr) {
            refuse("the vnameCurr of a state variable");
          }
        } else if (r.role != Role::state && r.role != Role::action) {
          refuse("a state or action variable");
        }
        break;
      case Section::observation:
        if (!parent) {
          if (r.role != Role::observation) refuse("an observation variable");
        } else if (r.role == Role::state && r.slice == Slice::prev) {
          refuse(
              "an action, observation or vnameCurr state variable (an observation depends "
              "on the state after the step)");
        } else if (r.role == Role::reward) {
          refuse("an action, observation or vnameCurr state variable");
        }
        break;
      case Section::reward:
        if (!parent) {
          if (r.role != Role::reward) refuse("a reward variable");
        } else if (r.role == Role::reward) {
          refuse("a state, action or observation variable");
        }
        break;
    }
    return r;
  }

  /// What an <Instance> token stands for.
  struct Token {
    enum Kind { value, star, dash } kind = value;
    Index value_index = 0;
  };

  Token resolve_token(std::string_view token, const Ref& r, pugi::xml_node at) const {
    if (token == "*") return {Token::star, 0};
    if (token == "-") return {Token::dash, 0};
    const Variable& v = variable_of(r);
    const auto it = v.lookup.find(std::string(token));
    if (it != v.lookup.end()) return {Token::value, it->second};
    // The schema also allows a value's index.
    if (const std::optional<std::size_t> n = parse_count(token); n && *n < v.values.size()) {
      return {Token::value, static_cast<Index>(*n)};
    }
    std::string known;
    for (std::size_t i = 0; i < v.values.size() && i < 8; ++i) {
      known += (i > 0 ? ", " : "") + v.values[i];
    }
    if (v.values.size() > 8) known += ", ...";
    fail(at, "'" + std::string(token) + "' is not a value of " + name_of(r) + " (expected one of " +
                 known + ", or * or -)");
  }

  /// "P(child | p1=v1, p2=v2)" for block `block` of a conditional table.
  std::string describe_block(const Factor& f, std::size_t block) const {
    const std::size_t parents = f.scope.size() - 1;
    std::vector<Index> at(parents);
    for (std::size_t i = parents; i-- > 0;) {
      at[i] = static_cast<Index>(block % f.sizes[i]);
      block /= f.sizes[i];
    }
    std::string out = "P(" + name_of(f.scope.back());
    for (std::size_t i = 0; i < parents; ++i) {
      out += (i == 0 ? " | " : ", ") + name_of(f.scope[i]) + "=" +
             variable_of(f.scope[i]).values[at[i]];
    }
    return out + ")";
  }

  Factor read_factor(pugi::xml_node node, Section section) {
    const bool conditional = section != Section::reward;
    const char* table_name = conditional ? "ProbTable" : "ValueTable";
    Factor f;
    f.node = node;
    f.conditional = conditional;

    const pugi::xml_node var_node = only_child(node, "Var");
    const auto var_tokens = split(text_of(var_node));
    if (var_tokens.size() != 1) {
      fail(var_node, "<Var> must name one variable, got '" + text_of(var_node).substr(0, 60) + "'");
    }
    const Ref child = resolve(std::string(var_tokens[0]), section, false, var_node);

    const pugi::xml_node parent_node = only_child(node, "Parent");
    const auto parent_tokens = split(text_of(parent_node));
    const bool none = parent_tokens.size() == 1 && parent_tokens[0] == "null";
    if (!none) {
      for (const std::string& t : parent_tokens) {
        const Ref r = resolve(std::string(t), section, true, parent_node);
        const bool same_as_child = r.role == child.role && r.var == child.var &&
                                   (r.role != Role::state || r.slice == child.slice);
        if (same_as_child) fail(parent_node, "'" + std::string(t) + "' is its own parent");
        for (const Ref& q : f.scope) {
          if (q.role == r.role && q.var == r.var && q.slice == r.slice) {
            fail(parent_node, "<Parent> lists '" + std::string(t) + "' twice");
          }
        }
        f.scope.push_back(r);
      }
    }
    if (conditional) f.scope.push_back(child);

    // The dense table, bounded before it is made.
    std::optional<std::size_t> total = 1;
    for (const Ref& r : f.scope) {
      f.sizes.push_back(variable_of(r).values.size());
      if (total) total = times(*total, f.sizes.back());
    }
    const std::size_t budget =
        options_.limits.max_entries - std::min(options_.limits.max_entries, table_entries_);
    if (!total || *total > budget) {
      fail(node, "the table of " + name_of(child) + " has " +
                     (total ? std::to_string(*total) : std::string("too many")) +
                     " entries, which with the tables before it exceeds the limit of " +
                     std::to_string(options_.limits.max_entries) + " (ReadLimits::max_entries)");
    }
    table_entries_ += *total;
    f.strides.assign(f.scope.size(), 1);
    for (std::size_t i = f.scope.size(); i-- > 1;) f.strides[i - 1] = f.strides[i] * f.sizes[i];
    f.table.assign(*total, 0.0);
    const std::size_t child_size = conditional ? f.sizes.back() : 1;
    std::vector<pugi::xml_node> last_writer(conditional ? *total / child_size : 0);

    const pugi::xml_node parameter = only_child(node, "Parameter");
    const std::string type = parameter.attribute("type").as_string("TBL");
    if (type != "TBL") {
      fail(parameter, "<Parameter type=\"" + type + "\"> is not supported: only type=\"TBL\" " +
                          "(tables) is read" +
                          (type == "DD" ? ", not decision diagrams" : std::string()));
    }
    for (const pugi::xml_node entry : parameter.children()) {
      if (entry.type() != pugi::node_element) continue;
      if (std::string_view(entry.name()) != "Entry") {
        fail(entry, "unexpected <" + std::string(entry.name()) +
                        "> in a type=\"TBL\" <Parameter>: expected <Entry>");
      }
      read_entry(f, entry, table_name, child_size, last_writer);
    }

    if (conditional) normalise(f, child_size, last_writer);
    index_nonzeros(f, child_size);
    return f;
  }

  void read_entry(Factor& f, pugi::xml_node entry, const char* table_name, std::size_t child_size,
                  std::vector<pugi::xml_node>& last_writer) const {
    const pugi::xml_node instance = only_child(entry, "Instance");
    const pugi::xml_node table = entry.child(table_name);
    if (!table) {
      fail(entry, std::string("<Entry> needs a <") + table_name + "> after its <Instance>");
    }
    const auto tokens = split(text_of(instance));
    const std::size_t m = f.scope.size();
    if (tokens.size() != m) {
      std::string names;
      for (const Ref& r : f.scope) names += (names.empty() ? "" : " ") + name_of(r);
      fail(instance, "<Instance> has " + std::to_string(tokens.size()) + " values for the " +
                         std::to_string(m) + " variables " +
                         (m == 0 ? std::string("(none)") : "(" + names + ")"));
    }
    std::vector<Token> kinds;
    for (std::size_t i = 0; i < m; ++i)
      kinds.push_back(resolve_token(tokens[i], f.scope[i], instance));
    std::vector<std::size_t> dashes;
    std::size_t expected = 1;
    for (std::size_t i = 0; i < m; ++i) {
      if (kinds[i].kind == Token::dash) {
        dashes.push_back(i);
        expected *= f.sizes[i];  // at most the table's size, which fits
      }
    }

    // Where the values come from: numbers, or a keyword.
    enum class Source { numbers, uniform, identity } source = Source::numbers;
    std::vector<double> numbers;
    const auto table_tokens = split(text_of(table));
    const std::string keyword = table_tokens.size() == 1 ? lower(table_tokens[0]) : std::string();
    if (keyword == "uniform" || keyword == "identity") {
      if (!f.conditional) {
        fail(table, "<ValueTable> holds numbers: '" + keyword + "' is for a <ProbTable>");
      }
      source = keyword == "uniform" ? Source::uniform : Source::identity;
    }
    if (source == Source::identity) {
      const bool valid =
          dashes.size() == 2 && dashes.back() == m - 1 && f.sizes[dashes.front()] == f.sizes.back();
      if (!valid) {
        fail(table,
             "'identity' needs '-' for the child and for exactly one parent with as many "
             "values as the child");
      }
    }
    if (source == Source::numbers) {
      if (table_tokens.size() != expected) {
        std::string dims;
        for (const std::size_t i : dashes) {
          dims += (dims.empty() ? "" : " x ") + name_of(f.scope[i]) + " (" +
                  std::to_string(f.sizes[i]) + ")";
        }
        fail(table, "<" + std::string(table_name) + "> has " + std::to_string(table_tokens.size()) +
                        " numbers, expected " + std::to_string(expected) +
                        (dashes.empty() ? std::string(" (the <Instance> has no '-')")
                                        : " (one per value of " + dims + ")"));
      }
      numbers.reserve(expected);
      for (std::size_t k = 0; k < table_tokens.size(); ++k) {
        const std::string_view t = table_tokens[k];
        const std::optional<double> x = parse_number(t);
        const std::string which = "<" + std::string(table_name) + "> number " +
                                  std::to_string(k + 1) + " ('" + std::string(t) + "')";
        if (!x) {
          const std::string word = lower(t);
          fail(table, which + " is not a number" +
                          (word == "uniform" || word == "identity"
                               ? std::string(": a keyword must be the table's only word")
                               : std::string()));
        }
        if (!std::isfinite(*x)) fail(table, which + " is not a finite number");
        if (f.conditional && !(*x >= 0.0 && *x <= 1.0)) {
          fail(table, which + " is not a probability in [0, 1]");
        }
        numbers.push_back(*x);
      }
    }

    // Every combination of the '*' and '-' arguments, row-major.
    std::vector<Index> at(m, 0);
    std::vector<std::size_t> open;
    for (std::size_t i = 0; i < m; ++i) {
      if (kinds[i].kind == Token::value) {
        at[i] = kinds[i].value_index;
      } else {
        open.push_back(i);
      }
    }
    const double share = 1.0 / static_cast<double>(child_size);
    while (true) {
      std::size_t index = 0;
      for (std::size_t i = 0; i < m; ++i) index += at[i] * f.strides[i];
      double value = share;
      if (source == Source::numbers) {
        std::size_t k = 0;
        for (const std::size_t i : dashes) k = k * f.sizes[i] + at[i];
        value = numbers[k];
      } else if (source == Source::identity) {
        value = at[dashes.front()] == at[dashes.back()] ? 1.0 : 0.0;
      }
      f.table[index] = value;
      if (f.conditional) last_writer[index / child_size] = entry;
      std::size_t k = open.size();
      while (k > 0) {
        const std::size_t i = open[k - 1];
        if (++at[i] < f.sizes[i]) break;
        at[i] = 0;
        --k;
      }
      if (k == 0) break;
    }
  }

  /// Checks that each distribution of a conditional table sums to 1 within the tolerance, and
  /// renormalises those a little off, so that their products are distributions too.
  void normalise(Factor& f, std::size_t child_size,
                 const std::vector<pugi::xml_node>& last_writer) {
    const double tolerance = options_.model.tolerance;
    std::size_t renormalised = 0;
    const std::size_t blocks = f.table.size() / child_size;
    for (std::size_t b = 0; b < blocks; ++b) {
      double* row = f.table.data() + b * child_size;
      double sum = 0.0;
      for (std::size_t v = 0; v < child_size; ++v) sum += row[v];
      if (!(std::abs(sum - 1.0) <= tolerance)) {
        const pugi::xml_node at = last_writer[b] ? last_writer[b] : f.node;
        fail(at, describe_block(f, b) + " sums to " + number_text(sum) + ", not 1 (within " +
                     number_text(tolerance) + ")" +
                     (last_writer[b] ? std::string() : std::string(": no <Entry> sets it")));
      }
      if (std::abs(sum - 1.0) > 1e-12) {
        for (std::size_t v = 0; v < child_size; ++v) row[v] /= sum;
        ++renormalised;
      }
    }
    if (renormalised > 0) {
      warn(f.node, std::to_string(renormalised) + " of the " + std::to_string(blocks) +
                       " distributions of " + name_of(f.scope.back()) +
                       " summed to 1 only within the tolerance and were renormalised");
    }
  }

  static void index_nonzeros(Factor& f, std::size_t child_size) {
    const std::size_t blocks = f.table.size() / child_size;
    f.nz_offset.assign(1, 0);
    f.nz_offset.reserve(blocks + 1);
    for (std::size_t b = 0; b < blocks; ++b) {
      for (std::size_t v = 0; v < child_size; ++v) {
        const double p = f.table[b * child_size + v];
        if (p != 0.0) {
          f.nz_value.push_back(static_cast<Index>(v));
          f.nz_prob.push_back(p);
        }
      }
      f.nz_offset.push_back(f.nz_value.size());
    }
  }

  /// The first element of a section, or the root when it has none.
  pugi::xml_node section_node(Section section) const {
    const auto& list = sections_[static_cast<std::size_t>(section)];
    return list.empty() ? root_ : list.front();
  }

  /// Reads the tables of one section: for a CondProb section, one per variable of the group.
  std::vector<Factor> read_section(Section section, std::size_t group_size,
                                   const std::vector<Variable>& group) {
    const auto& list = sections_[static_cast<std::size_t>(section)];
    const char* element = section == Section::reward ? "Func" : "CondProb";
    std::vector<Factor> out;
    std::vector<std::optional<std::size_t>> owner(group_size);
    for (const pugi::xml_node s : list) {
      for (const pugi::xml_node node : s.children()) {
        if (node.type() != pugi::node_element) continue;
        if (std::string_view(node.name()) != element) {
          fail(node, "unexpected <" + std::string(node.name()) + "> in <" +
                         std::string(section_name(section)) + ">: expected <" + element + ">");
        }
        Factor f = read_factor(node, section);
        if (section != Section::reward) {
          const std::size_t k = f.scope.back().var;
          if (owner[k]) {
            fail(node, "a second <CondProb> for " + group[k].name + " (the first is on line " +
                           line_of(out[*owner[k]].node) + ")");
          }
          owner[k] = out.size();
        }
        out.push_back(std::move(f));
      }
    }
    if (section == Section::reward) return out;
    // One table per variable, in the variables' order.
    std::vector<Factor> ordered;
    for (std::size_t k = 0; k < group_size; ++k) {
      if (!owner[k]) {
        const std::string name = section == Section::belief ? group[k].prev_name : group[k].name;
        fail(section_node(section),
             "missing <CondProb> for " + name + " in <" + std::string(section_name(section)) + ">");
      }
      ordered.push_back(std::move(out[*owner[k]]));
    }
    if (!ordered.empty()) check_acyclic(ordered, section);
    return ordered;
  }

  /// Tables in one group may depend on each other's variables, but not in a cycle.
  void check_acyclic(const std::vector<Factor>& factors, Section section) const {
    const std::size_t n = factors.size();
    const Ref group = factors.front().scope.back();
    const auto inner = [&](const Ref& r) {
      return r.role == group.role && (r.role != Role::state || r.slice == group.slice);
    };
    std::vector<int> state(n, 0);  // 0 unvisited, 1 on the path, 2 done
    std::vector<std::size_t> path;
    const auto visit = [&](const auto& self, std::size_t k) -> void {
      state[k] = 1;
      path.push_back(k);
      const Factor& f = factors[k];
      for (std::size_t i = 0; i + 1 < f.scope.size(); ++i) {
        if (!inner(f.scope[i])) continue;
        const std::size_t j = f.scope[i].var;
        if (state[j] == 1) {
          std::string cycle;
          const auto from = std::find(path.begin(), path.end(), j);
          for (auto it = from; it != path.end(); ++it)
            cycle += name_of(factors[*it].scope.back()) + " <- ";
          cycle += name_of(factors[j].scope.back());
          fail(factors[j].node, "the tables of <" + std::string(section_name(section)) +
                                    "> depend on each other in a cycle: " + cycle);
        }
        if (state[j] == 0) self(self, j);
      }
      path.pop_back();
      state[k] = 2;
    };
    for (std::size_t k = 0; k < n; ++k) {
      if (state[k] == 0) visit(visit, k);
    }
  }

  void read_functions() {
    for (const Section s : {Section::belief, Section::transition, Section::reward}) {
      if (sections_[static_cast<std::size_t>(s)].empty()) {
        fail(root_, "missing <" + std::string(section_name(s)) + ">: a POMDPX file needs one");
      }
    }
    if (!observations_.empty() &&
        sections_[static_cast<std::size_t>(Section::observation)].empty()) {
      fail(root_, "missing <ObsFunction>: the file declares observation variables");
    }
    belief_ = read_section(Section::belief, states_.size(), states_);
    transition_ = read_section(Section::transition, states_.size(), states_);
    observation_ = read_section(Section::observation, observations_.size(), observations_);
    reward_ = read_section(Section::reward, 0, rewards_);
    if (reward_.empty()) {
      fail(section_node(Section::reward), "<RewardFunction> has no <Func>");
    }
    for (std::size_t k = 0; k < states_.size(); ++k) {
      if (!states_[k].fully_observed) continue;
      const Factor& f = belief_[k];
      for (std::size_t b = 0; b + 1 < f.nz_offset.size(); ++b) {
        if (f.nz_offset[b + 1] - f.nz_offset[b] > 1) {
          warn(f.node, "the fully observed variable " + states_[k].prev_name +
                           " starts uncertain: a MOMDP solver sees its first value, the "
                           "flattened POMDP sees it only after the first step");
          break;
        }
      }
    }
  }

  // ---- the flattened model -----------------------------------------------------------

  static std::vector<std::string> joint_names(const std::vector<const Variable*>& vars,
                                              std::size_t count) {
    if (vars.empty()) return {"none"};
    if (vars.size() == 1) return vars.front()->values;
    std::vector<std::string> names;
    names.reserve(count);
    std::vector<std::size_t> at(vars.size(), 0);
    for (std::size_t n = 0; n < count; ++n) {
      std::string name;
      for (std::size_t i = 0; i < vars.size(); ++i) {
        if (i > 0) name += '_';
        name += vars[i]->values[at[i]];
      }
      names.push_back(std::move(name));
      for (std::size_t i = vars.size(); i-- > 0;) {
        if (++at[i] < vars[i]->values.size()) break;
        at[i] = 0;
      }
    }
    return names;
  }

  std::vector<const Factor*> pointers(const std::vector<Factor>& factors) const {
    std::vector<const Factor*> out;
    for (const Factor& f : factors) out.push_back(&f);
    return out;
  }

  void count_entries(std::size_t n, Section section) {
    entries_ += n;
    if (entries_ > options_.limits.max_entries) {
      fail(section_node(section),
           "the flattened model has more than " + std::to_string(options_.limits.max_entries) +
               " nonzero transition and observation probabilities (ReadLimits::max_entries)");
    }
  }

  LoadedModel build() {
    const std::vector<std::size_t> state_sizes = sizes_of(states_);
    const std::vector<std::size_t> action_sizes = sizes_of(actions_);
    const std::vector<std::size_t> obs_sizes = sizes_of(observations_);
    std::vector<std::size_t> observed;  // the fully observed state variables
    std::size_t observed_size = 1;
    for (std::size_t k = 0; k < states_.size(); ++k) {
      if (states_[k].fully_observed) {
        observed.push_back(k);
        observed_size *= states_[k].values.size();
      }
    }

    TabularDefinition d;
    {
      std::vector<const Variable*> s, a, o;
      for (const Variable& v : states_) s.push_back(&v);
      for (const Variable& v : actions_) a.push_back(&v);
      for (const Variable& v : observations_) o.push_back(&v);
      for (const std::size_t k : observed) o.push_back(&states_[k]);
      d.state_names = joint_names(s, state_count_);
      d.action_names = joint_names(a, action_count_);
      d.observation_names = joint_names(o, observation_count_);
    }
    d.discount = discount_;

    Values values;
    std::vector<Outcome> row;
    {
      Product start(pointers(belief_), Role::state, Slice::prev, state_sizes);
      start.enumerate(values, row);
      d.start.assign(state_count_, 0.0);
      for (const Outcome& e : row) d.start[e.index] = e.probability;
    }

    const std::size_t rows = action_count_ * state_count_;
    {
      Product next(pointers(transition_), Role::state, Slice::curr, state_sizes);
      d.transitions.resize(rows);
      for (std::size_t a = 0; a < action_count_; ++a) {
        decode(a, action_sizes, values.action);
        values.prev.assign(states_.size(), 0);
        for (std::size_t s = 0; s < state_count_; ++s, increment(values.prev, state_sizes)) {
          std::vector<Outcome>& out = d.transitions[a * state_count_ + s];
          next.enumerate(values, out);
          count_entries(out.size(), Section::transition);
        }
      }
    }
    {
      Product seen(pointers(observation_), Role::observation, Slice::none, obs_sizes);
      d.observations.resize(rows);
      for (std::size_t a = 0; a < action_count_; ++a) {
        decode(a, action_sizes, values.action);
        values.curr.assign(states_.size(), 0);
        for (std::size_t s = 0; s < state_count_; ++s, increment(values.curr, state_sizes)) {
          std::size_t shown = 0;  // the fully observed variables' part of the observation
          for (const std::size_t k : observed)
            shown = shown * states_[k].values.size() + values.curr[k];
          std::vector<Outcome>& out = d.observations[a * state_count_ + s];
          seen.enumerate(values, out);
          for (Outcome& e : out) {
            e.index = static_cast<Index>(e.index * observed_size + shown);
          }
          count_entries(out.size(), Section::observation);
        }
      }
    }

    auto context = std::make_shared<RewardContext>();
    context->funcs = std::move(reward_);
    context->action_sizes = action_sizes;
    context->state_sizes = state_sizes;
    context->obs_sizes = obs_sizes;
    context->observed_state_size = observed_size;
    d.reward = [context](Index a, Index s, Index next, Index o) {
      return (*context)(a, s, next, o);
    };

    try {
      TabularModel model(std::move(d), options_.model);
      if (model.renormalised_rows() > 0) {
        warn(root_, std::to_string(model.renormalised_rows()) +
                        " rows of the flattened model summed to 1 only within the tolerance "
                        "and were renormalised");
      }
      return LoadedModel{std::move(model), std::move(warnings_)};
    } catch (const ParseError&) {
      throw;
    } catch (const InvalidArgument& e) {
      // The model names the row or value; point at the section it came from.
      const std::string_view message = e.what();
      pugi::xml_node at = root_;
      if (message.find("start belief") != std::string_view::npos) {
        at = section_node(Section::belief);
      } else if (message.find("T(") != std::string_view::npos) {
        at = section_node(Section::transition);
      } else if (message.find("O(") != std::string_view::npos) {
        at = section_node(Section::observation);
      } else if (message.find("R(") != std::string_view::npos) {
        at = section_node(Section::reward);
      } else if (message.find("discount") != std::string_view::npos) {
        at = discount_node_;
      } else if (message.find("name") != std::string_view::npos) {
        at = variable_node_;
      }
      fail(at, std::string(message));
    }
  }

  std::string_view text_;
  std::string file_;
  const ReadOptions& options_;
  Locator locator_;
  pugi::xml_document document_;
  pugi::xml_node root_;
  pugi::xml_node discount_node_;
  pugi::xml_node variable_node_;
  std::vector<pugi::xml_node> sections_[4];
  std::vector<Warning> warnings_;

  double discount_ = 0.95;
  std::vector<Variable> states_, actions_, observations_, rewards_;
  std::unordered_map<std::string, Ref> names_;
  std::size_t state_count_ = 0, action_count_ = 0, observation_count_ = 0;
  std::size_t table_entries_ = 0;  ///< dense table entries made so far
  std::size_t entries_ = 0;        ///< nonzero T and O entries made so far

  std::vector<Factor> belief_, transition_, observation_, reward_;
};

}  // namespace

LoadedModel parse_pomdpx(std::string_view text, std::string_view source,
                         const ReadOptions& options) {
  return Reader(text, source, options).run();
}

}  // namespace abt::pomdp_file
