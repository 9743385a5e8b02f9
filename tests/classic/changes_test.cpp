// Model changes (abt/change.hpp) for Tag and RockSample: what each change does
// to the dynamics, the validation of bad changes, relocation, and above all
// the completeness of `affected`: every state whose dynamics differ after a
// change must carry the flag that says so. The completeness checks compare the
// model before and after the change from the same engine states, for every
// state and every action of a small map, so that no differing case escapes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "abt/change.hpp"
#include "abt/errors.hpp"
#include "abt/models/rocksample.hpp"
#include "abt/models/tag.hpp"

namespace {

using abt::Affected;
using abt::has;
using abt::models::RockSample;
using abt::models::RockSampleAction;
using abt::models::RockSampleCell;
using abt::models::RockSampleChange;
using abt::models::RockSampleObservation;
using abt::models::RockSampleState;
using abt::models::Tag;
using abt::models::TagAction;
using abt::models::TagCell;
using abt::models::TagChange;
using abt::models::TagState;

std::string flags_text(Affected flags) {
  std::string text;
  const auto add = [&](Affected flag, const char* name) {
    if (!has(flags, flag)) return;
    if (!text.empty()) text += "|";
    text += name;
  };
  add(Affected::reward, "reward");
  add(Affected::transition, "transition");
  add(Affected::observation, "observation");
  add(Affected::heuristic, "heuristic");
  add(Affected::deleted, "deleted");
  return text.empty() ? "none" : text;
}

void expect_invalid(auto change, const std::string& fragment) {
  try {
    change();
    ADD_FAILURE() << "no exception; expected one naming " << fragment;
  } catch (const abt::InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------------------
// Tag

constexpr TagCell cell(int row, int col) {
  return TagCell{static_cast<std::int8_t>(row), static_cast<std::int8_t>(col)};
}

std::string text(TagCell c) {
  return "(" + std::to_string(c.row) + ", " + std::to_string(c.col) + ")";
}

std::string text(const TagState& s) {
  return "robot " + text(s.robot) + " opponent " + text(s.opponent) + (s.tagged ? " tagged" : "");
}

std::string text(const TagChange& c) {
  return std::string(c.kind == TagChange::Kind::add_obstacles ? "add " : "remove ") + text(c.from) +
         "-" + text(c.to);
}

Tag changed_tag(std::initializer_list<TagChange> changes) {
  Tag tag;
  for (const TagChange& c : changes) tag.apply_change(c);
  return tag;
}

TEST(TagChanges, FreeCellsFollowTheMap) {
  EXPECT_EQ(Tag().free_cell_count(), 29);
  const Tag walled = changed_tag({TagChange::add_obstacles({3, 6}, {4, 6})});
  EXPECT_EQ(walled.free_cell_count(), 27);
  EXPECT_FALSE(walled.is_free(3, 6));
  EXPECT_FALSE(walled.is_free(4, 6));
  EXPECT_TRUE(walled.is_free(2, 6));
  const Tag opened = changed_tag({TagChange::remove_obstacles({0, 0}, {2, 0})});
  EXPECT_EQ(opened.free_cell_count(), 32);  // three wall cells opened
  EXPECT_EQ(changed_tag({TagChange::remove_obstacles({2, 0}, {2, 0})}).free_cell_count(), 30);
  EXPECT_TRUE(opened.is_free(0, 0));
  EXPECT_TRUE(opened.is_free(2, 0));
  EXPECT_FALSE(opened.is_free(0, 1));
  for (const Tag& tag : {walled, opened}) {
    int free = 0;
    for (int row = 0; row < Tag::kRows; ++row) {
      for (int col = 0; col < Tag::kCols; ++col) free += tag.is_free(row, col) ? 1 : 0;
    }
    EXPECT_EQ(free, tag.free_cell_count());
    ASSERT_EQ(tag.free_cells().size(), static_cast<std::size_t>(free));
    for (std::size_t i = 0; i < tag.free_cells().size(); ++i) {
      const TagCell c = tag.free_cells()[i];
      EXPECT_TRUE(tag.is_free(c.row, c.col));
      if (i > 0) {
        const TagCell b = tag.free_cells()[i - 1];
        EXPECT_TRUE(b.row < c.row || (b.row == c.row && b.col < c.col)) << "row-major at " << i;
      }
    }
  }
  // Adding walls where there are walls and removing none where there are
  // none change nothing.
  EXPECT_EQ(changed_tag({TagChange::add_obstacles({0, 0}, {1, 1})}).free_cell_count(), 29);
  EXPECT_EQ(changed_tag({TagChange::remove_obstacles({3, 0}, {4, 9})}).free_cell_count(), 29);
  // Removing every wall, then walling all but one cell.
  EXPECT_EQ(changed_tag({TagChange::remove_obstacles({0, 0}, {4, 9})}).free_cell_count(), 50);
  const Tag one = changed_tag(
      {TagChange::add_obstacles({0, 0}, {4, 8}), TagChange::add_obstacles({0, 9}, {3, 9})});
  ASSERT_EQ(one.free_cell_count(), 1);
  abt::Rng rng(1);
  for (int i = 0; i < 100; ++i) {
    const TagState s = one.sample_initial_state(rng);
    EXPECT_EQ(s.robot, cell(4, 9));
    EXPECT_EQ(s.opponent, cell(4, 9));
  }
}

TEST(TagChanges, MovesIntoANewWallAreBlocked) {
  const Tag tag = changed_tag({TagChange::add_obstacles({3, 6}, {4, 6})});
  EXPECT_EQ(tag.moved(cell(3, 5), TagAction::kEast), cell(3, 5));
  EXPECT_EQ(tag.moved(cell(3, 7), TagAction::kWest), cell(3, 7));
  EXPECT_EQ(tag.moved(cell(2, 6), TagAction::kSouth), cell(2, 6));
  EXPECT_EQ(tag.moved(cell(4, 5), TagAction::kEast), cell(4, 5));
  EXPECT_EQ(tag.moved(cell(3, 5), TagAction::kWest), cell(3, 4));  // untouched
  // The robot bumps (and pays the move), the opponent stays rather than enter.
  abt::Rng rng(2);
  const TagState s{cell(3, 5), cell(3, 7), false};
  const auto bump = tag.step(s, TagAction::kEast, rng);
  EXPECT_EQ(bump.next_state.robot, cell(3, 5));
  EXPECT_EQ(bump.reward, -1.0);
  for (int i = 0; i < 2000; ++i) {
    const auto result = tag.step(TagState{cell(3, 8), cell(3, 7), false}, TagAction::kTag, rng);
    EXPECT_NE(result.next_state.opponent, cell(3, 6));
  }
  const Tag opened = changed_tag({TagChange::remove_obstacles({0, 0}, {2, 0})});
  EXPECT_EQ(opened.moved(cell(3, 0), TagAction::kNorth), cell(2, 0));
  EXPECT_EQ(opened.moved(cell(0, 0), TagAction::kEast), cell(0, 0));  // (0, 1) is a wall
}

TEST(TagChanges, InitialStatesAndStepsStayOnFreeCells) {
  const Tag tag = changed_tag({TagChange::add_obstacles({3, 6}, {4, 6}),
                               TagChange::remove_obstacles({0, 0}, {2, 0}),
                               TagChange::add_obstacles({3, 2}, {4, 3})});
  abt::Rng rng(3);
  std::set<std::pair<int, int>> robots;
  for (int i = 0; i < 30000; ++i) {
    TagState s = tag.sample_initial_state(rng);
    ASSERT_TRUE(tag.is_free(s.robot.row, s.robot.col)) << text(s);
    ASSERT_TRUE(tag.is_free(s.opponent.row, s.opponent.col)) << text(s);
    robots.insert({s.robot.row, s.robot.col});
    for (int t = 0; t < 5 && !s.tagged; ++t) {
      s = tag.step(s, Tag::kActions[abt::uniform_index(rng, 5)], rng).next_state;
      ASSERT_TRUE(tag.is_free(s.robot.row, s.robot.col)) << text(s);
      ASSERT_TRUE(tag.is_free(s.opponent.row, s.opponent.col)) << text(s);
    }
  }
  EXPECT_EQ(robots.size(), static_cast<std::size_t>(tag.free_cell_count()));
}

TEST(TagChanges, AffectedFlagsOnHandPickedStates) {
  const TagChange wall = TagChange::add_obstacles({3, 6}, {4, 6});
  const Tag tag = changed_tag({wall});
  const auto flags = [&](TagState s) { return tag.affected(wall, s); };
  EXPECT_EQ(flags({cell(3, 6), cell(0, 5), false}), Affected::deleted);
  EXPECT_EQ(flags({cell(0, 5), cell(4, 6), false}), Affected::deleted);
  EXPECT_EQ(flags({cell(4, 6), cell(4, 6), true}), Affected::deleted);      // tagged there
  EXPECT_EQ(flags({cell(3, 5), cell(0, 5), false}), Affected::transition);  // robot west
  // The opponent east of the wall: it flees the robot, into the wall only when
  // the robot is east of it.
  EXPECT_EQ(flags({cell(4, 9), cell(4, 7), false}), Affected::transition);
  EXPECT_EQ(flags({cell(0, 5), cell(4, 7), false}), Affected::none);
  EXPECT_EQ(flags({cell(2, 6), cell(4, 0), false}), Affected::transition);  // robot north
  EXPECT_EQ(flags({cell(2, 5), cell(4, 0), false}), Affected::none);        // diagonal only
  EXPECT_EQ(flags({cell(4, 0), cell(3, 1), false}), Affected::none);        // far away
  EXPECT_EQ(flags({cell(3, 5), cell(3, 5), true}), Affected::none);         // terminal

  const TagChange opening = TagChange::remove_obstacles({0, 0}, {2, 0});
  const Tag opened = changed_tag({opening});
  EXPECT_EQ(opened.affected(opening, {cell(3, 0), cell(4, 9), false}), Affected::transition);
  EXPECT_EQ(opened.affected(opening, {cell(4, 9), cell(3, 0), false}), Affected::transition);
  EXPECT_EQ(opened.affected(opening, {cell(4, 0), cell(4, 9), false}), Affected::none);
  EXPECT_EQ(opened.affected(opening, {cell(3, 0), cell(3, 0), true}), Affected::none);
  EXPECT_EQ(opened.affected(opening, {cell(1, 0), cell(4, 9), false}), Affected::transition);
}

/// Every state over the cells free before or after `change` is applied to
/// `before`, every action, `kSamples` draws each: whatever differs must be
/// flagged. Returns how many states got each flag, for a sanity check.
std::string text(const RockSampleState& s);  // below, with the RockSample tests

/// Steps `before` and `after` from `s` with `a`, `samples` times, on two
/// engines in step (the models draw alike, so each pair of steps starts from
/// one engine state and only a real difference shows), and requires the
/// `transition` flag wherever the next state or the end differs and `reward`
/// wherever the reward does; `also(old_step, new_step)` checks the rest.
template <class M, class Also>
void expect_step_differences_flagged(const M& before, const M& after, const typename M::State& s,
                                     const typename M::Action& a, Affected flags, abt::Rng first,
                                     int samples, const std::string& where, Also also) {
  abt::Rng second = first;
  for (int sample = 0; sample < samples; ++sample) {
    const auto old_step = before.step(s, a, first);
    const auto new_step = after.step(s, a, second);
    if (!(old_step.next_state == new_step.next_state) || old_step.terminal != new_step.terminal) {
      EXPECT_TRUE(has(flags, Affected::transition))
          << where << ", " << to_string(a) << ": next state " << text(old_step.next_state)
          << " became " << text(new_step.next_state);
    }
    if (old_step.reward != new_step.reward) {
      EXPECT_TRUE(has(flags, Affected::reward)) << where << ", " << to_string(a) << ": reward "
                                                << old_step.reward << " became " << new_step.reward;
    }
    also(old_step, new_step);
  }
}

std::map<std::string, int> check_tag_flags(const Tag& before, const TagChange& change) {
  // Every branch of a step has probability >= 0.2: one is missed with
  // probability 0.8^100.
  constexpr int kSamples = 100;
  Tag after = before;
  after.apply_change(change);
  std::vector<TagCell> cells;
  for (int row = 0; row < Tag::kRows; ++row) {
    for (int col = 0; col < Tag::kCols; ++col) {
      if (before.is_free(row, col) || after.is_free(row, col)) cells.push_back(cell(row, col));
    }
  }
  std::vector<TagState> states;
  for (const TagCell r : cells) {
    for (const TagCell o : cells) states.push_back({r, o, false});
    states.push_back({r, r, true});
  }
  const auto valid = [](const Tag& m, const TagState& s) {
    return m.is_free(s.robot.row, s.robot.col) && m.is_free(s.opponent.row, s.opponent.col);
  };
  std::map<std::string, int> counts;
  for (const TagState& s : states) {
    const Affected flags = after.affected(change, s);
    ++counts[flags_text(flags)];
    const std::string where = text(change) + ", " + text(s) + " (" + flags_text(flags) + ")";
    if (valid(before, s) && !valid(after, s)) {
      EXPECT_TRUE(has(flags, Affected::deleted)) << where << ": can no longer occur";
    }
    if (valid(after, s)) {
      EXPECT_FALSE(has(flags, Affected::deleted)) << where << ": still possible";
    } else {
      continue;
    }
    if (!valid(before, s)) continue;  // a new state: no stored entry can hold it
    EXPECT_EQ(before.heuristic_value(s) != after.heuristic_value(s),
              has(flags, Affected::heuristic))
        << where;
    for (const TagAction a : Tag::kActions) {
      // The draws do not depend on the walls: the engines stay in step.
      const abt::Rng engine(static_cast<std::uint64_t>(static_cast<int>(a)) + 1);
      expect_step_differences_flagged(
          before, after, s, a, flags, engine, kSamples, where,
          [&](const auto& old_step, const auto& new_step) {
            if (old_step.next_state == new_step.next_state &&
                !(old_step.observation == new_step.observation)) {
              EXPECT_TRUE(has(after.affected(change, new_step.next_state), Affected::observation))
                  << where << ", " << to_string(a) << ": observation of "
                  << text(new_step.next_state);
            }
          });
    }
  }
  return counts;
}

TEST(TagChanges, FlagsAreComplete) {
  const Tag standard;
  const std::vector<TagChange> changes = {
      TagChange::add_obstacles({3, 6}, {4, 6}),    TagChange::remove_obstacles({0, 0}, {2, 0}),
      TagChange::add_obstacles({0, 5}, {0, 7}),    TagChange::add_obstacles({3, 0}, {4, 4}),
      TagChange::remove_obstacles({0, 0}, {2, 9}), TagChange::add_obstacles({2, 6}, {2, 6}),
      TagChange::remove_obstacles({4, 4}, {4, 4}), TagChange::add_obstacles({0, 0}, {1, 1}),
      TagChange::add_obstacles({4, 9}, {4, 9}),    TagChange::remove_obstacles({1, 4}, {1, 4}),
  };
  for (const TagChange& change : changes) {
    const auto counts = check_tag_flags(standard, change);
    EXPECT_GT(counts.count("none") != 0 ? counts.at("none") : 0, 0) << text(change);
  }
  // From a changed map: a wall taken down again, part of it, or widened.
  const Tag walled = changed_tag({TagChange::add_obstacles({3, 6}, {4, 6})});
  check_tag_flags(walled, TagChange::remove_obstacles({3, 6}, {4, 6}));
  check_tag_flags(walled, TagChange::remove_obstacles({3, 6}, {3, 6}));
  check_tag_flags(walled, TagChange::add_obstacles({3, 5}, {4, 7}));
}

TEST(TagChanges, InvalidChangesThrowAndChangeNothing) {
  const Tag pristine = changed_tag({TagChange::add_obstacles({3, 6}, {4, 6})});
  Tag tag = pristine;
  expect_invalid(
      [&] {
        tag.apply_change(TagChange::add_obstacles({5, 0}, {5, 0}));
      },
      "cell (5, 0) is outside the 5 x 10 map");
  expect_invalid(
      [&] {
        tag.apply_change(TagChange::remove_obstacles({-1, 3}, {0, 3}));
      },
      "cell (-1, 3)");
  expect_invalid(
      [&] {
        tag.apply_change(TagChange::add_obstacles({0, 0}, {0, 10}));
      },
      "cell (0, 10)");
  expect_invalid(
      [&] {
        tag.apply_change(TagChange::add_obstacles({4, 6}, {3, 6}));
      },
      "from (4, 6) to (3, 6) is empty");
  expect_invalid(
      [&] {
        tag.apply_change(TagChange::remove_obstacles({3, 7}, {3, 6}));
      },
      "from (3, 7) to (3, 6) is empty");
  expect_invalid(
      [&] {
        tag.apply_change(TagChange::add_obstacles({0, 0}, {4, 9}));
      },
      "would leave no free cell");
  expect_invalid(
      [&] {
        tag.apply_change(TagChange{static_cast<TagChange::Kind>(7), cell(0, 0), cell(0, 0)});
      },
      "unknown change kind 7");
  // The model behaves exactly as before.
  ASSERT_EQ(tag.free_cell_count(), pristine.free_cell_count());
  for (int row = 0; row < Tag::kRows; ++row) {
    for (int col = 0; col < Tag::kCols; ++col) {
      EXPECT_EQ(tag.is_free(row, col), pristine.is_free(row, col));
    }
  }
  abt::Rng a(4);
  abt::Rng b(4);
  for (int i = 0; i < 2000; ++i) {
    const TagState s = tag.sample_initial_state(a);
    ASSERT_TRUE(s == pristine.sample_initial_state(b));
    for (const TagAction action : Tag::kActions) {
      const auto x = tag.step(s, action, a);
      const auto y = pristine.step(s, action, b);
      ASSERT_TRUE(x.next_state == y.next_state && x.observation == y.observation &&
                  x.reward == y.reward);
    }
  }
}

TEST(TagChanges, RelocateMovesOutOfWallsToTheNearestFreeCells) {
  const Tag tag = changed_tag({TagChange::add_obstacles({3, 6}, {4, 6})});
  abt::Rng rng(5);
  constexpr int kDraws = 30000;
  std::map<std::pair<int, int>, int> robot;
  std::map<std::pair<int, int>, int> opponent;
  for (int i = 0; i < kDraws; ++i) {
    const TagState moved_robot = tag.relocate({cell(3, 6), cell(0, 5), false}, rng);
    EXPECT_EQ(moved_robot.opponent, cell(0, 5));
    ++robot[{moved_robot.robot.row, moved_robot.robot.col}];
    const TagState moved_opponent = tag.relocate({cell(0, 5), cell(4, 6), false}, rng);
    EXPECT_EQ(moved_opponent.robot, cell(0, 5));
    ++opponent[{moved_opponent.opponent.row, moved_opponent.opponent.col}];
  }
  // (3, 6): free neighbours (2, 6), (3, 5), (3, 7); (4, 6): (4, 5), (4, 7).
  ASSERT_EQ(robot.size(), 3U);
  for (const auto& where : {std::pair{2, 6}, std::pair{3, 5}, std::pair{3, 7}}) {
    EXPECT_NEAR(static_cast<double>(robot[where]) / kDraws, 1.0 / 3.0, 0.02);
  }
  ASSERT_EQ(opponent.size(), 2U);
  for (const auto& where : {std::pair{4, 5}, std::pair{4, 7}}) {
    EXPECT_NEAR(static_cast<double>(opponent[where]) / kDraws, 0.5, 0.02);
  }

  // Deep inside a wall: the nearest free cell, through the wall.
  const Tag block = changed_tag({TagChange::add_obstacles({3, 0}, {4, 4})});
  EXPECT_EQ(block.relocate({cell(4, 0), cell(4, 9), false}, rng).robot, cell(4, 5));
  EXPECT_EQ(block.relocate({cell(3, 2), cell(4, 9), false}, rng).robot, cell(3, 5));
  // A tagged state keeps the two together.
  const TagState tagged = block.relocate({cell(4, 4), cell(4, 4), true}, rng);
  EXPECT_EQ(tagged.robot, cell(4, 5));
  EXPECT_EQ(tagged.opponent, cell(4, 5));
  EXPECT_TRUE(tagged.tagged);
  // Every state with something in a wall ends on free cells; a state with
  // nothing in a wall stays as it is, without a draw.
  for (int row = 0; row < Tag::kRows; ++row) {
    for (int col = 0; col < Tag::kCols; ++col) {
      const TagState s = block.relocate({cell(row, col), cell(4 - row, 9 - col), false}, rng);
      EXPECT_TRUE(block.is_free(s.robot.row, s.robot.col)) << text(s);
      EXPECT_TRUE(block.is_free(s.opponent.row, s.opponent.col)) << text(s);
    }
  }
  const abt::Rng before = rng;
  const TagState free_state{cell(3, 5), cell(4, 9), false};
  EXPECT_EQ(block.relocate(free_state, rng), free_state);
  EXPECT_TRUE(rng == before);
}

// ---------------------------------------------------------------------------
// RockSample

RockSampleState at(int row, int col, std::uint16_t good) {
  return RockSampleState{static_cast<std::int8_t>(row), static_cast<std::int8_t>(col), good};
}

std::string text(const RockSampleState& s) {
  return "rover (" + std::to_string(s.row) + ", " + std::to_string(s.col) + ") good " +
         std::to_string(s.good);
}

std::string text(const RockSampleChange& c) {
  const auto cell_text = [](RockSampleCell x) {
    return "(" + std::to_string(x.row) + ", " + std::to_string(x.col) + ")";
  };
  switch (c.kind) {
    case RockSampleChange::Kind::rock_value:
      return "rock_value " + std::to_string(c.rock) + " " + std::to_string(c.value);
    case RockSampleChange::Kind::move_rock:
      return "move_rock " + std::to_string(c.rock) + " to " + cell_text(c.to);
    case RockSampleChange::Kind::forbid_cells:
      return "forbid " + cell_text(c.from) + "-" + cell_text(c.to);
    case RockSampleChange::Kind::allow_cells:
      return "allow " + cell_text(c.from) + "-" + cell_text(c.to);
  }
  return "?";
}

RockSample changed(RockSample model, std::initializer_list<RockSampleChange> changes) {
  for (const RockSampleChange& c : changes) model.apply_change(c);
  return model;
}

std::vector<RockSampleAction> all_actions(const RockSample& model) {
  std::vector<RockSampleAction> out = {RockSampleAction::north(), RockSampleAction::east(),
                                       RockSampleAction::south(), RockSampleAction::west(),
                                       RockSampleAction::sample()};
  // One CHECK beyond the last rock: the illegal CHECK has its dynamics too.
  for (int k = 0; k <= model.rock_count(); ++k) out.push_back(RockSampleAction::check(k));
  return out;
}

std::vector<RockSampleAction> actions_at(const RockSample& model, const RockSampleState& s) {
  const auto span = model.actions(s);
  return {span.begin(), span.end()};
}

TEST(RockSampleChanges, RockValueChangesTheSampleRewardOnThatRocksCellOnly) {
  const RockSample standard(7, 8);
  const RockSampleChange change = RockSampleChange::rock_value(2, 25.0);  // rock 2 at (2, 2)
  const RockSample model = changed(standard, {change});
  EXPECT_EQ(model.rock_reward(2), 25.0);
  EXPECT_EQ(model.rock_reward(3), 10.0);
  abt::Rng rng(1);
  EXPECT_EQ(model.step(at(2, 2, 0b100), RockSampleAction::sample(), rng).reward, 25.0);
  EXPECT_EQ(model.step(at(2, 2, 0), RockSampleAction::sample(), rng).reward, -10.0);
  EXPECT_EQ(model.step(at(2, 3, 0b1000), RockSampleAction::sample(), rng).reward, 10.0);
  EXPECT_EQ(model.reward_range().max, 25.0);
  EXPECT_EQ(model.reward_range().min, -100.0);
  EXPECT_EQ(changed(standard, {RockSampleChange::rock_value(2, -500.0)}).reward_range().min,
            -500.0);
  // The heuristic now values rock 2 at 25, and nothing else changes.
  EXPECT_GT(model.heuristic_value(at(2, 1, 0b100)), standard.heuristic_value(at(2, 1, 0b100)));
  EXPECT_EQ(model.heuristic_value(at(2, 1, 0b1011)), standard.heuristic_value(at(2, 1, 0b1011)));

  EXPECT_EQ(model.affected(change, at(2, 2, 0b100)), Affected::reward | Affected::heuristic);
  EXPECT_EQ(model.affected(change, at(2, 2, 0b011)), Affected::none);
  EXPECT_EQ(model.affected(change, at(0, 0, 0b100)), Affected::heuristic);
  EXPECT_EQ(model.affected(change, at(2, 3, 0b1000)), Affected::none);
  EXPECT_EQ(model.affected(change, at(2, 7, 0b100)), Affected::none);  // left through the exit
}

TEST(RockSampleChanges, MoveRockMovesSamplingAndChangesCheckAccuracy) {
  const RockSample standard(7, 8);
  const RockSampleChange change = RockSampleChange::move_rock(0, {0, 0});  // from (0, 1)
  const RockSample model = changed(standard, {change});
  EXPECT_EQ(model.rocks()[0], (RockSampleCell{0, 0}));
  EXPECT_EQ(model.rock_at({0, 0}), 0);
  EXPECT_EQ(model.rock_at({0, 1}), -1);
  EXPECT_DOUBLE_EQ(standard.sensor_accuracy({0, 0}, 0), (1.0 + std::pow(2.0, -0.05)) / 2.0);
  EXPECT_EQ(model.sensor_accuracy({0, 0}, 0), 1.0);
  EXPECT_EQ(model.sensor_accuracy({6, 6}, 1), standard.sensor_accuracy({6, 6}, 1));
  abt::Rng rng(2);
  for (int i = 0; i < 1000; ++i) {
    EXPECT_EQ(model.step(at(0, 0, 1), RockSampleAction::check(0), rng).observation,
              RockSampleObservation::kGood);
  }
  const auto sample_new = model.step(at(0, 0, 1), RockSampleAction::sample(), rng);
  EXPECT_EQ(sample_new.reward, 10.0);
  EXPECT_EQ(sample_new.next_state.good, 0);
  const auto sample_old = model.step(at(0, 1, 1), RockSampleAction::sample(), rng);
  EXPECT_EQ(sample_old.reward, RockSample::kIllegalReward);
  EXPECT_EQ(sample_old.next_state.good, 1);
  // SAMPLE moves with the rock in the legal actions.
  const auto offers_sample = [&](const RockSample& m, int row, int col) {
    const auto actions = actions_at(m, at(row, col, 0));
    return std::find(actions.begin(), actions.end(), RockSampleAction::sample()) != actions.end();
  };
  EXPECT_TRUE(offers_sample(model, 0, 0));
  EXPECT_FALSE(offers_sample(model, 0, 1));
  EXPECT_FALSE(offers_sample(standard, 0, 0));

  EXPECT_EQ(model.affected(change, at(0, 0, 1)),
            Affected::reward | Affected::transition | Affected::observation | Affected::heuristic);
  EXPECT_EQ(model.affected(change, at(0, 1, 0)), Affected::reward | Affected::observation);
  EXPECT_EQ(model.affected(change, at(5, 5, 0b10)), Affected::observation);
  EXPECT_EQ(model.affected(change, at(5, 5, 0b11)), Affected::observation | Affected::heuristic);
  EXPECT_EQ(model.affected(change, at(5, 7, 0b11)), Affected::none);  // terminal
}

TEST(RockSampleChanges, ForbiddenCellsBlockMovesLikeTheEdge) {
  const RockSample standard(7, 8);
  const RockSampleChange change = RockSampleChange::forbid_cells({2, 2}, {3, 3});
  const RockSample model = changed(standard, {change});
  EXPECT_TRUE(model.is_forbidden({3, 3}));
  EXPECT_FALSE(model.is_forbidden({1, 2}));
  abt::Rng rng(3);
  const std::pair<RockSampleState, RockSampleAction> blocked[] = {
      {at(1, 2, 0), RockSampleAction::south()},
      {at(2, 1, 0), RockSampleAction::east()},
      {at(4, 3, 0), RockSampleAction::north()},
      {at(2, 4, 0), RockSampleAction::west()}};
  for (const auto& [s, a] : blocked) {
    const auto result = model.step(s, a, rng);
    EXPECT_EQ(result.reward, RockSample::kIllegalReward) << text(s) << " " << to_string(a);
    EXPECT_TRUE(result.next_state == s) << text(s) << " " << to_string(a);
    // Still offered: changes leave actions() as it was.
    const auto actions = actions_at(model, s);
    EXPECT_NE(std::find(actions.begin(), actions.end(), a), actions.end());
  }
  EXPECT_TRUE(model.step(at(1, 2, 0), RockSampleAction::north(), rng).next_state == at(0, 2, 0));
  // Rocks 2 (2, 2) and 3 (2, 3) cannot be sampled any more: the heuristic
  // ignores them.
  EXPECT_EQ(model.heuristic_value(at(1, 1, 0b1100)), model.heuristic_value(at(1, 1, 0)));
  EXPECT_LT(model.heuristic_value(at(1, 1, 0b1100)), standard.heuristic_value(at(1, 1, 0b1100)));

  EXPECT_EQ(model.affected(change, at(2, 2, 0)), Affected::deleted);
  EXPECT_EQ(model.affected(change, at(3, 3, 0xFF)), Affected::deleted);
  EXPECT_EQ(model.affected(change, at(1, 2, 0)), Affected::transition | Affected::reward);
  EXPECT_EQ(model.affected(change, at(3, 4, 0)), Affected::transition | Affected::reward);
  EXPECT_EQ(model.affected(change, at(1, 1, 0)), Affected::none);  // diagonal
  EXPECT_EQ(model.affected(change, at(1, 1, 0b100)), Affected::heuristic);
  EXPECT_EQ(model.affected(change, at(6, 6, 0b10)), Affected::none);

  // Allowing them again: nothing deleted, the neighbours' moves change back.
  const RockSampleChange allow = RockSampleChange::allow_cells({2, 2}, {3, 3});
  const RockSample reopened = changed(model, {allow});
  EXPECT_FALSE(reopened.is_forbidden({2, 2}));
  EXPECT_EQ(reopened.affected(allow, at(2, 2, 0)), Affected::transition | Affected::reward);
  EXPECT_EQ(reopened.affected(allow, at(1, 2, 0)), Affected::transition | Affected::reward);
  EXPECT_EQ(reopened.affected(allow, at(0, 0, 0)), Affected::none);
  EXPECT_TRUE(reopened.step(at(1, 2, 0), RockSampleAction::south(), rng).next_state == at(2, 2, 0));

  // A whole column may be forbidden (the rover west of it cannot leave); the
  // exit from the last column stays open.
  const RockSample column = changed(standard, {RockSampleChange::forbid_cells({0, 6}, {6, 6})});
  EXPECT_EQ(column.step(at(4, 5, 0), RockSampleAction::east(), rng).reward,
            RockSample::kIllegalReward);
  const RockSample edge = changed(standard, {RockSampleChange::forbid_cells({0, 5}, {6, 5})});
  const auto out = edge.step(at(4, 6, 0), RockSampleAction::east(), rng);
  EXPECT_EQ(out.reward, 10.0);
  EXPECT_TRUE(out.terminal);
}

TEST(RockSampleChanges, AForbiddenStartMovesTheInitialCell) {
  const RockSample standard(7, 8);  // start (3, 0)
  const RockSample model = changed(standard, {RockSampleChange::forbid_cells({3, 0}, {3, 0})});
  EXPECT_EQ(model.start(), (RockSampleCell{3, 0}));
  EXPECT_EQ(model.initial_cell(), (RockSampleCell{2, 0}));  // north first
  abt::Rng a(4);
  abt::Rng b(4);
  for (int i = 0; i < 100; ++i) {
    const RockSampleState s = model.sample_initial_state(a);
    const RockSampleState t = standard.sample_initial_state(b);
    EXPECT_TRUE(s == at(2, 0, t.good));  // the same draw, on the new cell
    EXPECT_TRUE(a == b);
  }
  const RockSample walled =
      changed(standard, {RockSampleChange::forbid_cells({0, 0}, {6, 1})});  // two columns
  EXPECT_EQ(walled.initial_cell(), (RockSampleCell{3, 2}));
  EXPECT_EQ(changed(walled, {RockSampleChange::allow_cells({0, 0}, {6, 1})}).initial_cell(),
            (RockSampleCell{3, 0}));
}

TEST(RockSampleChanges, RelocateMovesOutOfForbiddenCellsDeterministically) {
  const RockSample standard(7, 8);
  abt::Rng rng(5);
  const abt::Rng untouched = rng;
  const RockSample one = changed(standard, {RockSampleChange::forbid_cells({3, 3}, {3, 3})});
  EXPECT_TRUE(one.relocate(at(3, 3, 0x5A), rng) == at(2, 3, 0x5A));  // north first
  const RockSample north = changed(one, {RockSampleChange::forbid_cells({2, 3}, {2, 3})});
  EXPECT_TRUE(north.relocate(at(3, 3, 0), rng) == at(3, 4, 0));  // then east
  const RockSample block = changed(standard, {RockSampleChange::forbid_cells({2, 2}, {4, 4})});
  EXPECT_TRUE(block.relocate(at(3, 3, 0), rng) == at(1, 3, 0));  // two cells away, north
  EXPECT_TRUE(block.relocate(at(4, 4, 0), rng) == at(4, 5, 0));  // east before south
  EXPECT_TRUE(block.relocate(at(0, 0, 3), rng) == at(0, 0, 3));  // allowed: unchanged
  EXPECT_TRUE(block.relocate(at(3, 7, 3), rng) == at(3, 7, 3));  // terminal: unchanged
  for (int row = 0; row < 7; ++row) {
    for (int col = 0; col < 7; ++col) {
      const RockSampleState s = block.relocate(at(row, col, 0), rng);
      EXPECT_FALSE(block.is_forbidden({s.row, s.col})) << text(s);
      EXPECT_LE(std::abs(s.row - row) + std::abs(s.col - col), 2) << text(s);
    }
  }
  EXPECT_TRUE(rng == untouched);  // no draw
}

TEST(RockSampleChanges, InvalidChangesThrowAndChangeNothing) {
  const RockSample pristine =
      changed(RockSample(7, 8), {RockSampleChange::forbid_cells({0, 3}, {1, 3})});
  RockSample model = pristine;
  const auto apply = [&](RockSampleChange c) { return [&model, c] { model.apply_change(c); }; };
  expect_invalid(apply(RockSampleChange::rock_value(9, 1.0)),
                 "abt::models::RockSample: rock 9 does not exist (8 rocks)");
  expect_invalid(apply(RockSampleChange::rock_value(-1, 1.0)), "rock -1 does not exist");
  expect_invalid(apply(RockSampleChange::rock_value(2, std::nan(""))), "of rock 2 is not finite");
  expect_invalid(apply(RockSampleChange::rock_value(2, std::numeric_limits<double>::infinity())),
                 "inf of rock 2 is not finite");
  expect_invalid(apply(RockSampleChange::move_rock(8, {0, 0})), "rock 8 does not exist");
  expect_invalid(apply(RockSampleChange::move_rock(1, {7, 0})),
                 "cell (7, 0) is outside the 7 x 7 grid");
  expect_invalid(apply(RockSampleChange::move_rock(1, {2, 3})), "which holds rock 3");
  expect_invalid(apply(RockSampleChange::move_rock(1, {1, 3})), "(1, 3), which is forbidden");
  expect_invalid(apply(RockSampleChange::forbid_cells({0, 0}, {6, 7})), "cell (6, 7)");
  expect_invalid(apply(RockSampleChange::allow_cells({-1, 0}, {0, 0})), "cell (-1, 0)");
  expect_invalid(apply(RockSampleChange::forbid_cells({3, 3}, {2, 2})),
                 "from (3, 3) to (2, 2) is empty");
  expect_invalid(apply(RockSampleChange::forbid_cells({0, 0}, {6, 6})),
                 "would leave no allowed cell");
  expect_invalid(apply(RockSampleChange{static_cast<RockSampleChange::Kind>(9), 0, 0.0, {}, {}}),
                 "unknown change kind 9");
  // A rock moved onto its own cell is no change; the last allowed cells may
  // stay.
  RockSample lone = pristine;
  lone.apply_change(RockSampleChange::move_rock(3, {2, 3}));
  lone.apply_change(RockSampleChange::forbid_cells({0, 0}, {5, 6}));
  lone.apply_change(RockSampleChange::forbid_cells({6, 0}, {6, 5}));
  EXPECT_EQ(lone.initial_cell(), (RockSampleCell{6, 6}));

  // The model behaves exactly as before.
  EXPECT_EQ(model.reward_range().min, pristine.reward_range().min);
  EXPECT_EQ(model.reward_range().max, pristine.reward_range().max);
  EXPECT_EQ(model.initial_cell(), pristine.initial_cell());
  ASSERT_EQ(model.rock_count(), pristine.rock_count());
  for (int k = 0; k < model.rock_count(); ++k) {
    EXPECT_EQ(model.rocks()[static_cast<std::size_t>(k)],
              pristine.rocks()[static_cast<std::size_t>(k)]);
    EXPECT_EQ(model.rock_reward(k), pristine.rock_reward(k));
  }
  for (int row = 0; row < 7; ++row) {
    for (int col = 0; col <= 7; ++col) {
      for (const std::uint16_t good :
           {std::uint16_t{0}, std::uint16_t{0xA5}, std::uint16_t{0xFF}}) {
        const RockSampleState s = at(row, col, good);
        EXPECT_EQ(model.heuristic_value(s), pristine.heuristic_value(s));
        EXPECT_TRUE(actions_at(model, s) == actions_at(pristine, s));
        for (const RockSampleAction& a : all_actions(model)) {
          abt::Rng x(static_cast<std::uint64_t>(row * 8 + col));
          abt::Rng y = x;
          const auto p = model.step(s, a, x);
          const auto q = pristine.step(s, a, y);
          ASSERT_TRUE(p.next_state == q.next_state && p.observation == q.observation &&
                      p.reward == q.reward && p.terminal == q.terminal)
              << text(s) << " " << to_string(a);
        }
      }
    }
  }
}

/// Every state of `before`'s grid (and the exit column), every action with
/// one illegal CHECK, `kSamples` draws each: whatever differs between
/// `before` and `before` + `change` must be flagged.
void check_rocksample_flags(const RockSample& before, const RockSampleChange& change) {
  constexpr int kSamples = 40;
  RockSample after = before;
  after.apply_change(change);
  const int n = before.size();
  const auto valid = [](const RockSample& m, const RockSampleState& s) {
    return m.is_terminal(s) || !m.is_forbidden({s.row, s.col});
  };
  for (int row = 0; row < n; ++row) {
    for (int col = 0; col <= n; ++col) {
      for (std::uint16_t good = 0; good < (1U << before.rock_count()); ++good) {
        const RockSampleState s = at(row, col, good);
        const Affected flags = after.affected(change, s);
        const std::string where = text(change) + ", " + text(s) + " (" + flags_text(flags) + ")";
        if (valid(before, s) && !valid(after, s)) {
          EXPECT_TRUE(has(flags, Affected::deleted)) << where << ": can no longer occur";
        }
        if (!valid(after, s)) continue;
        EXPECT_FALSE(has(flags, Affected::deleted)) << where << ": still possible";
        if (!valid(before, s)) continue;  // a new state: no stored entry can hold it
        if (before.heuristic_value(s) != after.heuristic_value(s)) {
          EXPECT_TRUE(has(flags, Affected::heuristic)) << where;
        }
        if (before.is_terminal(s) != after.is_terminal(s)) {
          EXPECT_TRUE(has(flags, Affected::transition)) << where;
        }
        // The legal actions change only where a rock came or went.
        if (!(actions_at(before, s) == actions_at(after, s))) {
          EXPECT_EQ(change.kind, RockSampleChange::Kind::move_rock) << where;
          EXPECT_TRUE(has(flags, Affected::reward)) << where;
        }
        for (const RockSampleAction& a : all_actions(before)) {
          // The exact observation distribution: the accuracy of a CHECK.
          if (a.kind == RockSampleAction::Kind::kCheck && a.rock < before.rock_count() &&
              !before.is_terminal(s) &&
              before.sensor_accuracy({row, col}, a.rock) !=
                  after.sensor_accuracy({row, col}, a.rock)) {
            EXPECT_TRUE(has(flags, Affected::observation)) << where << ", " << to_string(a);
          }
          // Engines in step, as for Tag: before and after draw alike.
          abt::Rng third(8);
          abt::Rng fourth = third;
          expect_step_differences_flagged(
              before, after, s, a, flags, abt::Rng(7), kSamples, where,
              [&](const auto&, const auto&) {
                // Arriving in s: the observation drawn from the same engine.
                if (!(before.observe(s, a, third) == after.observe(s, a, fourth))) {
                  EXPECT_TRUE(has(flags, Affected::observation)) << where << ", " << to_string(a);
                }
              });
        }
      }
    }
  }
}

TEST(RockSampleChanges, FlagsAreComplete) {
  // A 4 x 4 grid, rocks 0 (0, 1), 1 (2, 2), 2 (3, 0), start (1, 0).
  const RockSample small(4, RockSampleCell{1, 0}, {{0, 1}, {2, 2}, {3, 0}});
  const std::vector<RockSampleChange> changes = {
      RockSampleChange::rock_value(1, 25.0),
      RockSampleChange::rock_value(0, -3.0),
      RockSampleChange::rock_value(2, 10.0),  // the value it had
      RockSampleChange::move_rock(1, {1, 1}),
      RockSampleChange::move_rock(0, {3, 3}),
      RockSampleChange::move_rock(2, {2, 0}),
      RockSampleChange::move_rock(2, {3, 0}),  // where it is
      RockSampleChange::forbid_cells({1, 1}, {2, 1}),
      RockSampleChange::forbid_cells({0, 3}, {3, 3}),  // the last column
      RockSampleChange::forbid_cells({2, 2}, {2, 2}),  // a rock's cell
      RockSampleChange::forbid_cells({1, 0}, {1, 0}),  // the start
      RockSampleChange::allow_cells({0, 0}, {3, 3}),   // nothing was forbidden
  };
  for (const RockSampleChange& change : changes) check_rocksample_flags(small, change);

  // From a changed model: cells allowed again, more forbidden, rocks moved
  // next to forbidden cells, values changed twice.
  const RockSample base = changed(
      small, {RockSampleChange::forbid_cells({1, 1}, {1, 2}),
              RockSampleChange::move_rock(1, {2, 1}), RockSampleChange::rock_value(1, 4.0)});
  const std::vector<RockSampleChange> more = {
      RockSampleChange::allow_cells({1, 1}, {1, 2}),
      RockSampleChange::allow_cells({1, 2}, {1, 2}),
      RockSampleChange::forbid_cells({0, 0}, {1, 1}),
      RockSampleChange::forbid_cells({2, 1}, {2, 1}),
      RockSampleChange::move_rock(1, {0, 0}),
      RockSampleChange::move_rock(0, {1, 0}),
      RockSampleChange::rock_value(1, 30.0),
  };
  for (const RockSampleChange& change : more) check_rocksample_flags(base, change);
}

TEST(RockSampleChanges, FlagsAreCompleteAfterAMoveBack) {
  // A rock that moves away and back: every cell it ever held stays flagged.
  const RockSample small(4, RockSampleCell{1, 0}, {{0, 1}, {2, 2}});
  const RockSample moved = changed(small, {RockSampleChange::move_rock(0, {3, 3})});
  check_rocksample_flags(moved, RockSampleChange::move_rock(0, {0, 1}));
  check_rocksample_flags(moved, RockSampleChange::move_rock(0, {0, 0}));
}

}  // namespace
