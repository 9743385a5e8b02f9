// The names of the core's enums (to_string): one spelling each, the
// enumerator's own, so that every program prints the same words.

#include <gtest/gtest.h>

#include <string_view>
#include <utility>
#include <vector>

#include "abt/change.hpp"
#include "abt/simulate.hpp"
#include "abt/solver.hpp"

namespace {

template <class E>
void expect_names(const std::vector<std::pair<E, std::string_view>>& names) {
  for (const auto& [value, name] : names) EXPECT_EQ(abt::to_string(value), name);
  EXPECT_EQ(abt::to_string(static_cast<E>(names.size())), "invalid");
}

static_assert(abt::to_string(abt::UpdateStatus::ok) == "ok", "usable in constant expressions");

TEST(Names, UpdateStatus) {
  using abt::UpdateStatus;
  expect_names<UpdateStatus>({{UpdateStatus::ok, "ok"},
                              {UpdateStatus::replenished, "replenished"},
                              {UpdateStatus::short_of_particles, "short_of_particles"},
                              {UpdateStatus::unseen_observation, "unseen_observation"},
                              {UpdateStatus::depleted, "depleted"}});
}

TEST(Names, ImproveStatus) {
  using abt::ImproveStatus;
  expect_names<ImproveStatus>({{ImproveStatus::budget_spent, "budget_spent"},
                               {ImproveStatus::stopped, "stopped"},
                               {ImproveStatus::no_particles, "no_particles"}});
}

TEST(Names, LeafValuation) {
  using abt::LeafValuation;
  expect_names<LeafValuation>({{LeafValuation::automatic, "automatic"},
                               {LeafValuation::heuristic, "heuristic"},
                               {LeafValuation::rollout, "rollout"}});
}

TEST(Names, ChangeHandling) {
  using abt::ChangeHandling;
  expect_names<ChangeHandling>({{ChangeHandling::repair, "repair"},
                                {ChangeHandling::replay, "replay"},
                                {ChangeHandling::rebuild, "rebuild"}});
}

TEST(Names, EpisodeEnd) {
  using abt::EpisodeEnd;
  expect_names<EpisodeEnd>({{EpisodeEnd::terminal, "terminal"},
                            {EpisodeEnd::max_steps, "max_steps"},
                            {EpisodeEnd::depleted, "depleted"},
                            {EpisodeEnd::no_action, "no_action"}});
}

}  // namespace
