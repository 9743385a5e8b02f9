#include "abt/solver.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stop_token>

#include "toy_models.hpp"

namespace {

using abt::Budget;
using abt::Solver;
using abt::SolverOptions;
using abt::testing::Coin;
using abt::testing::Corridor;
using abt::testing::SingleActionCorridor;

SolverOptions seeded(std::uint64_t seed) {
  SolverOptions o;
  o.seed = seed;
  return o;
}

TEST(Ucb, TriesEveryActionBeforeRepeatingOne) {
  Solver<Corridor> solver(Corridor{}, seeded(1));
  solver.improve(Budget::episodes(2));
  for (const auto& a : solver.root_actions()) EXPECT_EQ(a.visits, 1u);
}

TEST(Ucb, FollowsTheUcb1Formula) {
  // Depth 1 and deterministic rewards: Q0 = 1, Q1 = 0 exactly, so the counts
  // the solver reaches must be those of UCB1 replayed by hand.
  Corridor model;
  SolverOptions options = seeded(2);
  options.max_depth = 1;
  options.exploration = 2.0;
  Solver<Corridor> solver(model, options);
  constexpr int kEpisodes = 200;
  solver.improve(Budget::episodes(kEpisodes));

  double n[2] = {1, 1};
  const double q[2] = {1.0, 0.0};
  for (int e = 2; e < kEpisodes; ++e) {
    const double log_n = std::log(n[0] + n[1]);
    const double s0 = q[0] + 2.0 * std::sqrt(log_n / n[0]);
    const double s1 = q[1] + 2.0 * std::sqrt(log_n / n[1]);
    n[s1 > s0 ? 1 : 0] += 1;
  }
  const auto root = solver.root_actions();
  EXPECT_EQ(root[0].visits, static_cast<std::size_t>(n[0]));
  EXPECT_EQ(root[1].visits, static_cast<std::size_t>(n[1]));
  EXPECT_DOUBLE_EQ(root[0].mean_return, 1.0);
  EXPECT_DOUBLE_EQ(root[1].mean_return, 0.0);
}

TEST(Ucb, ZeroExplorationIsGreedyOnceEveryActionIsTried) {
  SolverOptions options = seeded(3);
  options.max_depth = 1;
  options.exploration = 0.0;
  Solver<Corridor> solver(Corridor{}, options);
  solver.improve(Budget::episodes(50));
  const auto root = solver.root_actions();
  EXPECT_EQ(root[0].visits, 49u);
  EXPECT_EQ(root[1].visits, 1u);
  EXPECT_EQ(solver.best_action(), 0);
}

TEST(Backup, MeanOfTheEpisodesDiscountedReturns) {
  // One action, reward 1 a step, heuristic 5 at new leaves, discount 0.9:
  // episode k expands depth k, so its return is 1 + 0.9 + ... + 0.9^(k-1)
  // + 0.9^k * 5.
  SingleActionCorridor model;
  model.leaf = 5.0;
  Solver<SingleActionCorridor> solver(model, seeded(4));
  double sum = 0.0;
  for (int k = 1; k <= 4; ++k) {
    solver.improve(Budget::episodes(1));
    double g = std::pow(0.9, k) * 5.0;
    for (int i = 0; i < k; ++i) g += std::pow(0.9, i);
    sum += g;
    EXPECT_NEAR(solver.root_value(), sum / k, 1e-12) << "after episode " << k;
  }
}

TEST(Backup, DepthLimitValuesTheHorizonAtZero) {
  SingleActionCorridor model;
  model.leaf = 5.0;
  SolverOptions options = seeded(5);
  options.max_depth = 3;
  Solver<SingleActionCorridor> solver(model, options);
  solver.improve(Budget::episodes(10));
  // Episodes 1 and 2 end at new leaves (heuristic), the rest at the horizon.
  const double expected = (1 + 0.9 * 5 + 1 + 0.9 + 0.81 * 5 + 8 * (1 + 0.9 + 0.81)) / 10;
  EXPECT_NEAR(solver.root_value(), expected, 1e-12);
  EXPECT_EQ(solver.stats().belief_nodes, 4u);
}

TEST(Backup, DiscountCutoffActsAsADepthLimit) {
  SingleActionCorridor model;
  SolverOptions options = seeded(5);
  options.discount_cutoff = 0.8;  // 0.9^2 = 0.81 >= 0.8 > 0.9^3: depth 3
  Solver<SingleActionCorridor> solver(model, options);
  solver.improve(Budget::episodes(20));
  EXPECT_EQ(solver.stats().belief_nodes, 4u);
}

TEST(Solver, BestActionHasTheHighestMeanReturn) {
  Solver<Corridor> solver(Corridor{}, seeded(6));
  solver.improve(Budget::episodes(300));
  const auto root = solver.root_actions();
  ASSERT_TRUE(solver.best_action().has_value());
  const auto best = *solver.best_action();
  EXPECT_EQ(best, 0);
  EXPECT_GT(root[0].mean_return, root[1].mean_return);
  EXPECT_DOUBLE_EQ(solver.root_value(), root[0].mean_return);
}

TEST(Solver, NoActionBeforeAnyEpisode) {
  Solver<Coin> solver(Coin{}, seeded(7));
  EXPECT_FALSE(solver.best_action().has_value());
  EXPECT_TRUE(std::isnan(solver.root_value()));
}

TEST(Solver, EveryHistoryHasOneEntryAtTheRoot) {
  Solver<Coin> solver(Coin{}, seeded(8));
  solver.improve(Budget::episodes(500));
  auto s = solver.stats();
  EXPECT_EQ(s.histories, s.root_particles);
  solver.update(0, 1);
  s = solver.stats();
  EXPECT_EQ(s.histories, s.root_particles);
}

TEST(Update, KeepsTheBeliefTheObservationImplies) {
  // After one peek that says 1, P(coin = 1) = 0.9.
  SolverOptions options = seeded(9);
  options.min_particles = 4000;
  Solver<Coin> solver(Coin{}, options);
  solver.improve(Budget::episodes(2000));
  const auto result = solver.update(0, 1);
  EXPECT_NE(result.status, abt::UpdateStatus::depleted);
  const auto particles = solver.root_particles();
  ASSERT_GE(particles.size(), 4000u);
  const double ones = static_cast<double>(std::count(particles.begin(), particles.end(), 1));
  // Standard error sqrt(0.9 * 0.1 / 4000) = 0.0047; allow 4 of them.
  EXPECT_NEAR(ones / static_cast<double>(particles.size()), 0.9, 0.019);
}

TEST(Update, PrunesWhatIsNoLongerReachable) {
  Solver<Coin> solver(Coin{}, seeded(10));
  solver.improve(Budget::episodes(3000));
  const auto before = solver.stats();
  solver.update(0, 0);
  const auto after = solver.stats();
  EXPECT_LT(after.belief_nodes, before.belief_nodes);
  EXPECT_LT(after.history_entries, before.history_entries);
  // The kept subtree is one of the peek's two children's: about half of the
  // peek's share of the tree, never all of it.
  EXPECT_LT(after.belief_nodes, before.belief_nodes * 3 / 4);
}

TEST(Update, ReportsAnUnseenObservationAndSamplesANewBelief) {
  SolverOptions options = seeded(11);
  options.min_particles = 500;
  Solver<Coin> solver(Coin{}, options);
  const auto result = solver.update(0, 1);  // no episode ever peeked
  EXPECT_EQ(result.status, abt::UpdateStatus::unseen_observation);
  EXPECT_EQ(result.particles, 500u);
  EXPECT_EQ(result.added, 500u);
}

TEST(Update, ReportsDepletionForAnImpossibleObservation) {
  Solver<abt::testing::BiasedCoin> solver(abt::testing::BiasedCoin{}, seeded(12));
  solver.improve(Budget::episodes(200));
  const auto result = solver.update(0, 1);
  EXPECT_EQ(result.status, abt::UpdateStatus::depleted);
  EXPECT_EQ(result.particles, 0u);
  const auto improved = solver.improve(Budget::episodes(10));
  EXPECT_EQ(improved.status, abt::ImproveStatus::no_particles);
  EXPECT_EQ(improved.episodes, 0u);
  EXPECT_FALSE(solver.best_action().has_value());
}

TEST(Update, FallsBackToTheModelsParticleGeneration) {
  SolverOptions options = seeded(13);
  options.min_particles = 300;
  Solver<abt::testing::GeneratingCoin> solver(abt::testing::GeneratingCoin{}, options);
  solver.improve(Budget::episodes(200));
  const auto result = solver.update(0, 1);
  EXPECT_EQ(result.status, abt::UpdateStatus::unseen_observation);
  EXPECT_EQ(result.particles, 300u);
  for (int s : solver.root_particles()) EXPECT_EQ(s, 1);
}

/// The 300 root particles after reading 20 off a Dial of the given spread
/// (an observation no episode saw).
std::vector<int> dial_after_reading_20(double spread, std::uint64_t seed) {
  SolverOptions options = seeded(seed);
  options.min_particles = 300;
  Solver<abt::testing::Dial> solver(abt::testing::Dial{.spread = spread}, options);
  solver.improve(Budget::episodes(400));
  const auto result = solver.update(0, 20);
  EXPECT_EQ(result.status, abt::UpdateStatus::unseen_observation);
  EXPECT_EQ(result.particles, 300u);
  return solver.root_particles();
}

TEST(Update, WeightsOnlyAsManyParticlesAsTheirEffectiveSizeAndGeneratesTheRest) {
  // Reading 20 off a dial at 0..9 (spread 1): of the 300 prior states drawn
  // the weighting keeps the 9s alone (an 8 weighs e^-11.5 as much), about a
  // tenth of them, an effective sample of that many. Those stay; the model
  // generates the rest (20s), not 300 copies of the 9s.
  const std::vector<int> particles = dial_after_reading_20(1.0, 15);
  const auto nines = std::count(particles.begin(), particles.end(), 9);
  EXPECT_EQ(nines + std::count(particles.begin(), particles.end(), 20), 300);
  // Binomial(300, 0.1): 30 +- 5.2; allow three standard deviations.
  EXPECT_GE(nines, 15);
  EXPECT_LE(nines, 46);
}

TEST(Update, KeepsTheWeightedBeliefWhenItsWeightsAreEven) {
  // A reading 1000 wide weighs every dial position nearly alike: the
  // weighting supports all 300 particles, and none is generated.
  const std::vector<int> particles = dial_after_reading_20(1000.0, 16);
  EXPECT_EQ(std::count(particles.begin(), particles.end(), 20), 0);
  EXPECT_GT(std::count(particles.begin(), particles.end(), 0), 0);
  EXPECT_GT(std::count(particles.begin(), particles.end(), 9), 0);
}

TEST(Update, ReportsABeliefItCouldNotFillUp) {
  // One rejection attempt per missing particle, for an observation seen one
  // time in twenty: the child exists but stays below min_particles.
  SolverOptions options = seeded(23);
  options.exploration = 30.0;  // the reward span: peeks are tried often
  options.min_particles = 400;
  options.replenish_attempts_per_particle = 1;
  Solver<abt::testing::RareCoin> solver(abt::testing::RareCoin{}, options);
  solver.improve(Budget::episodes(3000));
  const auto result = solver.update(0, 1);
  EXPECT_EQ(result.status, abt::UpdateStatus::short_of_particles);
  EXPECT_GT(result.particles, 0u);
  EXPECT_LT(result.particles, 400u);
}

TEST(Update, MemoryDoesNotGrowStepOverStep) {
  // Every update keeps the subtree of one observation out of two and frees
  // the rest, so the tree settles near twice what one step of planning adds.
  abt::testing::FlipCorridor model;
  SolverOptions options = seeded(14);
  options.max_depth = 20;
  Solver<abt::testing::FlipCorridor> solver(model, options);
  std::size_t early = 0, late = 0;
  for (int step = 0; step < 40; ++step) {
    solver.improve(Budget::episodes(1000));
    const auto stats = solver.stats();
    std::size_t& peak = step < 10 ? early : late;
    peak = std::max(peak, stats.bytes);
    const auto result = solver.update(*solver.best_action(), step % 2);
    ASSERT_NE(result.status, abt::UpdateStatus::depleted);
    EXPECT_LT(solver.stats().history_entries, stats.history_entries);
  }
  EXPECT_LE(late, early * 3 / 2);
}

// The root actions' visits and the history entries of a Coin solver with
// `options` over three steps (its bookkeeping checked at each).
std::vector<std::size_t> coin_trace(const SolverOptions& options) {
  Solver<Coin> solver(Coin{}, options);
  std::vector<std::size_t> trace;
  for (int obs : {1, 1, 0}) {
    solver.improve(Budget::episodes(1500));
    abt::detail::check_consistency(solver);
    for (const auto& a : solver.root_actions()) trace.push_back(a.visits);
    trace.push_back(solver.stats().history_entries);
    solver.update(0, obs);
  }
  return trace;
}

TEST(Determinism, SameSeedSameTreeAndActions) {
  EXPECT_EQ(coin_trace(seeded(21)), coin_trace(seeded(21)));
  EXPECT_NE(coin_trace(seeded(21)), coin_trace(seeded(22)));
}

// The mean returns of Lottery's cashing actions after 1 + 499 episodes, round
// robin (an exploration constant that drowns the means): 100 each. The action
// of the first episode, which expands the root before any pairing, is left
// out. With `after_update`, at the belief after a wait that no episode took
// (a new root, its particles rejection-sampled).
std::vector<double> lottery_means(bool paired, std::uint64_t seed, bool after_update) {
  SolverOptions o = seeded(seed);
  o.exploration = 1e9;
  o.paired_root = paired;
  Solver<abt::testing::Lottery> solver(abt::testing::Lottery{}, o);
  if (after_update) {
    const abt::UpdateResult update = solver.update(4, 0);
    EXPECT_EQ(update.status, abt::UpdateStatus::unseen_observation);
    EXPECT_EQ(update.particles, 1000u);
  }
  solver.improve(Budget::episodes(1));
  const auto first = solver.best_action();
  solver.improve(Budget::episodes(499));
  abt::detail::check_consistency(solver);
  std::vector<double> means;
  for (const auto& a : solver.root_actions()) {
    EXPECT_EQ(a.visits, 100u);
    if (a.action != 4 && a.action != first) means.push_back(a.mean_return);
  }
  return means;
}

TEST(PairedRoot, EveryRootActionDrawsTheSameParticlesAndRandomNumbers) {
  for (const bool after_update : {false, true}) {
    const std::vector<double> paired = lottery_means(true, 5, after_update);
    ASSERT_GE(paired.size(), 3u);
    for (double mean : paired) EXPECT_EQ(mean, paired[0]);
    const std::vector<double> independent = lottery_means(false, 5, after_update);
    ASSERT_GE(independent.size(), 3u);
    EXPECT_NE(independent[0], independent[1]);
  }
}

TEST(PairedRoot, SameSeedSameTreeAndActions) {
  const auto paired = [](std::uint64_t seed) {
    SolverOptions o = seeded(seed);
    o.paired_root = true;
    return o;
  };
  EXPECT_EQ(coin_trace(paired(21)), coin_trace(paired(21)));
  EXPECT_NE(coin_trace(paired(21)), coin_trace(paired(22)));
  EXPECT_NE(coin_trace(paired(21)), coin_trace(seeded(21)));
}

TEST(PairedRoot, StillFindsTheBestAction) {
  SolverOptions o = seeded(9);
  o.exploration = 30.0;  // the reward span
  o.paired_root = true;
  Solver<Coin> solver(Coin{}, o);
  solver.improve(Budget::episodes(3000));
  EXPECT_EQ(solver.best_action(), 0);  // peek while unsure
  for (int obs : {1, 1}) {
    solver.update(0, obs);
    solver.improve(Budget::episodes(3000));
  }
  EXPECT_EQ(solver.best_action(), 2);  // two peeks said 1: guess 1
}

// Tickets after 1 + 300 episodes, round robin, paired unless told.
Solver<abt::testing::Tickets> played(abt::testing::Tickets tickets, std::uint64_t seed,
                                     double margin = 2.0, bool paired = true) {
  SolverOptions o = seeded(seed);
  o.exploration = 1e9;
  o.paired_root = paired;
  o.default_margin = margin;
  Solver<abt::testing::Tickets> solver(tickets, o);
  solver.improve(Budget::episodes(301));
  return solver;
}

int highest_mean(const Solver<abt::testing::Tickets>& solver) {
  const auto actions = solver.root_actions();
  return std::ranges::max(actions, {}, &Solver<abt::testing::Tickets>::ActionValue::mean_return).action;
}

TEST(DefaultAction, KeptUnlessAnotherIsSurelyBetter) {
  // Ticket 1 is no better than the default, but its spread makes its mean
  // the higher one in about half of the seeds. A one-sided test at two
  // standard errors takes it in about 2.3 % of them; at none, whenever it
  // did better on the paired draws.
  int noisy_highest = 0;
  int left_at_two = 0;
  int left_at_zero = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const auto solver = played({.offer_better = false}, seed);
    if (highest_mean(solver) == 1) ++noisy_highest;
    if (solver.best_action() != 0) ++left_at_two;
    if (played({.offer_better = false}, seed, 0.0).best_action() != 0) ++left_at_zero;
  }
  EXPECT_GE(noisy_highest, 5);
  EXPECT_LE(left_at_two, 2);
  EXPECT_GE(left_at_zero, 5);
}

TEST(DefaultAction, LeftForAnActionSurelyBetter) {
  // 0.5 more on every pair of draws: beyond any margin.
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    EXPECT_EQ(played({}, seed).best_action(), 2) << "seed " << seed;
    EXPECT_EQ(played({}, seed, 10.0).best_action(), 2) << "seed " << seed;
  }
}

TEST(DefaultAction, OnlyWithPairedRoot) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const auto solver = played({}, seed, 2.0, false);
    EXPECT_EQ(solver.best_action(), highest_mean(solver)) << "seed " << seed;
  }
}

TEST(DefaultAction, ADefaultOutsideTheActionsIsAModelError) {
  const auto solver = played({.offer_better = false, .default_ticket = 2}, 3);
  EXPECT_THROW((void)solver.best_action(), abt::ModelError);
}

TEST(Budget, RunsExactlyTheEpisodesAsked) {
  Solver<Coin> solver(Coin{}, seeded(15));
  const auto result = solver.improve(Budget::episodes(37));
  EXPECT_EQ(result.episodes, 37u);
  EXPECT_EQ(result.status, abt::ImproveStatus::budget_spent);
  EXPECT_GE(result.model_steps, 37u);
}

TEST(Budget, StopTokenEndsPlanning) {
  Solver<Coin> solver(Coin{}, seeded(16));
  std::stop_source source;
  source.request_stop();
  const auto result = solver.improve(Budget::episodes(1000).with_stop(source.get_token()));
  EXPECT_EQ(result.status, abt::ImproveStatus::stopped);
  EXPECT_EQ(result.episodes, 0u);
}

TEST(Budget, TimeBudgetsEnd) {
  Solver<Coin> solver(Coin{}, seeded(17));
  EXPECT_EQ(solver.improve(Budget::wall(std::chrono::milliseconds(2))).status,
            abt::ImproveStatus::budget_spent);
  EXPECT_EQ(solver.improve(Budget::cpu(std::chrono::milliseconds(2))).status,
            abt::ImproveStatus::budget_spent);
}

TEST(Budget, APastDeadlineIsSpentAtOnce) {
  using Clock = std::chrono::steady_clock;
  Solver<Coin> solver(Coin{}, seeded(25));
  const auto result = solver.improve(Budget::until(Clock::now() - std::chrono::seconds(1)));
  EXPECT_EQ(result.episodes, 0u);
  EXPECT_EQ(result.model_steps, 0u);
  EXPECT_EQ(result.status, abt::ImproveStatus::budget_spent);
  // "Now" is past by the time improve() reads the clock.
  EXPECT_EQ(solver.improve(Budget::until(Clock::now())).episodes, 0u);
  // Episodes asked for do not outlast the deadline: the first limit ends planning.
  Budget budget = Budget::until(Clock::now() - std::chrono::seconds(1));
  budget.max_episodes = 100;
  EXPECT_EQ(solver.improve(budget).episodes, 0u);
  EXPECT_FALSE(solver.best_action().has_value());
}

TEST(Budget, PlanningEndsAtTheDeadline) {
  using Clock = std::chrono::steady_clock;
  Solver<Coin> solver(Coin{}, seeded(26));
  const auto deadline = Clock::now() + std::chrono::milliseconds(5);
  const auto result = solver.improve(Budget::until(deadline));
  EXPECT_GE(Clock::now(), deadline);
  EXPECT_GT(result.episodes, 0u);
  EXPECT_EQ(result.status, abt::ImproveStatus::budget_spent);
  EXPECT_TRUE(Budget::until(deadline).bounded());
}

TEST(Budget, ADeadlineCombinesWithEpisodesAndAStopToken) {
  const auto far = std::chrono::steady_clock::now() + std::chrono::hours(1);
  Solver<Coin> solver(Coin{}, seeded(27));
  Budget episodes = Budget::until(far);
  episodes.max_episodes = 40;
  auto result = solver.improve(episodes);
  EXPECT_EQ(result.episodes, 40u);
  EXPECT_EQ(result.status, abt::ImproveStatus::budget_spent);

  std::stop_source source;
  Budget stoppable = Budget::until(far).with_stop(source.get_token());
  stoppable.max_episodes = 40;
  EXPECT_EQ(solver.improve(stoppable).episodes, 40u) << "a stop not requested ends nothing";
  source.request_stop();
  result = solver.improve(stoppable);
  EXPECT_EQ(result.episodes, 0u);
  EXPECT_EQ(result.status, abt::ImproveStatus::stopped);
}

TEST(Budget, UnboundedBudgetIsRefused) {
  Solver<Coin> solver(Coin{}, seeded(18));
  EXPECT_THROW(solver.improve(Budget{}), abt::InvalidArgument);
}

TEST(Options, InvalidValuesAreRefusedByName) {
  auto message = [](SolverOptions o) -> std::string {
    try {
      Solver<Coin> solver(Coin{}, o);
    } catch (const abt::InvalidArgument& e) {
      return e.what();
    }
    return "";
  };
  SolverOptions o;
  o.exploration = std::nan("");
  EXPECT_NE(message(o).find("exploration"), std::string::npos);
  o = {};
  o.max_depth = 0;
  EXPECT_NE(message(o).find("max_depth"), std::string::npos);
  o = {};
  o.discount_cutoff = 1.5;
  EXPECT_NE(message(o).find("discount_cutoff"), std::string::npos);
  // The values read as they were given (not "1.500000").
  EXPECT_NE(message(o).find("discount_cutoff is 1.5;"), std::string::npos) << message(o);
  o = {};
  o.exploration = -0.1;
  EXPECT_NE(message(o).find("exploration is -0.1;"), std::string::npos) << message(o);
  o = {};
  o.default_margin = -1.0;
  EXPECT_NE(message(o).find("default_margin is -1;"), std::string::npos) << message(o);
  o.default_margin = std::nan("");
  EXPECT_NE(message(o).find("default_margin"), std::string::npos) << message(o);
  o = {};
  o.leaf = abt::LeafValuation::heuristic;  // Coin has no heuristic
  EXPECT_NE(message(o).find("heuristic"), std::string::npos);
}

TEST(Options, DepthZeroIsRefusedLaterToo) {
  Solver<Coin> solver(Coin{}, seeded(24));
  EXPECT_THROW(solver.set_max_depth(0), abt::InvalidArgument);
}

TEST(ModelErrors, NanRewardIsReported) {
  Solver<abt::testing::NanReward> solver(abt::testing::NanReward{}, seeded(19));
  try {
    solver.improve(Budget::episodes(1));
    FAIL() << "no exception";
  } catch (const abt::ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("reward"), std::string::npos);
  }
}

TEST(Solver, TerminalBeliefOffersNoAction) {
  Corridor model;
  model.length = 1;
  Solver<Corridor> solver(model, seeded(20));
  solver.improve(Budget::episodes(10));
  solver.update(0, 0);
  const auto result = solver.improve(Budget::episodes(10));
  EXPECT_EQ(result.episodes, 10u);
  EXPECT_FALSE(solver.best_action().has_value());
}

}  // namespace
