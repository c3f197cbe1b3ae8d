#include <gtest/gtest.h>

#include "mdp/rng.hpp"
#include "mdp/space.hpp"

using namespace mdp;

TEST(Rng, SameSeedSameSequenceAndUniformRange) {
  Rng a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 1000; ++i) {
    const double u = a.uniform();
    EXPECT_EQ(u, b.uniform());
    EXPECT_GE(u, 0.0);
    EXPECT_LT(u, 1.0);
    if (u != c.uniform()) differs = true;
  }
  EXPECT_TRUE(differs);
}

TEST(Rng, KnownFirstOutputPinsTheAlgorithm) {
  // splitmix64(0) first output is 0xe220a8397b1dcdaf (Vigna's reference); xoshiro seeded from it.
  std::uint64_t s = 0;
  EXPECT_EQ(splitmix64(s), 0xe220a8397b1dcdafULL);
}

TEST(Rng, BelowIsUnbiasedEnough) {
  Rng r(7);
  int counts[3] = {0, 0, 0};
  for (int i = 0; i < 30000; ++i) ++counts[r.below(3)];
  for (int c : counts) EXPECT_NEAR(c, 10000, 400);
}

TEST(ActionSet, EnumeratesProductLastDimensionFastest) {
  ActionSet a({{"v", {1, 34, 67, 100}, ""}, {"T", {7, 20.25, 33.5, 46.75, 60}, ""}, {"r", {0, 0.5, 1}, ""}});
  EXPECT_EQ(a.size(), 60u);
  EXPECT_EQ(a.value(0, 0), 1);
  EXPECT_EQ(a.value(1, 2), 0.5);
  EXPECT_EQ(a.value(59, 0), 100);
  EXPECT_EQ(a.value(59, 1), 60);
  for (std::size_t i = 0; i < a.size(); ++i) {
    auto v = a.values(i);
    EXPECT_EQ(a.find(v), i);
    std::vector<std::size_t> c{a.component(i, 0), a.component(i, 1), a.component(i, 2)};
    EXPECT_EQ(a.compose(c), i);
  }
  std::vector<double> off{50, 8, 0.2};
  EXPECT_FALSE(a.find(off).has_value());
  EXPECT_EQ(a.values(a.nearest(off))[0], 34);  // 50 is nearer 34 than 67
  EXPECT_EQ(a.values(a.nearest(off))[1], 7);
  EXPECT_EQ(a.values(a.nearest(off))[2], 0);
}

TEST(Spaces, HashChangesWithAnyBoundOrValue) {
  StateSpace s({{"x", 0, 1, ""}});
  ActionSet a({{"u", {0, 1}, ""}});
  StateSpace s2({{"x", 0, 2, ""}});
  ActionSet a2({{"u", {0, 2}, ""}});
  EXPECT_EQ(space_hash(s, a), space_hash(s, a));
  EXPECT_NE(space_hash(s, a), space_hash(s2, a));
  EXPECT_NE(space_hash(s, a), space_hash(s, a2));
  EXPECT_THROW(StateSpace({{"x", 1, 1, ""}}), std::exception);
}
