#pragma once
/// A consumer's-eye check of abt shared by the package tests: a two-state coin
/// guessing problem written against the public headers only, planned with
/// abt::Solver on a fixed seed and episode budget.
///
/// A coin lies heads or tails, unseen. Peeking costs 1 and reports the side
/// correctly with probability 0.85; guessing ends the problem with +10 when
/// right and -20 when wrong. From the uniform belief a blind guess is worth -5
/// while peeking first is worth several points more, so a working planner peeks
/// first; after two matching peeks guessing the other side is worth about -19
/// and no planner that has read its tree picks it.

#include <array>
#include <cstdio>
#include <optional>

#include "abt/abt.hpp"

namespace coin {

enum class Side { Heads, Tails, Done };
enum class Move { Peek, GuessHeads, GuessTails };
enum class Seen { Heads, Tails, Nothing };

struct Coin {
  using State = Side;
  using Action = Move;
  using Observation = Seen;

  static constexpr double kAccuracy = 0.85;

  [[nodiscard]] double discount() const { return 0.95; }

  [[nodiscard]] State sample_initial_state(abt::Rng& rng) const {
    return abt::bernoulli(rng, 0.5) ? Side::Heads : Side::Tails;
  }

  [[nodiscard]] bool is_terminal(const State& s) const { return s == Side::Done; }

  [[nodiscard]] std::array<Action, 3> actions(const State&) const {
    return {Move::Peek, Move::GuessHeads, Move::GuessTails};
  }

  [[nodiscard]] abt::Step<State, Observation> step(const State& s, const Action& a,
                                                   abt::Rng& rng) const {
    if (a == Move::Peek) {
      const bool truthful = abt::bernoulli(rng, kAccuracy);
      const bool heads = (s == Side::Heads) == truthful;
      return {.next_state = s,
              .observation = heads ? Seen::Heads : Seen::Tails,
              .reward = -1.0,
              .terminal = false};
    }
    const Side guess = a == Move::GuessHeads ? Side::Heads : Side::Tails;
    return {.next_state = Side::Done,
            .observation = Seen::Nothing,
            .reward = guess == s ? 10.0 : -20.0,
            .terminal = true};
  }

  [[nodiscard]] abt::RewardRange reward_range() const { return {.min = -20.0, .max = 10.0}; }
};

static_assert(abt::check_model<Coin>());

inline const char* name(Move m) {
  switch (m) {
    case Move::Peek: return "Peek";
    case Move::GuessHeads: return "GuessHeads";
    case Move::GuessTails: return "GuessTails";
  }
  return "?";
}

/// Plans on the coin problem; prints what it found and returns 0 when the
/// planner behaved, 1 otherwise (a process exit code).
inline int run_check() {
  const Coin model;
  abt::SolverOptions options;
  options.seed = 1;
  // UCB's exploration constant is in reward units: the span of the rewards
  // (30 here) explores enough that Peek is found for every seed tried (1..50).
  options.exploration = 30.0;
  abt::Solver<Coin> solver(model, options);

  solver.improve(abt::Budget::episodes(500));
  const std::optional<Move> first = solver.best_action();
  if (!first) {
    std::puts("coin: no best action after 500 episodes");
    return 1;
  }
  std::printf("coin: first action %s\n", name(*first));
  if (*first != Move::Peek) {
    std::puts("coin: expected Peek from the uniform belief");
    return 1;
  }

  for (int i = 0; i < 2; ++i) {
    solver.update(Move::Peek, Seen::Heads);
    solver.improve(abt::Budget::episodes(300));
  }
  const std::optional<Move> after = solver.best_action();
  if (!after) {
    std::puts("coin: no best action after two peeks");
    return 1;
  }
  std::printf("coin: after two heads %s\n", name(*after));
  if (*after == Move::GuessTails) {
    std::puts("coin: guessing tails after two heads is the worst action");
    return 1;
  }
  return 0;
}

}  // namespace coin
