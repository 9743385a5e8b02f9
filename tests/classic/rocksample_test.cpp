#include "abt/models/rocksample.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "abt/errors.hpp"

namespace {

using abt::models::RockSample;
using abt::models::RockSampleAction;
using abt::models::RockSampleCell;
using abt::models::RockSampleObservation;
using abt::models::RockSampleState;
using Kind = RockSampleAction::Kind;

RockSampleState at(int row, int col, std::uint16_t good) {
  return RockSampleState{static_cast<std::int8_t>(row), static_cast<std::int8_t>(col), good};
}

std::vector<RockSampleAction> actions_at(const RockSample& model, int row, int col) {
  const auto span = model.actions(at(row, col, 0));
  return {span.begin(), span.end()};
}

bool offers(const std::vector<RockSampleAction>& actions, RockSampleAction a) {
  return std::find(actions.begin(), actions.end(), a) != actions.end();
}

TEST(RockSample, Layout78IsTapirs) {
  const RockSample model(7, 8);
  EXPECT_EQ(model.size(), 7);
  EXPECT_EQ(model.exit_column(), 7);
  EXPECT_EQ(model.start(), (RockSampleCell{3, 0}));
  const std::vector<RockSampleCell> rocks{{0, 1}, {1, 5}, {2, 2}, {2, 3},
                                          {3, 6}, {5, 0}, {5, 3}, {6, 2}};
  ASSERT_EQ(model.rock_count(), 8);
  EXPECT_TRUE(std::equal(rocks.begin(), rocks.end(), model.rocks().begin()));
  EXPECT_EQ(model.rock_at({2, 3}), 3);
  EXPECT_EQ(model.rock_at({0, 0}), -1);
}

TEST(RockSample, Layout1111IsTapirs) {
  const RockSample model(11, 11);
  EXPECT_EQ(model.size(), 11);
  EXPECT_EQ(model.start(), (RockSampleCell{5, 0}));
  const std::vector<RockSampleCell> rocks{{1, 9}, {2, 1}, {2, 3}, {2, 5}, {3, 0}, {6, 2},
                                          {7, 0}, {7, 3}, {7, 4}, {7, 9}, {9, 6}};
  ASSERT_EQ(model.rock_count(), 11);
  EXPECT_TRUE(std::equal(rocks.begin(), rocks.end(), model.rocks().begin()));
}

TEST(RockSample, Layout1515IsTheStandardOne) {
  const RockSample model(15, 15);
  EXPECT_EQ(model.size(), 15);
  EXPECT_EQ(model.start(), (RockSampleCell{7, 0}));
  ASSERT_EQ(model.rock_count(), 15);
  // COORD(x, y) of the POMCP-derived layout, y pointing north: row = 14 - y.
  const int xy[15][2] = {{0, 4},  {0, 11}, {1, 8},  {2, 4},  {2, 12}, {3, 9},   {4, 3},  {5, 14},
                         {6, 0},  {6, 8},  {9, 3},  {10, 2}, {11, 7}, {12, 12}, {14, 9}};
  for (const auto& p : xy) {
    EXPECT_GE(model.rock_at({14 - p[1], p[0]}), 0) << "COORD(" << p[0] << ", " << p[1] << ")";
  }
}

void expect_invalid(auto make, const std::string& fragment) {
  try {
    make();
    ADD_FAILURE() << "no exception; expected one naming " << fragment;
  } catch (const abt::InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(RockSample, RejectsUnknownSizesAndBadLayouts) {
  expect_invalid([] { return RockSample(7, 7); }, "RockSample(7, 7)");
  expect_invalid([] { return RockSample(5, 5); }, "RockSample(5, 5)");
  expect_invalid([] { return RockSample(0, RockSampleCell{0, 0}, {}); }, "size 0");
  expect_invalid([] { return RockSample(5, RockSampleCell{5, 0}, {}); }, "start (5, 0)");
  expect_invalid([] { return RockSample(5, RockSampleCell{0, 0}, {{1, 1}, {2, -1}}); },
                 "rock 1 at (2, -1)");
  expect_invalid([] { return RockSample(5, RockSampleCell{0, 0}, {{1, 1}, {3, 3}, {1, 1}}); },
                 "rocks 0 and 2");
  std::vector<RockSampleCell> many;
  for (int i = 0; i < 17; ++i) many.push_back({i / 5, i % 5});
  expect_invalid([&] { return RockSample(5, RockSampleCell{0, 0}, many); }, "17 rocks");
  const RockSample small(5, RockSampleCell{0, 0}, {{1, 1}});
  expect_invalid([&] { return small.sensor_accuracy({5, 0}, 0); }, "cell (5, 0)");
  expect_invalid([&] { return small.sensor_accuracy({0, 0}, 1); }, "no rock 1");
}

TEST(RockSample, CornersOfferOnlyMovesThatStayOnTheGrid) {
  const RockSample model(7, 8);
  const auto top_left = actions_at(model, 0, 0);  // no rock here
  EXPECT_EQ(top_left.size(), 2U + 8U);
  EXPECT_FALSE(offers(top_left, RockSampleAction::north()));
  EXPECT_FALSE(offers(top_left, RockSampleAction::west()));
  EXPECT_TRUE(offers(top_left, RockSampleAction::east()));
  EXPECT_TRUE(offers(top_left, RockSampleAction::south()));
  EXPECT_FALSE(offers(top_left, RockSampleAction::sample()));

  const auto bottom_right = actions_at(model, 6, 6);  // east leads to the exit
  EXPECT_EQ(bottom_right.size(), 3U + 8U);
  EXPECT_TRUE(offers(bottom_right, RockSampleAction::north()));
  EXPECT_TRUE(offers(bottom_right, RockSampleAction::east()));
  EXPECT_FALSE(offers(bottom_right, RockSampleAction::south()));
  EXPECT_TRUE(offers(bottom_right, RockSampleAction::west()));

  for (int rock = 0; rock < 8; ++rock) {
    EXPECT_TRUE(offers(top_left, RockSampleAction::check(rock)));
  }
  EXPECT_FALSE(offers(top_left, RockSampleAction::check(8)));
}

TEST(RockSample, SampleIsOfferedExactlyOnRockCells) {
  const RockSample model(11, 11);
  for (int row = 0; row < model.size(); ++row) {
    for (int col = 0; col < model.size(); ++col) {
      EXPECT_EQ(offers(actions_at(model, row, col), RockSampleAction::sample()),
                model.rock_at({row, col}) >= 0)
          << row << ", " << col;
    }
  }
  const auto rock_cell = actions_at(model, 2, 1);  // rock 1, in the middle of the grid
  EXPECT_EQ(rock_cell.size(), 4U + 1U + 11U);
}

TEST(RockSample, NoOfferedActionIsIllegal) {
  for (const auto& model : {RockSample(7, 8), RockSample(11, 11), RockSample(15, 15)}) {
    abt::Rng rng(1);
    for (int row = 0; row < model.size(); ++row) {
      for (int col = 0; col < model.size(); ++col) {
        const RockSampleState s = at(row, col, 0xFFFF);
        for (const auto& a : model.actions(s)) {
          EXPECT_NE(model.step(s, a, rng).reward, RockSample::kIllegalReward)
              << to_string(a) << " at " << row << ", " << col;
        }
      }
    }
  }
}

TEST(RockSample, IllegalActionsCost100AndChangeNothing) {
  const RockSample model(7, 8);
  abt::Rng rng(2);
  const RockSampleState corner = at(0, 0, 0xFF);
  for (const auto a : {RockSampleAction::north(), RockSampleAction::west(),
                       RockSampleAction::sample()}) {
    const auto result = model.step(corner, a, rng);
    EXPECT_EQ(result.reward, -100.0) << to_string(a);
    EXPECT_TRUE(result.next_state == corner);
    EXPECT_FALSE(result.terminal);
  }
  const auto off_south = model.step(at(6, 0, 0), RockSampleAction::south(), rng);
  EXPECT_EQ(off_south.reward, -100.0);
}

TEST(RockSample, SensorIsCertainOnTheRockAndThreeQuartersAtTwenty) {
  const RockSample model(21, RockSampleCell{0, 0}, {{0, 20}, {12, 16}});
  EXPECT_DOUBLE_EQ(model.sensor_accuracy({0, 20}, 0), 1.0);
  EXPECT_DOUBLE_EQ(model.sensor_accuracy({0, 0}, 0), 0.75);    // 20 cells along a row
  EXPECT_DOUBLE_EQ(model.sensor_accuracy({0, 0}, 1), 0.75);    // sqrt(12^2 + 16^2) = 20
  EXPECT_DOUBLE_EQ(model.sensor_accuracy({0, 10}, 0), (1.0 + std::pow(2.0, -0.5)) / 2.0);

  abt::Rng rng(3);
  for (const std::uint16_t good : {std::uint16_t{0}, std::uint16_t{1}}) {
    const RockSampleObservation truth =
        good != 0 ? RockSampleObservation::kGood : RockSampleObservation::kBad;
    for (int i = 0; i < 1000; ++i) {
      EXPECT_EQ(model.step(at(0, 20, good), RockSampleAction::check(0), rng).observation, truth);
    }
    constexpr int kDraws = 200000;
    int right = 0;
    for (int i = 0; i < kDraws; ++i) {
      const auto result = model.step(at(0, 0, good), RockSampleAction::check(0), rng);
      ASSERT_EQ(result.reward, 0.0);
      ASSERT_TRUE(result.next_state == at(0, 0, good));
      right += result.observation == truth ? 1 : 0;
    }
    // Standard error sqrt(0.75 * 0.25 / 2e5) = 0.001; 0.006 is six of them.
    EXPECT_NEAR(static_cast<double>(right) / kDraws, 0.75, 0.006);
  }
}

TEST(RockSample, MovesObserveNothingAndPayNothing) {
  const RockSample model(7, 8);
  abt::Rng rng(4);
  const RockSampleState s = at(3, 3, 0x0F);
  const auto north = model.step(s, RockSampleAction::north(), rng);
  EXPECT_TRUE(north.next_state == at(2, 3, 0x0F));
  EXPECT_EQ(north.reward, 0.0);
  EXPECT_EQ(north.observation, RockSampleObservation::kNone);
  EXPECT_TRUE(model.step(s, RockSampleAction::east(), rng).next_state == at(3, 4, 0x0F));
  EXPECT_TRUE(model.step(s, RockSampleAction::south(), rng).next_state == at(4, 3, 0x0F));
  EXPECT_TRUE(model.step(s, RockSampleAction::west(), rng).next_state == at(3, 2, 0x0F));
}

TEST(RockSample, EnteringTheExitColumnPaysTenAndEnds) {
  const RockSample model(7, 8);
  abt::Rng rng(5);
  const auto result = model.step(at(4, 6, 0xFF), RockSampleAction::east(), rng);
  EXPECT_EQ(result.reward, 10.0);
  EXPECT_TRUE(result.terminal);
  EXPECT_EQ(result.next_state.col, 7);
  EXPECT_TRUE(model.is_terminal(result.next_state));
  EXPECT_TRUE(model.actions(result.next_state).empty());
  EXPECT_EQ(model.heuristic_value(result.next_state), 0.0);
  EXPECT_FALSE(model.is_terminal(at(4, 6, 0xFF)));
}

TEST(RockSample, SamplingPaysForGoodRocksAndSpoilsThem) {
  const RockSample model(7, 8);
  abt::Rng rng(6);
  // Rock 2 is at (2, 2).
  const auto good = model.step(at(2, 2, 0b100), RockSampleAction::sample(), rng);
  EXPECT_EQ(good.reward, 10.0);
  EXPECT_TRUE(good.next_state == at(2, 2, 0));
  EXPECT_EQ(good.observation, RockSampleObservation::kNone);
  const auto again = model.step(good.next_state, RockSampleAction::sample(), rng);
  EXPECT_EQ(again.reward, -10.0);
  const auto bad = model.step(at(2, 2, 0b1011), RockSampleAction::sample(), rng);
  EXPECT_EQ(bad.reward, -10.0);
  EXPECT_TRUE(bad.next_state == at(2, 2, 0b1011));  // the other rocks are untouched
}

TEST(RockSample, InitialRocksAreFairAndIndependent) {
  const RockSample model(7, 8);
  abt::Rng rng(7);
  constexpr int kDraws = 100000;
  std::vector<int> good(8, 0);
  int both01 = 0;
  for (int i = 0; i < kDraws; ++i) {
    const RockSampleState s = model.sample_initial_state(rng);
    ASSERT_EQ(s.row, 3);
    ASSERT_EQ(s.col, 0);
    for (int r = 0; r < 8; ++r) good[static_cast<std::size_t>(r)] += s.is_good(r) ? 1 : 0;
    both01 += (s.is_good(0) && s.is_good(1)) ? 1 : 0;
  }
  for (const int count : good) EXPECT_NEAR(static_cast<double>(count) / kDraws, 0.5, 0.01);
  EXPECT_NEAR(static_cast<double>(both01) / kDraws, 0.25, 0.01);
}

/// The discounted return (first step undiscounted) of walking to each rock of
/// `order` in turn and sampling it, then walking east out of the grid, with
/// every step taken by `model.step` itself.
double return_of_plan(const RockSample& model, RockSampleState s,
                      const std::vector<int>& order) {
  abt::Rng rng(0);
  double total = 0.0;
  double weight = 1.0;
  const auto take = [&](RockSampleAction a) {
    const auto result = model.step(s, a, rng);
    EXPECT_NE(result.reward, RockSample::kIllegalReward);
    total += weight * result.reward;
    weight *= model.discount();
    s = result.next_state;
    return result.terminal;
  };
  for (const int rock : order) {
    const RockSampleCell target = model.rocks()[static_cast<std::size_t>(rock)];
    while (s.row < target.row) take(RockSampleAction::south());
    while (s.row > target.row) take(RockSampleAction::north());
    while (s.col < target.col) take(RockSampleAction::east());
    while (s.col > target.col) take(RockSampleAction::west());
    take(RockSampleAction::sample());
  }
  while (!take(RockSampleAction::east())) {
  }
  return total;
}

/// The best return over every ordered selection of the good rocks.
double best_plan(const RockSample& model, const RockSampleState& s) {
  std::vector<int> good;
  for (int r = 0; r < model.rock_count(); ++r) {
    if (s.is_good(r)) good.push_back(r);
  }
  double best = return_of_plan(model, s, {});
  for (std::uint32_t subset = 1; subset < (1U << good.size()); ++subset) {
    std::vector<int> order;
    for (std::size_t i = 0; i < good.size(); ++i) {
      if ((subset >> i) & 1U) order.push_back(good[i]);
    }
    do {
      best = std::max(best, return_of_plan(model, s, order));
    } while (std::next_permutation(order.begin(), order.end()));
  }
  return best;
}

TEST(RockSample, HeuristicIsTheBestVisitingOrderOnASmallInstance) {
  // Rocks placed so that the best order is neither west-to-east nor nearest
  // first everywhere: (4, 0) lies far south-west, (0, 4) next to the exit.
  const RockSample model(5, RockSampleCell{2, 0}, {{4, 0}, {0, 4}, {2, 2}});
  for (int row = 0; row < 5; ++row) {
    for (int col = 0; col < 5; ++col) {
      for (std::uint16_t good = 0; good < 8; ++good) {
        const RockSampleState s = at(row, col, good);
        EXPECT_NEAR(model.heuristic_value(s), best_plan(model, s), 1e-12)
            << "at " << row << ", " << col << " good " << good;
      }
    }
  }
}

TEST(RockSample, HeuristicIsTheBestVisitingOrderOn78) {
  const RockSample model(7, 8);
  abt::Rng rng(8);
  for (int i = 0; i < 6; ++i) {
    // Five good rocks at most, to keep the 326 orders per state cheap.
    RockSampleState s = at(static_cast<int>(abt::uniform_index(rng, 7)),
                           static_cast<int>(abt::uniform_index(rng, 7)), 0);
    while (std::popcount(s.good) < 5) {
      s.good = static_cast<std::uint16_t>(s.good | (1U << abt::uniform_index(rng, 8)));
    }
    EXPECT_NEAR(model.heuristic_value(s), best_plan(model, s), 1e-12) << "state " << i;
  }
  // With no good rock left the value is the walk out: 10 * 0.95^(7 - 0 - 1).
  EXPECT_DOUBLE_EQ(model.heuristic_value(at(3, 0, 0)), 10.0 * std::pow(0.95, 6));
}

TEST(RockSample, ActionNamesAreReadable) {
  EXPECT_EQ(to_string(RockSampleAction::north()), "north");
  EXPECT_EQ(to_string(RockSampleAction::sample()), "sample");
  EXPECT_EQ(to_string(RockSampleAction::check(3)), "check-3");
  EXPECT_EQ(to_string(RockSampleObservation::kGood), "good");
}

}  // namespace
