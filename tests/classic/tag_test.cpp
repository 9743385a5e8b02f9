#include "abt/models/tag.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <map>
#include <utility>

namespace {

using abt::models::Tag;
using abt::models::TagAction;
using abt::models::TagCell;
using abt::models::TagState;

constexpr TagCell cell(int row, int col) {
  return TagCell{static_cast<std::int8_t>(row), static_cast<std::int8_t>(col)};
}

TEST(Tag, MapHas29FreeCells) {
  const Tag tag;
  int free = 0;
  for (int row = 0; row < Tag::kRows; ++row) {
    for (int col = 0; col < Tag::kCols; ++col) free += tag.is_free(row, col) ? 1 : 0;
  }
  EXPECT_EQ(free, 29);
  EXPECT_EQ(tag.free_cells().size(), 29U);
  EXPECT_EQ(tag.free_cell_count(), 29);
  for (const TagCell c : tag.free_cells()) EXPECT_TRUE(tag.is_free(c.row, c.col));
  // Row-major, as TAPIR numbers its empty cells: sample_initial_state draws
  // an index into this list.
  for (std::size_t i = 1; i < tag.free_cells().size(); ++i) {
    const TagCell a = tag.free_cells()[i - 1];
    const TagCell b = tag.free_cells()[i];
    EXPECT_TRUE(a.row < b.row || (a.row == b.row && a.col < b.col)) << i;
  }
  for (int row = 0; row < Tag::kRows; ++row) {
    for (int col = 0; col < Tag::kCols; ++col) {
      EXPECT_EQ(tag.is_free(row, col), Tag::is_free_in_standard_map(row, col));
    }
  }
}

TEST(Tag, TopRowsAreWallsExceptColumnsFiveToSeven) {
  const Tag tag;
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < Tag::kCols; ++col) {
      EXPECT_EQ(tag.is_free(row, col), col >= 5 && col <= 7) << row << ", " << col;
    }
  }
  for (int row = 3; row < 5; ++row) {
    for (int col = 0; col < Tag::kCols; ++col) EXPECT_TRUE(tag.is_free(row, col));
  }
  EXPECT_FALSE(tag.is_free(-1, 5));
  EXPECT_FALSE(tag.is_free(5, 0));
  EXPECT_FALSE(tag.is_free(3, -1));
  EXPECT_FALSE(tag.is_free(3, 10));
}

TEST(Tag, MovesStopAtWalls) {
  const Tag tag;
  EXPECT_EQ(tag.moved(cell(3, 4), TagAction::kNorth), cell(3, 4));  // (2, 4) is a wall
  EXPECT_EQ(tag.moved(cell(3, 5), TagAction::kNorth), cell(2, 5));
  EXPECT_EQ(tag.moved(cell(0, 6), TagAction::kNorth), cell(0, 6));  // off the map
  EXPECT_EQ(tag.moved(cell(1, 7), TagAction::kEast), cell(1, 7));   // (1, 8) is a wall
  EXPECT_EQ(tag.moved(cell(3, 0), TagAction::kWest), cell(3, 0));
  EXPECT_EQ(tag.moved(cell(4, 9), TagAction::kSouth), cell(4, 9));
  EXPECT_EQ(tag.moved(cell(4, 9), TagAction::kWest), cell(4, 8));
  EXPECT_EQ(tag.moved(cell(4, 9), TagAction::kTag), cell(4, 9));
}

TEST(Tag, MovingCostsOneEvenIntoAWall) {
  const Tag tag;
  abt::Rng rng(1);
  const TagState s{cell(3, 4), cell(4, 9), false};
  const auto bump = tag.step(s, TagAction::kNorth, rng);
  EXPECT_EQ(bump.reward, -1.0);
  EXPECT_EQ(bump.next_state.robot, cell(3, 4));
  EXPECT_FALSE(bump.terminal);
  const auto move = tag.step(s, TagAction::kEast, rng);
  EXPECT_EQ(move.reward, -1.0);
  EXPECT_EQ(move.next_state.robot, cell(3, 5));
}

TEST(Tag, TagOnTheOpponentsCellPaysTenAndEnds) {
  const Tag tag;
  abt::Rng rng(2);
  const TagState s{cell(2, 6), cell(2, 6), false};
  const auto result = tag.step(s, TagAction::kTag, rng);
  EXPECT_EQ(result.reward, 10.0);
  EXPECT_TRUE(result.terminal);
  EXPECT_TRUE(result.next_state.tagged);
  EXPECT_TRUE(tag.is_terminal(result.next_state));
  EXPECT_EQ(result.next_state.opponent, cell(2, 6));  // caught before it moves
  EXPECT_EQ(result.observation.robot, cell(2, 6));
  EXPECT_TRUE(result.observation.seen);
  EXPECT_EQ(tag.heuristic_value(result.next_state), 0.0);
}

TEST(Tag, FailedTagCostsTenAndTheRobotStays) {
  const Tag tag;
  abt::Rng rng(3);
  const TagState s{cell(3, 3), cell(3, 4), false};
  for (int i = 0; i < 100; ++i) {
    const auto result = tag.step(s, TagAction::kTag, rng);
    EXPECT_EQ(result.reward, -10.0);
    EXPECT_FALSE(result.terminal);
    EXPECT_FALSE(result.next_state.tagged);
    EXPECT_EQ(result.next_state.robot, cell(3, 3));
  }
}

TEST(Tag, ObservationIsTheRobotsCellAndWhetherTheOpponentIsThere) {
  const Tag tag;
  abt::Rng rng(4);
  int seen = 0;
  for (int i = 0; i < 20000; ++i) {
    TagState s = tag.sample_initial_state(rng);
    const auto action = Tag::kActions[abt::uniform_index(rng, Tag::kActions.size())];
    const auto result = tag.step(s, action, rng);
    EXPECT_EQ(result.observation.robot, result.next_state.robot);
    EXPECT_EQ(result.observation.seen, result.next_state.robot == result.next_state.opponent);
    seen += result.observation.seen ? 1 : 0;
  }
  EXPECT_GT(seen, 0);
}

TEST(Tag, InitialStatesAreUniformAndIndependent) {
  const Tag tag;
  abt::Rng rng(5);
  constexpr int kDraws = 290000;
  std::map<std::pair<int, int>, int> robot;
  int same = 0;
  for (int i = 0; i < kDraws; ++i) {
    const TagState s = tag.sample_initial_state(rng);
    ASSERT_FALSE(s.tagged);
    ASSERT_TRUE(tag.is_free(s.robot.row, s.robot.col));
    ASSERT_TRUE(tag.is_free(s.opponent.row, s.opponent.col));
    ++robot[{s.robot.row, s.robot.col}];
    same += s.robot == s.opponent ? 1 : 0;
  }
  EXPECT_EQ(robot.size(), 29U);
  // Each cell 1/29 = 0.0345; six standard errors are 0.002.
  for (const auto& [where, count] : robot) {
    EXPECT_NEAR(static_cast<double>(count) / kDraws, 1.0 / 29.0, 0.002);
  }
  EXPECT_NEAR(static_cast<double>(same) / kDraws, 1.0 / 29.0, 0.002);  // independent draws
}

/// The empirical distribution of the opponent's next cell from one state.
std::map<std::pair<int, int>, double> opponent_moves(const TagState& s, TagAction action, int draws,
                                                     std::uint64_t seed) {
  const Tag tag;
  abt::Rng rng(seed);
  std::map<std::pair<int, int>, double> out;
  for (int i = 0; i < draws; ++i) {
    const auto result = tag.step(s, action, rng);
    out[{result.next_state.opponent.row, result.next_state.opponent.col}] += 1.0 / draws;
  }
  return out;
}

// 200000 draws: the standard error of a frequency is at most 0.0011, and the
// tolerance below is more than five of them.
constexpr int kMoveDraws = 200000;
constexpr double kMoveTolerance = 0.006;

void expect_distribution(const std::map<std::pair<int, int>, double>& actual,
                         const std::map<std::pair<int, int>, double>& expected) {
  EXPECT_EQ(actual.size(), expected.size());
  for (const auto& [where, p] : expected) {
    const auto it = actual.find(where);
    const double got = it == actual.end() ? 0.0 : it->second;
    EXPECT_NEAR(got, p, kMoveTolerance) << "cell (" << where.first << ", " << where.second << ")";
  }
}

TEST(Tag, OpponentFleesARobotToTheWestOnItsRow) {
  // Robot west, same row: rows [N, S], columns [E, E]; nothing blocked.
  const TagState s{cell(3, 0), cell(3, 5), false};
  expect_distribution(opponent_moves(s, TagAction::kTag, kMoveDraws, 6),
                      {{{3, 5}, 0.2}, {{2, 5}, 0.2}, {{4, 5}, 0.2}, {{3, 6}, 0.4}});
}

TEST(Tag, OpponentInACornerAwayFromTheRobotStays) {
  // Robot south-east: [N, N] runs off the map, [W, W] into a wall.
  const TagState s{cell(4, 9), cell(0, 5), false};
  expect_distribution(opponent_moves(s, TagAction::kWest, 20000, 7), {{{0, 5}, 1.0}});
}

TEST(Tag, OpponentOnTheRobotsCellScattersWhereItCan) {
  // Same cell (the robot bumps north into a wall): [N, S] and [E, W]; N is a wall.
  const TagState s{cell(3, 2), cell(3, 2), false};
  expect_distribution(opponent_moves(s, TagAction::kNorth, kMoveDraws, 8),
                      {{{3, 2}, 0.4}, {{4, 2}, 0.2}, {{3, 3}, 0.2}, {{3, 1}, 0.2}});
}

TEST(Tag, OpponentReactsToTheRobotBeforeItsMove) {
  // Robot north in the same column: [S, S] is off the map, [E, W] both open.
  // The robot moves south onto the opponent's row, which must not matter.
  const TagState s{cell(3, 6), cell(4, 6), false};
  expect_distribution(opponent_moves(s, TagAction::kSouth, kMoveDraws, 9),
                      {{{4, 6}, 0.6}, {{4, 7}, 0.2}, {{4, 5}, 0.2}});
}

TEST(Tag, HeuristicIsTapirsChaseEstimate) {
  const Tag tag;
  const auto formula = [](int distance) {
    const double n = distance / 0.2;
    const double g = std::pow(0.95, n);
    return -(1.0 - g) / (1.0 - 0.95) + 10.0 * g;
  };
  // Distance 5: n = 25, -(1 - 0.95^25) / 0.05 + 10 * 0.95^25.
  EXPECT_NEAR(tag.heuristic_value(TagState{cell(3, 0), cell(3, 5), false}), -11.678312806344973,
              1e-12);
  EXPECT_DOUBLE_EQ(tag.heuristic_value(TagState{cell(2, 6), cell(2, 6), false}), 10.0);
  EXPECT_DOUBLE_EQ(tag.heuristic_value(TagState{cell(0, 5), cell(4, 0), false}), formula(9));
  EXPECT_DOUBLE_EQ(tag.heuristic_value(TagState{cell(4, 9), cell(3, 0), false}), formula(10));
  EXPECT_EQ(tag.heuristic_value(TagState{cell(4, 9), cell(3, 0), true}), 0.0);
}

TEST(Tag, ActionsAreTheFiveMovesAndTag) {
  const Tag tag;
  const auto actions = tag.actions(TagState{});
  ASSERT_EQ(actions.size(), 5U);
  EXPECT_EQ(to_string(actions[0]), "north");
  EXPECT_EQ(to_string(actions[4]), "tag");
  EXPECT_EQ(tag.discount(), 0.95);
  EXPECT_EQ(tag.reward_range().min, -10.0);
  EXPECT_EQ(tag.reward_range().max, 10.0);
}

}  // namespace
