#include "abt/detail/state_pool.hpp"

#include <gtest/gtest.h>

#include <string>

namespace {

TEST(StatePool, InterningTheSameStateGivesTheSameId) {
  abt::detail::StatePool<std::string> pool;
  const auto a = pool.intern("alpha");
  const auto b = pool.intern("beta");
  EXPECT_NE(a, b);
  EXPECT_EQ(pool.intern("alpha"), a);
  EXPECT_EQ(pool.size(), 2u);
  EXPECT_EQ(pool[a], "alpha");
  EXPECT_EQ(pool[b], "beta");
}

TEST(StatePool, KeepsIdsThroughGrowth) {
  abt::detail::StatePool<int> pool;
  for (int i = 0; i < 10000; ++i) ASSERT_EQ(pool.intern(i * 7), static_cast<unsigned>(i));
  for (int i = 0; i < 10000; ++i) ASSERT_EQ(pool.intern(i * 7), static_cast<unsigned>(i));
  EXPECT_EQ(pool.size(), 10000u);
  for (int i = 0; i < 10000; ++i) ASSERT_EQ(pool[static_cast<unsigned>(i)], i * 7);
}

TEST(StatePool, ResetGivesMemoryBack) {
  abt::detail::StatePool<int> pool;
  for (int i = 0; i < 1000; ++i) pool.intern(i);
  EXPECT_GT(pool.bytes(), 0u);
  pool.reset();
  EXPECT_EQ(pool.size(), 0u);
  EXPECT_EQ(pool.bytes(), 0u);
  EXPECT_EQ(pool.intern(5), 0u);
}

}  // namespace
