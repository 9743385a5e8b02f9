// Cassandra's .pomdp format: a hand-written lexer and recursive-descent
// parser for the grammar of pomdp-solve's parser (docs/POMDP_FILES.md), with
// its semantics: unspecified entries are 0, later specs overwrite earlier
// ones, R is looked up as the last matching spec, rows must sum to 1 within
// 1e-5. Files without `observations:` are MDPs, read as fully observed POMDPs.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "abt/pomdp_file/read.hpp"
#include "pomdp_syntax.hpp"

namespace abt::pomdp_file {

namespace {

constexpr double kTolerance = 1e-5;

enum class Kind { end, integer, real, name, keyword, colon, star, plus, minus };

struct Token {
  Kind kind = Kind::end;
  std::string_view text;
  std::size_t line = 1;
  std::size_t column = 1;
};

using syntax::is_digit;
using syntax::is_letter;

std::string quote_char(char c) {
  const auto u = static_cast<unsigned char>(c);
  if (u >= 0x20 && u < 0x7f) return std::string("'") + c + "'";
  constexpr char kHex[] = "0123456789abcdef";
  return std::string("byte 0x") + kHex[u >> 4] + kHex[u & 15];
}

/// What a token is, for "expected X, got Y" messages.
std::string describe(const Token& t) {
  switch (t.kind) {
    case Kind::end:
      return "the end of the file";
    case Kind::integer:
    case Kind::real:
      return "the number " + std::string(t.text);
    case Kind::name:
      return "the name '" + std::string(t.text) + "'";
    case Kind::keyword:
      return "'" + std::string(t.text) + "'";
    default:
      return "'" + std::string(t.text) + "'";
  }
}

class Lexer {
 public:
  Lexer(std::string_view text, const std::string& source) : text_(text), source_(source) {}

  const Token& peek() {
    if (!peeked_) {
      next_ = scan();
      peeked_ = true;
    }
    return next_;
  }

  Token take() {
    Token t = peek();
    peeked_ = false;
    return t;
  }

 private:
  Token scan() {
    skip_space_and_comments();
    Token t;
    t.line = line_;
    t.column = pos_ - line_start_ + 1;
    if (pos_ >= text_.size()) return t;
    const std::size_t begin = pos_;
    const char c = text_[pos_];
    if (is_letter(c)) {
      while (pos_ < text_.size() && syntax::is_name_char(text_[pos_])) ++pos_;
      t.text = text_.substr(begin, pos_ - begin);
      t.kind = syntax::is_reserved(t.text) ? Kind::keyword : Kind::name;
      return t;
    }
    if (is_digit(c)) {
      t.kind = Kind::integer;
      while (pos_ < text_.size() && is_digit(text_[pos_])) ++pos_;
      if (pos_ < text_.size() && text_[pos_] == '.') {
        t.kind = Kind::real;
        ++pos_;
        while (pos_ < text_.size() && is_digit(text_[pos_])) ++pos_;
      }
      // An exponent only when digits follow it: "2e" is 2 and the name "e".
      if (pos_ < text_.size() && (text_[pos_] == 'e' || text_[pos_] == 'E')) {
        std::size_t q = pos_ + 1;
        if (q < text_.size() && (text_[q] == '+' || text_[q] == '-')) ++q;
        if (q < text_.size() && is_digit(text_[q])) {
          while (q < text_.size() && is_digit(text_[q])) ++q;
          pos_ = q;
          t.kind = Kind::real;
        }
      }
      t.text = text_.substr(begin, pos_ - begin);
      return t;
    }
    ++pos_;
    t.text = text_.substr(begin, 1);
    switch (c) {
      case ':':
        t.kind = Kind::colon;
        return t;
      case '*':
        t.kind = Kind::star;
        return t;
      case '+':
        t.kind = Kind::plus;
        return t;
      case '-':
        t.kind = Kind::minus;
        return t;
      default:
        throw ParseError(source_, t.line, t.column, "unexpected character " + quote_char(c));
    }
  }

  void skip_space_and_comments() {
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (c == '\n') {
        ++pos_;
        ++line_;
        line_start_ = pos_;
      } else if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
        ++pos_;
      } else if (c == '#') {
        while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
      } else {
        return;
      }
    }
  }

  std::string_view text_;
  const std::string& source_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;
  std::size_t line_start_ = 0;
  Token next_;
  bool peeked_ = false;
};

/// Where a spec started, for messages about the rows it wrote.
struct Location {
  std::uint32_t line = 0;
  std::uint32_t column = 0;
};

/// One R spec, in file order. An index of kAny matches everything; the
/// values are one number or a table in `pool` laid out by `shape`.
struct RewardRule {
  static constexpr std::uint32_t kAny = std::numeric_limits<std::uint32_t>::max();
  enum class Shape : std::uint8_t {
    one,            // a single value
    by_obs,         // POMDP R: a : s : s'  then |O| values
    by_next_obs,    // POMDP R: a : s       then |S| x |O| values
    by_next,        // MDP   R: a : s       then |S| values
    by_state_next,  // MDP   R: a           then |S| x |S| values
  };
  std::uint32_t action = kAny;
  std::uint32_t state = kAny;
  std::uint32_t next = kAny;
  std::uint32_t obs = kAny;
  Shape shape = Shape::one;
  std::size_t values = 0;  // offset into the pool
};

struct RuleKey {
  std::uint32_t action, state, next, obs;
  bool operator==(const RuleKey&) const = default;
};
struct RuleKeyHash {
  std::size_t operator()(const RuleKey& k) const noexcept {
    std::size_t seed = k.action;
    hash_combine(seed, k.state);
    hash_combine(seed, k.next);
    hash_combine(seed, k.obs);
    return seed;
  }
};

/// The R specs, indexed by their patterns. Only the last spec of a pattern
/// can win a lookup, so the index keeps the last one of each, and a lookup
/// asks the (at most 16) patterns that match (a, s, s', o): its cost does not
/// grow with the number of specs.
class RewardRules {
 public:
  RewardRules(std::vector<RewardRule> rules, std::vector<double> pool, std::size_t states,
              std::size_t observations, double sign)
      : rules_(std::move(rules)),
        pool_(std::move(pool)),
        states_(states),
        observations_(observations),
        sign_(sign) {
    for (std::uint32_t i = 0; i < rules_.size(); ++i) {
      const RewardRule& r = rules_[i];
      last_[RuleKey{r.action, r.state, r.next, r.obs}] = i;
      if (r.next != RewardRule::kAny) specific_next_ = true;
      if (r.obs != RewardRule::kAny) specific_obs_ = true;
    }
  }

  double operator()(std::uint32_t a, std::uint32_t s, std::uint32_t next, std::uint32_t o) const {
    constexpr std::uint32_t any = RewardRule::kAny;
    std::int64_t best = -1;
    auto consider = [&](const RuleKey& key) {
      const auto it = last_.find(key);
      if (it != last_.end()) best = std::max<std::int64_t>(best, it->second);
    };
    for (const std::uint32_t ka : {a, any}) {
      for (const std::uint32_t ks : {s, any}) {
        consider({ka, ks, any, any});
        if (specific_obs_) consider({ka, ks, any, o});
        if (specific_next_) {
          consider({ka, ks, next, any});
          if (specific_obs_) consider({ka, ks, next, o});
        }
      }
    }
    if (best < 0) return 0.0;
    const RewardRule& r = rules_[static_cast<std::size_t>(best)];
    double value = 0.0;
    switch (r.shape) {
      case RewardRule::Shape::one:
        value = pool_[r.values];
        break;
      case RewardRule::Shape::by_obs:
        value = pool_[r.values + o];
        break;
      case RewardRule::Shape::by_next_obs:
        value = pool_[r.values + static_cast<std::size_t>(next) * observations_ + o];
        break;
      case RewardRule::Shape::by_next:
        value = pool_[r.values + next];
        break;
      case RewardRule::Shape::by_state_next:
        value = pool_[r.values + static_cast<std::size_t>(s) * states_ + next];
        break;
    }
    return sign_ * value;
  }

 private:
  std::vector<RewardRule> rules_;
  std::vector<double> pool_;
  std::unordered_map<RuleKey, std::uint32_t, RuleKeyHash> last_;
  std::size_t states_;
  std::size_t observations_;
  double sign_;
  bool specific_next_ = false;
  bool specific_obs_ = false;
};

/// A sparse row being written: entries ascending by index, no zeros.
using Row = std::vector<Outcome>;

void set_entry(Row& row, std::uint32_t index, double p) {
  const auto it = std::ranges::lower_bound(row, index, {}, &Outcome::index);
  const bool present = it != row.end() && it->index == index;
  if (p == 0.0) {
    if (present) row.erase(it);
  } else if (present) {
    it->probability = p;
  } else {
    row.insert(it, Outcome{index, p});
  }
}

/// Sets entry `index` of a row, or every entry of it when `index` is '*'
/// (in one pass: a wildcard with 0 clears the row).
void set_entries(Row& row, std::optional<std::uint32_t> index, std::size_t width, double p) {
  if (index) {
    set_entry(row, *index, p);
    return;
  }
  row.clear();
  if (p == 0.0) return;
  row.reserve(width);
  for (std::uint32_t i = 0; i < width; ++i) row.push_back({i, p});
}

/// One of the three kinds of elements, as the preamble declared it.
struct Elements {
  std::string_view kind;  // "state", "action", "observation"
  std::vector<std::string> names;
  bool named = false;
  std::unordered_map<std::string, std::uint32_t> index;
  Location declared;
  bool given = false;
  std::size_t size() const { return names.size(); }
};

class Parser {
 public:
  Parser(std::string_view text, std::string_view source, const ReadOptions& options)
      : source_(source), lexer_(text, source_), options_(options) {
    states_.kind = "state";
    actions_.kind = "action";
    observations_.kind = "observation";
  }

  LoadedModel parse() {
    parse_preamble();
    finish_preamble(lexer_.peek());
    if (lexer_.peek().kind == Kind::keyword && lexer_.peek().text == "start") parse_start();
    allocate_tables();
    for (;;) {
      const Token& t = lexer_.peek();
      if (t.kind == Kind::end) break;
      if (t.kind == Kind::keyword && (t.text == "T" || t.text == "O" || t.text == "R")) {
        if (t.text == "T") {
          parse_transition();
        } else if (t.text == "O") {
          parse_observation();
        } else {
          parse_reward();
        }
        continue;
      }
      if (t.kind == Kind::keyword && t.text == "start") {
        fail(t, start_seen_ ? "start: given twice (first at line " +
                                  std::to_string(start_location_.line) + ")"
                            : "start: must come before the first T:, O: or R: spec");
      }
      if (t.kind == Kind::keyword && is_preamble_word(t.text)) {
        fail(t, std::string(t.text) +
                    ": must come before the start belief and the first T:, O: or R: spec");
      }
      fail(t, "expected a T:, O: or R: spec, got " + describe(t));
    }
    return build();
  }

 private:
  // ---- errors -------------------------------------------------------------------

  [[noreturn]] void fail(const Token& t, const std::string& message) const {
    throw ParseError(source_, t.line, t.column, message);
  }
  [[noreturn]] void fail(Location at, const std::string& message) const {
    throw ParseError(source_, at.line, at.column, message);
  }

  static Location where(const Token& t) {
    return {static_cast<std::uint32_t>(std::min<std::size_t>(t.line, UINT32_MAX)),
            static_cast<std::uint32_t>(std::min<std::size_t>(t.column, UINT32_MAX))};
  }

  Token expect(Kind kind, std::string_view what) {
    Token t = lexer_.take();
    if (t.kind != kind) fail(t, "expected " + std::string(what) + ", got " + describe(t));
    return t;
  }

  void expect_colon(std::string_view after) {
    expect(Kind::colon, "':' after " + std::string(after));
  }

  static bool is_preamble_word(std::string_view w) {
    return w == "discount" || w == "values" || w == "states" || w == "actions" ||
           w == "observations";
  }

  static bool is_number(const Token& t) { return t.kind == Kind::integer || t.kind == Kind::real; }

  double number_value(const Token& t) const {
    double value = 0.0;
    const auto [end, error] = std::from_chars(t.text.data(), t.text.data() + t.text.size(), value);
    if (error == std::errc::result_out_of_range && underflows(t.text)) return 0.0;
    if (error != std::errc() || end != t.text.data() + t.text.size() || !std::isfinite(value)) {
      fail(t, "the number " + std::string(t.text) + " is out of range");
    }
    return value;
  }

  /// Whether a number token too small for a double (1e-400) rather than too
  /// large: it reads as 0, as strtod and pomdp-solve read it.
  static bool underflows(std::string_view text) {
    // A negative exponent with fewer than 300 digits before the point can
    // only be too small.
    const std::size_t e = text.find_first_of("eE");
    const std::size_t integer_digits = std::min(text.find('.'), e);
    return e != std::string_view::npos && e + 1 < text.size() && text[e + 1] == '-' &&
           integer_digits < 300;
  }

  std::uint64_t integer_value(const Token& t) const {
    std::uint64_t value = 0;
    const auto [end, error] = std::from_chars(t.text.data(), t.text.data() + t.text.size(), value);
    if (error != std::errc() || end != t.text.data() + t.text.size()) {
      fail(t, "the number " + std::string(t.text) + " is too large");
    }
    return value;
  }

  /// A number with an optional sign (discount, rewards).
  double signed_number(std::string_view what) {
    Token t = lexer_.take();
    double sign = 1.0;
    if (t.kind == Kind::plus || t.kind == Kind::minus) {
      sign = t.kind == Kind::minus ? -1.0 : 1.0;
      t = lexer_.take();
    }
    if (!is_number(t)) fail(t, "expected " + std::string(what) + ", got " + describe(t));
    return sign * number_value(t);
  }

  /// A probability: an unsigned number in [0, 1].
  double probability(const Token& t) const {
    if (t.kind == Kind::plus || t.kind == Kind::minus) {
      fail(t, "probabilities have no sign: expected a number in [0, 1], got '" +
                  std::string(t.text) + "'");
    }
    if (!is_number(t)) fail(t, "expected a probability, got " + describe(t));
    const double p = number_value(t);
    if (!(p >= 0.0 && p <= 1.0))
      fail(t, "the probability " + std::string(t.text) + " is not in [0, 1]");
    return p;
  }

  // ---- the preamble ---------------------------------------------------------------

  void parse_preamble() {
    for (;;) {
      const Token& t = lexer_.peek();
      if (t.kind != Kind::keyword || !is_preamble_word(t.text)) return;
      const Token word = lexer_.take();
      if (word.text == "discount") {
        once(discount_given_, discount_at_, word);
        expect_colon("discount");
        const Token value_token = lexer_.peek();
        discount_ = signed_number("a number after discount:");
        if (!(discount_ >= 0.0 && discount_ <= 1.0)) {
          fail(value_token, "the discount must be in [0, 1], got " + std::string(value_token.text));
        }
        if (discount_ == 0.0) {
          fail(value_token,
               "a discount of 0 is legal in the format, but abt plans with a discount in (0, 1]");
        }
      } else if (word.text == "values") {
        once(values_given_, values_at_, word);
        expect_colon("values");
        const Token v = lexer_.take();
        if (v.kind != Kind::keyword || (v.text != "reward" && v.text != "cost")) {
          fail(v, "expected 'reward' or 'cost' after values:, got " + describe(v));
        }
        costs_ = v.text == "cost";
      } else {
        Elements& e = word.text == "states"    ? states_
                      : word.text == "actions" ? actions_
                                               : observations_;
        declare(e, word);
      }
    }
  }

  void once(bool& given, Location& at, const Token& word) {
    if (given) {
      fail(word, std::string(word.text) + ": given twice (first at line " +
                     std::to_string(at.line) + ")");
    }
    given = true;
    at = where(word);
  }

  void declare(Elements& e, const Token& word) {
    once(e.given, e.declared, word);
    expect_colon(word.text);
    const Token& first = lexer_.peek();
    if (first.kind == Kind::integer) {
      const Token count_token = lexer_.take();
      const std::uint64_t n = integer_value(count_token);
      if (n < 1) fail(count_token, "the number of " + std::string(e.kind) + "s must be at least 1");
      check_count(e, n, count_token);
      e.names.reserve(n);
      for (std::uint64_t i = 0; i < n; ++i) e.names.push_back(std::to_string(i));
      return;
    }
    if (first.kind != Kind::name) {
      fail(first, "expected a number of " + std::string(e.kind) + "s or their names after " +
                      std::string(word.text) + ":, got " + describe(first));
    }
    e.named = true;
    while (lexer_.peek().kind == Kind::name) {
      const Token n = lexer_.take();
      const auto [it, inserted] =
          e.index.emplace(std::string(n.text), static_cast<std::uint32_t>(e.names.size()));
      if (!inserted) fail(n, std::string(e.kind) + " '" + std::string(n.text) + "' declared twice");
      e.names.emplace_back(n.text);
      check_count(e, e.names.size(), n);
    }
  }

  void check_count(const Elements& e, std::uint64_t n, const Token& at) const {
    // Actions are bounded by the rows they make, states and observations by
    // max_states; each bound is checked before the names are made.
    const bool action = e.kind == "action";
    const std::size_t limit = action ? options_.limits.max_rows : options_.limits.max_states;
    if (n > limit) {
      fail(at, std::to_string(n) + " " + std::string(e.kind) + "s is more than the limit of " +
                   std::to_string(limit) +
                   (action ? " (ReadLimits::max_rows)" : " (ReadLimits::max_states)"));
    }
  }

  /// The preamble is over at `t`: everything it needs must have been given.
  void finish_preamble(const Token& t) {
    const std::string here = t.kind == Kind::end ? "in the file" : "before " + describe(t);
    if (!discount_given_) fail(t, "no discount: line " + here);
    if (!values_given_) fail(t, "no values: line (reward or cost) " + here);
    if (!states_.given) fail(t, "no states: line " + here);
    if (!actions_.given) fail(t, "no actions: line " + here);
    mdp_ = !observations_.given;
    if (mdp_) {
      // An MDP: the agent observes the state it reaches.
      observations_.names = states_.names;
      observations_.named = states_.named;
      observations_.index = states_.index;
    }
    const std::size_t rows = states_.size() * actions_.size();
    if (rows / actions_.size() != states_.size() || rows > options_.limits.max_rows) {
      fail(t, std::to_string(actions_.size()) + " actions x " + std::to_string(states_.size()) +
                  " states need more table rows than the limit of " +
                  std::to_string(options_.limits.max_rows) + " (ReadLimits::max_rows)");
    }
    start_.assign(states_.size(), 1.0 / static_cast<double>(states_.size()));
  }

  // ---- references ------------------------------------------------------------------

  /// A name, an index or '*' (nullopt) of elements `e`.
  std::optional<std::uint32_t> reference(const Elements& e, std::string_view after) {
    const Token t = lexer_.take();
    if (t.kind == Kind::star) return std::nullopt;
    return element(e, t, after);
  }

  std::uint32_t element(const Elements& e, const Token& t, std::string_view after) const {
    if (t.kind == Kind::integer) {
      const std::uint64_t i = integer_value(t);
      if (i >= e.size()) {
        fail(t, std::string(e.kind) + " " + std::string(t.text) + " is out of range (" +
                    std::to_string(e.size()) + " " + std::string(e.kind) + "s: 0.." +
                    std::to_string(e.size() - 1) + ")");
      }
      return static_cast<std::uint32_t>(i);
    }
    if (t.kind == Kind::name) {
      const auto it = e.index.find(std::string(t.text));
      if (it == e.index.end()) {
        fail(t, "unknown " + std::string(e.kind) + " '" + std::string(t.text) + "'" +
                    (e.named ? "" : " (they are given as a count: refer to them by index)"));
      }
      return it->second;
    }
    fail(t, "expected " + std::string(e.kind) + " (a name, an index or '*') after " +
                std::string(after) + ", got " + describe(t));
  }

  template <class F>
  static void for_each(std::optional<std::uint32_t> r, std::size_t n, F&& f) {
    if (r) {
      f(*r);
      return;
    }
    for (std::uint32_t i = 0; i < n; ++i) f(i);
  }

  // ---- the start belief ---------------------------------------------------------------

  void parse_start() {
    const Token word = lexer_.take();
    start_seen_ = true;
    start_location_ = where(word);
    const Token& next = lexer_.peek();
    if (next.kind == Kind::keyword && (next.text == "include" || next.text == "exclude")) {
      const Token mode = lexer_.take();
      expect_colon("start " + std::string(mode.text));
      std::vector<std::uint8_t> listed(states_.size(), 0);
      bool any = false;
      for (;;) {
        const Token& t = lexer_.peek();
        if (t.kind == Kind::star) {
          lexer_.take();
          std::ranges::fill(listed, 1);
        } else if (t.kind == Kind::name || t.kind == Kind::integer) {
          listed[element(states_, lexer_.take(), "start " + std::string(mode.text) + ":")] = 1;
        } else {
          if (!any)
            fail(t, "expected a state after start " + std::string(mode.text) + ":, got " +
                        describe(t));
          break;
        }
        any = true;
      }
      const bool include = mode.text == "include";
      std::size_t count = 0;
      for (const std::uint8_t l : listed) count += (l != 0) == include ? 1 : 0;
      if (count == 0)
        fail(word, "start " + std::string(mode.text) + ": leaves no state to start in");
      for (std::size_t s = 0; s < states_.size(); ++s) {
        start_[s] = (listed[s] != 0) == include ? 1.0 / static_cast<double>(count) : 0.0;
      }
      return;
    }
    expect_colon("start");
    const Token& first = lexer_.peek();
    if (first.kind == Kind::keyword && first.text == "uniform") {
      lexer_.take();
      return;  // already uniform
    }
    if (first.kind == Kind::keyword && first.text == "reset") {
      fail(first, "reset is only allowed in a T: row (T: a : s reset), not after start:");
    }
    if (first.kind == Kind::name) {
      const std::uint32_t s = element(states_, lexer_.take(), "start:");
      if (lexer_.peek().kind == Kind::name) {
        fail(lexer_.peek(), "expected one state name after start:, got a second, " +
                                describe(lexer_.peek()) +
                                "; for a uniform start over several states write start "
                                "include: followed by their names");
      }
      std::ranges::fill(start_, 0.0);
      start_[s] = 1.0;
      return;
    }
    std::vector<Token> tokens;
    while (is_number(lexer_.peek()) || lexer_.peek().kind == Kind::minus ||
           lexer_.peek().kind == Kind::plus) {
      tokens.push_back(lexer_.take());
    }
    if (mdp_ && tokens.size() == 1 && tokens[0].kind == Kind::integer) {
      // In an MDP a single integer is the start state.
      const std::uint32_t s = element(states_, tokens[0], "start:");
      std::ranges::fill(start_, 0.0);
      start_[s] = 1.0;
      return;
    }
    if (tokens.empty()) {
      fail(lexer_.peek(), "expected " + std::to_string(states_.size()) +
                              " probabilities, 'uniform' or a state name after start:, got " +
                              describe(lexer_.peek()));
    }
    for (const Token& t : tokens) {
      if (t.kind == Kind::plus || t.kind == Kind::minus) probability(t);  // fails: no sign
    }
    // Counted before the values: `start: 3` is a vector of one probability,
    // not state 3.
    if (tokens.size() > states_.size()) {
      fail(tokens[states_.size()], "expected " + std::to_string(states_.size()) +
                                       " probabilities after start:, got " +
                                       std::to_string(tokens.size()));
    }
    if (tokens.size() < states_.size()) {
      fail(lexer_.peek(), "expected " + std::to_string(states_.size()) +
                              " probabilities after start:, got " + std::to_string(tokens.size()));
    }
    std::vector<double> values;
    values.reserve(tokens.size());
    for (const Token& t : tokens) values.push_back(probability(t));
    double sum = 0.0;
    for (const double p : values) sum += p;
    if (!(std::abs(sum - 1.0) <= kTolerance)) {
      fail(word, "the start belief sums to " + syntax::shortest(sum) + ", not 1 (within 1e-5)");
    }
    start_ = std::move(values);
  }

  // ---- T, O and R ---------------------------------------------------------------------

  void allocate_tables() {
    const std::size_t rows = states_.size() * actions_.size();
    transitions_.resize(rows);
    observation_rows_.resize(rows);
    t_written_.resize(rows);
    o_written_.resize(rows);
  }

  std::size_t row_of(std::uint32_t a, std::uint32_t s) const {
    return static_cast<std::size_t>(a) * states_.size() + s;
  }

  /// Replaces a whole row, keeping count of the entries held.
  void assign_row(std::vector<Row>& rows, std::vector<Location>& written, std::size_t r,
                  const Row& value, Location at) {
    add_entries(value.size(), rows[r].size(), at);
    rows[r] = value;
    written[r] = at;
  }

  /// `T: a : s : s' p` or `O: a : s' : o p`: entry `second` (every entry,
  /// for '*') of the rows of (a, first), '*' standing for all of them.
  void write_entries(std::vector<Row>& rows, std::vector<Location>& written, std::size_t width,
                     std::optional<std::uint32_t> a, std::optional<std::uint32_t> first,
                     std::optional<std::uint32_t> second, double p, Location at) {
    const std::size_t S = states_.size();
    const std::size_t na = a ? 1 : actions_.size();
    const std::size_t nf = first ? 1 : S;
    if (!second && p != 0.0) reserve_dense(width, na * nf, at);
    for_each(a, actions_.size(), [&](std::uint32_t ai) {
      for_each(first, S, [&](std::uint32_t fi) {
        const std::size_t r = row_of(ai, fi);
        const std::size_t before = rows[r].size();
        set_entries(rows[r], second, width, p);
        add_entries(rows[r].size(), before, at);
        written[r] = at;
      });
    });
  }

  /// `row` as the rows of (a, first), '*' standing for all of them.
  void write_rows(std::vector<Row>& rows, std::vector<Location>& written,
                  std::optional<std::uint32_t> a, std::optional<std::uint32_t> first,
                  const Row& row, Location at) {
    for_each(a, actions_.size(), [&](std::uint32_t ai) {
      for_each(first, states_.size(),
               [&](std::uint32_t fi) { assign_row(rows, written, row_of(ai, fi), row, at); });
    });
  }

  void add_entries(std::size_t added, std::size_t removed, Location at) {
    entries_ = entries_ + added - removed;
    if (entries_ > options_.limits.max_entries) {
      fail(at, "the T and O tables would hold more than " +
                   std::to_string(options_.limits.max_entries) +
                   " nonzero entries (ReadLimits::max_entries)");
    }
  }

  /// Checks, before a dense row is built `rows` times, that it fits.
  void reserve_dense(std::size_t width, std::size_t rows, Location at) {
    const std::size_t limit = options_.limits.max_entries;
    if (width != 0 && rows > (limit - std::min(limit, entries_)) / width) {
      fail(at, "this spec would make the T and O tables hold more than " + std::to_string(limit) +
                   " nonzero entries (ReadLimits::max_entries)");
    }
  }

  Row uniform_row(std::size_t width) const {
    Row row(width);
    for (std::uint32_t i = 0; i < width; ++i) row[i] = {i, 1.0 / static_cast<double>(width)};
    return row;
  }

  /// Reads exactly `count` probabilities and hands each, with its position,
  /// to `f`. `what` names the spec in messages.
  template <class F>
  void probabilities(std::size_t count, std::string_view what, F&& f) {
    std::size_t n = 0;
    for (;;) {
      const Token& t = lexer_.peek();
      if (!is_number(t) && t.kind != Kind::minus && t.kind != Kind::plus) break;
      const Token token = lexer_.take();
      if (n == count) too_many(token, /*taken=*/true, count, "probabilities", what);
      f(n, probability(token));
      ++n;
    }
    if (n < count) {
      fail(lexer_.peek(), "expected " + std::to_string(count) + " probabilities for " +
                              std::string(what) + ", got " + std::to_string(n));
    }
  }

  /// A row or matrix with more than `count` numbers, the first extra one at
  /// `first_extra` (not yet taken): counts the rest for the message.
  [[noreturn]] void too_many(const Token& first_extra, bool taken, std::size_t count,
                             std::string_view unit, std::string_view what) {
    std::size_t n = count;
    if (!taken) {
      if (first_extra.kind == Kind::plus || first_extra.kind == Kind::minus) lexer_.take();
      lexer_.take();
    }
    for (;;) {
      ++n;
      const Token& t = lexer_.peek();
      if (t.kind == Kind::plus || t.kind == Kind::minus) {
        lexer_.take();
        if (!is_number(lexer_.peek())) break;
      } else if (!is_number(t)) {
        break;
      }
      lexer_.take();
    }
    fail(first_extra, "expected " + std::to_string(count) + " " + std::string(unit) + " for " +
                          std::string(what) + ", got " + std::to_string(n));
  }

  template <class F>
  void numbers(std::size_t count, std::string_view what, F&& f) {
    std::size_t n = 0;
    for (;;) {
      const Token& t = lexer_.peek();
      if (!is_number(t) && t.kind != Kind::minus && t.kind != Kind::plus) break;
      const Token at = t;
      if (n == count) too_many(at, /*taken=*/false, count, "numbers", what);
      const double value = signed_number("a number");
      f(n, value);
      ++n;
    }
    if (n < count) {
      fail(lexer_.peek(), "expected " + std::to_string(count) + " numbers for " +
                              std::string(what) + ", got " + std::to_string(n));
    }
  }

  void parse_transition() {
    const Token word = lexer_.take();
    const Location at = where(word);
    const std::size_t S = states_.size();
    expect_colon("T");
    const auto a = reference(actions_, "T:");
    if (lexer_.peek().kind == Kind::colon) {
      lexer_.take();
      const auto s = reference(states_, "T: a :");
      if (lexer_.peek().kind == Kind::colon) {
        lexer_.take();
        const auto next = reference(states_, "T: a : s :");
        const double p = probability(lexer_.take());
        write_entries(transitions_, t_written_, S, a, s, next, p, at);
        return;
      }
      const Row row = row_values("T: a : s", S, at, /*allow_reset=*/true);
      write_rows(transitions_, t_written_, a, s, row, at);
      return;
    }
    // The whole matrix of a (or of every action).
    const Token& form = lexer_.peek();
    if (form.kind == Kind::keyword && form.text == "identity") {
      lexer_.take();
      for (std::uint32_t si = 0; si < S; ++si) {
        write_rows(transitions_, t_written_, a, si, Row{{si, 1.0}}, at);
      }
      return;
    }
    if (form.kind == Kind::keyword && form.text == "uniform") {
      lexer_.take();
      reserve_dense(S, (a ? 1 : actions_.size()) * S, at);
      write_rows(transitions_, t_written_, a, std::nullopt, uniform_row(S), at);
      return;
    }
    if (form.kind == Kind::keyword && form.text == "reset") {
      fail(form, "reset is only allowed for a row (T: a : s reset), not for a whole matrix");
    }
    matrix(S, S, "the matrix of T: a", [&](std::uint32_t si, const Row& row) {
      write_rows(transitions_, t_written_, a, si, row, at);
    });
  }

  /// A row's values after `T: a : s` or `O: a : s'`: numbers, 'uniform', or
  /// (T only) 'reset', the start belief.
  Row row_values(std::string_view what, std::size_t width, Location at, bool allow_reset) {
    const Token& form = lexer_.peek();
    if (form.kind == Kind::keyword && form.text == "uniform") {
      lexer_.take();
      reserve_dense(width, 1, at);
      return uniform_row(width);
    }
    if (form.kind == Kind::keyword && form.text == "reset") {
      if (!allow_reset) fail(form, "reset is only allowed in a T: row, not for O");
      lexer_.take();
      Row row;
      for (std::uint32_t i = 0; i < width; ++i) {
        if (start_[i] != 0.0) row.push_back({i, start_[i]});
      }
      return row;
    }
    if (form.kind == Kind::keyword && form.text == "identity") {
      fail(form, "identity is only allowed for a whole T matrix (T: a identity), not for a row");
    }
    Row row;
    probabilities(width, "the row of " + std::string(what), [&](std::size_t i, double p) {
      if (p != 0.0) row.push_back({static_cast<std::uint32_t>(i), p});
    });
    return row;
  }

  /// `rows` x `width` probabilities, handing each row to `f` when complete.
  template <class F>
  void matrix(std::size_t rows, std::size_t width, std::string_view what, F&& f) {
    Row row;
    std::uint32_t r = 0;
    probabilities(rows * width, what, [&](std::size_t i, double p) {
      const std::size_t column = i % width;
      if (p != 0.0) row.push_back({static_cast<std::uint32_t>(column), p});
      if (column + 1 == width) {
        f(r++, row);
        row.clear();
      }
    });
  }

  void parse_observation() {
    const Token word = lexer_.take();
    if (mdp_) {
      fail(word, "O: in a file without observations: (an MDP, whose states are observed)");
    }
    const Location at = where(word);
    const std::size_t S = states_.size();
    const std::size_t O = observations_.size();
    expect_colon("O");
    const auto a = reference(actions_, "O:");
    if (lexer_.peek().kind == Kind::colon) {
      lexer_.take();
      const auto next = reference(states_, "O: a :");
      if (lexer_.peek().kind == Kind::colon) {
        lexer_.take();
        const auto o = reference(observations_, "O: a : s' :");
        const double p = probability(lexer_.take());
        write_entries(observation_rows_, o_written_, O, a, next, o, p, at);
        return;
      }
      const Row row = row_values("O: a : s'", O, at, /*allow_reset=*/false);
      write_rows(observation_rows_, o_written_, a, next, row, at);
      return;
    }
    const Token& form = lexer_.peek();
    if (form.kind == Kind::keyword && form.text == "uniform") {
      lexer_.take();
      reserve_dense(O, (a ? 1 : actions_.size()) * S, at);
      write_rows(observation_rows_, o_written_, a, std::nullopt, uniform_row(O), at);
      return;
    }
    if (form.kind == Kind::keyword && form.text == "identity") {
      fail(form, "identity is not allowed for O (only for a whole T matrix)");
    }
    if (form.kind == Kind::keyword && form.text == "reset") {
      fail(form, "reset is only allowed in a T: row, not for O");
    }
    matrix(S, O, "the matrix of O: a", [&](std::uint32_t ni, const Row& row) {
      write_rows(observation_rows_, o_written_, a, ni, row, at);
    });
  }

  void parse_reward() {
    lexer_.take();  // R
    const std::size_t S = states_.size();
    const std::size_t O = observations_.size();
    constexpr std::uint32_t any = RewardRule::kAny;
    RewardRule rule;
    expect_colon("R");
    rule.action = reference(actions_, "R:").value_or(any);
    if (mdp_ && lexer_.peek().kind != Kind::colon) {
      // MDP: R: a followed by an |S| x |S| matrix (rows: start states).
      rule.shape = RewardRule::Shape::by_state_next;
      push_values(rule, S * S, "the matrix of R: a");
      return;
    }
    expect_colon("R: a");
    rule.state = reference(states_, "R: a :").value_or(any);
    if (lexer_.peek().kind != Kind::colon) {
      if (mdp_) {
        rule.shape = RewardRule::Shape::by_next;
        push_values(rule, S, "the row of R: a : s");
      } else {
        rule.shape = RewardRule::Shape::by_next_obs;
        push_values(rule, S * O, "the matrix of R: a : s");
      }
      return;
    }
    lexer_.take();
    rule.next = reference(states_, "R: a : s :").value_or(any);
    if (mdp_) {
      push_values(rule, 1, "R: a : s : s'");
      return;
    }
    if (lexer_.peek().kind != Kind::colon) {
      rule.shape = RewardRule::Shape::by_obs;
      push_values(rule, O, "the row of R: a : s : s'");
      return;
    }
    lexer_.take();
    rule.obs = reference(observations_, "R: a : s : s' :").value_or(any);
    push_values(rule, 1, "R: a : s : s' : o");
  }

  void push_values(RewardRule rule, std::size_t count, std::string_view what) {
    rule.values = reward_pool_.size();
    if (count == 1) {
      reward_pool_.push_back(signed_number("a reward after " + std::string(what)));
    } else {
      numbers(count, what, [&](std::size_t, double v) { reward_pool_.push_back(v); });
    }
    reward_rules_.push_back(rule);
  }

  // ---- the model -----------------------------------------------------------------------

  std::string row_name(std::string_view table, std::size_t r) const {
    const std::size_t S = states_.size();
    const std::string& s = states_.names[r % S];
    const std::string& a = actions_.names[r / S];
    return std::string(table) + "(. | " + s + ", " + a + ")";
  }

  void check_rows(const std::vector<Row>& rows, const std::vector<Location>& written,
                  std::string_view table, std::string_view spec) const {
    for (std::size_t r = 0; r < rows.size(); ++r) {
      double sum = 0.0;
      for (const Outcome& e : rows[r]) sum += e.probability;
      if (std::abs(sum - 1.0) <= kTolerance) continue;
      if (written[r].line == 0) {
        throw ParseError(source_, 0, 0,
                         row_name(table, r) + " sums to 0: no " + std::string(spec) +
                             " spec gives this row (every state needs a full row for every "
                             "action)");
      }
      fail(written[r], row_name(table, r) + " sums to " + syntax::shortest(sum) +
                           ", not 1 (within 1e-5); this is the last spec that wrote to it");
    }
  }

  /// The model asks R at every possible (s, a, s', o): bounded before it does.
  void check_outcomes() const {
    const std::size_t S = states_.size();
    std::size_t outcomes = 0;
    for (std::size_t r = 0; r < transitions_.size(); ++r) {
      const std::size_t a = r / S;
      for (const Outcome& e : transitions_[r]) {
        outcomes += observation_rows_[a * S + e.index].size();
      }
      if (outcomes > options_.limits.max_outcomes) {
        throw ParseError(source_, 0, 0,
                         "the model has more than " + std::to_string(options_.limits.max_outcomes) +
                             " possible outcomes (s, a, s', o), each with a reward "
                             "(ReadLimits::max_outcomes)");
      }
    }
  }

  LoadedModel build() {
    const std::size_t S = states_.size();
    if (mdp_) {
      // Observing the state reached: O(s' | s', a) = 1.
      for (std::size_t r = 0; r < observation_rows_.size(); ++r) {
        observation_rows_[r] = Row{{static_cast<std::uint32_t>(r % S), 1.0}};
      }
    }
    check_rows(transitions_, t_written_, "T", "T:");
    if (!mdp_) check_rows(observation_rows_, o_written_, "O", "O:");
    check_outcomes();

    TabularDefinition definition;
    const std::size_t O = observations_.size();  // before the names move out
    definition.state_names = std::move(states_.names);
    definition.action_names = std::move(actions_.names);
    definition.observation_names = std::move(observations_.names);
    definition.discount = discount_;
    definition.start = start_;
    definition.transitions = std::move(transitions_);
    definition.observations = std::move(observation_rows_);
    const auto rules = std::make_shared<const RewardRules>(
        std::move(reward_rules_), std::move(reward_pool_), S, O, costs_ ? -1.0 : 1.0);
    definition.reward = [rules](std::uint32_t a, std::uint32_t s, std::uint32_t next,
                                std::uint32_t o) { return (*rules)(a, s, next, o); };

    std::vector<Warning> warnings;
    std::optional<TabularModel> model;
    try {
      model.emplace(std::move(definition), options_.model);
    } catch (const InvalidArgument& e) {
      throw ParseError(source_, 0, 0, e.what());
    }
    if (costs_) {
      warnings.push_back({source_, values_at_.line, values_at_.column,
                          "values: cost: the costs were negated, so the model's rewards are "
                          "minus the file's costs"});
    }
    if (model->start_renormalised()) {
      double sum = 0.0;
      for (const double p : start_) sum += p;
      warnings.push_back({source_, start_location_.line, start_location_.column,
                          "the start belief sums to " + syntax::shortest(sum) +
                              " (within 1e-5 of 1): renormalised"});
    }
    const std::size_t rows = model->renormalised_rows() - (model->start_renormalised() ? 1 : 0);
    if (rows > 0) {
      warnings.push_back({source_, 0, 0,
                          (rows == 1 ? std::string("1 T or O row") + " sums"
                                     : std::to_string(rows) + " T and O rows sum") +
                              " to 1 only within 1e-5: renormalised"});
    }
    return LoadedModel{std::move(*model), std::move(warnings)};
  }

  std::string source_;
  Lexer lexer_;
  const ReadOptions& options_;

  bool discount_given_ = false;
  Location discount_at_;
  double discount_ = 1.0;
  bool values_given_ = false;
  Location values_at_;
  bool costs_ = false;
  Elements states_;
  Elements actions_;
  Elements observations_;
  bool mdp_ = false;

  std::vector<double> start_;
  bool start_seen_ = false;
  Location start_location_;

  std::vector<Row> transitions_;
  std::vector<Row> observation_rows_;
  std::vector<Location> t_written_;
  std::vector<Location> o_written_;
  std::size_t entries_ = 0;
  std::vector<RewardRule> reward_rules_;
  std::vector<double> reward_pool_;
};

}  // namespace

LoadedModel parse_pomdp(std::string_view text, std::string_view source,
                        const ReadOptions& options) {
  if (text.size() > options.limits.max_bytes) {
    throw ParseError(std::string(source), 0, 0,
                     "the text is larger than the limit of " +
                         std::to_string(options.limits.max_bytes) +
                         " bytes (ReadLimits::max_bytes)");
  }
  return Parser(text, source, options).parse();
}

}  // namespace abt::pomdp_file
