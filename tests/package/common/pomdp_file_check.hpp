#pragma once
/// The abt::pomdp_file half of the package checks: Tiger as a .pomdp string and
/// as a POMDPX string, read with the component's readers (so its zlib and
/// pugixml dependencies are linked and used), written back, read from a file,
/// and planned with abt::Solver. As in classic_check.hpp, listening is optimal
/// from the uniform belief, so that is what a working planner must choose.

#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>
#include <string>
#include <system_error>

#include "abt/abt.hpp"
#include "abt/pomdp_file/read.hpp"
#include "abt/pomdp_file/tabular_model.hpp"
#include "abt/pomdp_file/write.hpp"

namespace pomdp_file_check {

inline constexpr const char* kTigerPomdp = R"(# Tiger (Kaelbling, Littman and Cassandra, 1998)
discount: 0.95
values: reward
states: tiger-left tiger-right
actions: listen open-left open-right
observations: obs-left obs-right
T: listen identity
T: open-left uniform
T: open-right uniform
O: listen
0.85 0.15
0.15 0.85
O: open-left uniform
O: open-right uniform
R: listen : * : * : * -1
R: open-left : tiger-left : * : * -100
R: open-left : tiger-right : * : * 10
R: open-right : tiger-left : * : * 10
R: open-right : tiger-right : * : * -100
)";

inline constexpr const char* kTigerPomdpx = R"(<?xml version="1.0"?>
<pomdpx version="0.1" id="tiger">
<Discount>0.95</Discount>
<Variable>
  <StateVar vnamePrev="state_0" vnameCurr="state_1" fullyObs="false">
    <ValueEnum>tiger-left tiger-right</ValueEnum>
  </StateVar>
  <ObsVar vname="obs_sensor"><ValueEnum>obs-left obs-right</ValueEnum></ObsVar>
  <ActionVar vname="action_agent"><ValueEnum>listen open-left open-right</ValueEnum></ActionVar>
  <RewardVar vname="reward_agent"/>
</Variable>
<InitialStateBelief>
  <CondProb><Var>state_0</Var><Parent>null</Parent><Parameter type="TBL">
    <Entry><Instance>-</Instance><ProbTable>0.5 0.5</ProbTable></Entry>
  </Parameter></CondProb>
</InitialStateBelief>
<StateTransitionFunction>
  <CondProb><Var>state_1</Var><Parent>action_agent state_0</Parent><Parameter type="TBL">
    <Entry><Instance>listen - -</Instance><ProbTable>identity</ProbTable></Entry>
    <Entry><Instance>open-left * *</Instance><ProbTable>0.5</ProbTable></Entry>
    <Entry><Instance>open-right * *</Instance><ProbTable>0.5</ProbTable></Entry>
  </Parameter></CondProb>
</StateTransitionFunction>
<ObsFunction>
  <CondProb><Var>obs_sensor</Var><Parent>action_agent state_1</Parent><Parameter type="TBL">
    <Entry><Instance>listen - -</Instance><ProbTable>0.85 0.15 0.15 0.85</ProbTable></Entry>
    <Entry><Instance>open-left * *</Instance><ProbTable>0.5</ProbTable></Entry>
    <Entry><Instance>open-right * *</Instance><ProbTable>0.5</ProbTable></Entry>
  </Parameter></CondProb>
</ObsFunction>
<RewardFunction>
  <Func><Var>reward_agent</Var><Parent>action_agent state_0</Parent><Parameter type="TBL">
    <Entry><Instance>listen *</Instance><ValueTable>-1</ValueTable></Entry>
    <Entry><Instance>open-left tiger-left</Instance><ValueTable>-100</ValueTable></Entry>
    <Entry><Instance>open-left tiger-right</Instance><ValueTable>10</ValueTable></Entry>
    <Entry><Instance>open-right tiger-left</Instance><ValueTable>10</ValueTable></Entry>
    <Entry><Instance>open-right tiger-right</Instance><ValueTable>-100</ValueTable></Entry>
  </Parameter></Func>
</RewardFunction>
</pomdpx>
)";

/// Whether `model` has Tiger's tables; prints the first difference.
inline bool has_tiger_tables(const abt::pomdp_file::TabularModel& model, const char* what) {
  using abt::pomdp_file::Action;
  using abt::pomdp_file::Observation;
  using abt::pomdp_file::State;
  if (model.state_count() != 2 || model.action_count() != 3 || model.observation_count() != 2) {
    std::printf("pomdp_file: %s has %zu states, %zu actions, %zu observations, not 2, 3, 2\n", what,
                model.state_count(), model.action_count(), model.observation_count());
    return false;
  }
  const std::optional<State> left = model.find_state("tiger-left");
  const std::optional<Action> listen = model.find_action("listen");
  const std::optional<Action> open_left = model.find_action("open-left");
  const std::optional<Observation> hear_left = model.find_observation("obs-left");
  if (!left || !listen || !open_left || !hear_left) {
    std::printf("pomdp_file: %s lacks one of Tiger's names\n", what);
    return false;
  }
  // Exact values: the readers parse 0.85, 0.5 and -100 as the nearest doubles
  // and rows that sum to 1 exactly are kept as they are.
  const bool tables =
      model.discount() == 0.95 && model.transition_probability(*left, *listen, *left) == 1.0 &&
      model.transition_probability(*left, *open_left, *left) == 0.5 &&
      model.observation_probability(*listen, *left, *hear_left) == 0.85 &&
      model.expected_reward(*left, *open_left) == -100.0 &&
      model.expected_reward(*left, *listen) == -1.0 && model.start_belief()[left->index] == 0.5;
  if (!tables) std::printf("pomdp_file: %s does not have Tiger's T, O, R or start\n", what);
  return tables;
}

inline int run_reader_check() {
  namespace pf = abt::pomdp_file;
  try {
    const pf::LoadedModel loaded = pf::parse_pomdp(kTigerPomdp, "tiger.pomdp");
    if (!has_tiger_tables(loaded.model, "tiger.pomdp")) return 1;

    // Written and read back, through a file: read_model_file is the entry
    // point that links the gzip and POMDPX code.
    const std::filesystem::path path =
        std::filesystem::temp_directory_path() /
        ("abt-package-tiger-" + std::to_string(std::random_device{}()) + ".pomdp");
    {
      std::ofstream out(path);
      out << pf::to_pomdp_text(loaded.model);
    }
    const pf::LoadedModel again = pf::read_model_file(path);
    std::error_code ignored;
    std::filesystem::remove(path, ignored);
    if (!(again.model == loaded.model)) {
      std::puts("pomdp_file: the written and re-read Tiger differs from the original");
      return 1;
    }

    const pf::LoadedModel xml = pf::parse_pomdpx(kTigerPomdpx, "tiger.pomdpx");
    if (!has_tiger_tables(xml.model, "tiger.pomdpx")) return 1;

    abt::SolverOptions options;
    options.seed = 1;
    const abt::RewardRange range = loaded.model.reward_range();
    options.exploration = range.max - range.min;
    abt::Solver<pf::TabularModel> solver(loaded.model, options);
    solver.improve(abt::Budget::episodes(500));
    const std::optional<pf::Action> action = solver.best_action();
    if (!action) {
      std::puts("pomdp_file: no best action after 500 episodes");
      return 1;
    }
    std::printf("pomdp_file: first action %s\n", loaded.model.name(*action).c_str());
    if (*action != *loaded.model.find_action("listen")) {
      std::puts("pomdp_file: expected listen from the uniform belief");
      return 1;
    }
  } catch (const std::exception& e) {
    std::printf("pomdp_file: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace pomdp_file_check
