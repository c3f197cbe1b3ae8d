// StateSpace and ActionSet beyond the basics in test_rng_space.cpp.
#include <gtest/gtest.h>

#include <cmath>

#include "mdp/error.hpp"
#include "mdp/space.hpp"
#include "test_util.hpp"

using namespace mdp;
using mdp::test::error_of;

TEST(StateSpace, LookupAndBounds) {
  StateSpace s({{"T_c", 0, 50, "degC"}, {"T_m", -10, 40, "degC"}});
  EXPECT_EQ(s.size(), 2u);
  EXPECT_EQ(s.index("T_m"), 1u);
  EXPECT_FALSE(s.find("T_x").has_value());
  EXPECT_EQ(error_of([&] { s.index("T_x"); }), "unknown state variable 'T_x' (state: T_c, T_m)");
  EXPECT_EQ(s.names(), (std::vector<std::string>{"T_c", "T_m"}));
  const double in[2] = {0, 40}, out_lo[2] = {-0.001, 0}, out_hi[2] = {25, 40.5}, nan[2] = {NAN, 0};
  EXPECT_TRUE(s.contains(in));  // bounds are inclusive
  EXPECT_FALSE(s.contains(out_lo));
  EXPECT_FALSE(s.contains(out_hi));
  EXPECT_FALSE(s.contains(nan));  // NaN is never inside
}

TEST(StateSpace, RejectsBadDimensions) {
  EXPECT_EQ(error_of([] { StateSpace({{"x", 0, 1, ""}, {"x", 0, 2, ""}}); }), "duplicate state dimension 'x'");
  EXPECT_EQ(error_of([] { StateSpace({{"x", 2, 1, ""}}); }), "state dimension 'x': min 2 must be below max 1");
  EXPECT_EQ(error_of([] { StateSpace({{"", 0, 1, ""}}); }), "state dimension with an empty name");
  EXPECT_THROW(StateSpace({{"x", NAN, 1, ""}}), Error);
}

TEST(ActionSet, RejectsBadDimensions) {
  EXPECT_EQ(error_of([] { ActionSet({{"u", {}, ""}}); }), "action dimension 'u' has no values");
  EXPECT_EQ(error_of([] { ActionSet({{"u", {0, 1, 0}, ""}}); }), "action dimension 'u' repeats a value");
  EXPECT_EQ(error_of([] { ActionSet({{"u", {0}, ""}, {"u", {1}, ""}}); }), "duplicate action dimension 'u'");
  EXPECT_EQ(ActionSet().size(), 0u);
}

TEST(ActionSet, FindIsExactWithinRoundOffAndNearestTiesGoLow) {
  ActionSet a({{"T", {7, 20.25, 33.5}, ""}, {"r", {0, 0.5, 1}, ""}});
  EXPECT_EQ(a.size(), 9u);
  EXPECT_EQ(a.dim_index("r"), 1u);
  EXPECT_EQ(error_of([&] { a.dim_index("x"); }), "unknown action dimension 'x' (actions: T, r)");
  const double close[2] = {20.25 * (1 + 1e-12), 0.5};
  EXPECT_EQ(a.find(close), 4u);
  const double off[2] = {20.26, 0.5};
  EXPECT_FALSE(a.find(off).has_value());
  const double nan[2] = {NAN, 0.5};
  EXPECT_FALSE(a.find(nan).has_value());
  EXPECT_EQ(a.nearest_component(1, 0.25), 0u);  // a tie between 0 and 0.5 goes to the lower value
  EXPECT_EQ(a.nearest_component(1, 0.26), 1u);
  EXPECT_EQ(a.nearest_component(0, -100), 0u);
  EXPECT_EQ(a.nearest_component(0, 1e9), 2u);
  const std::size_t c[2] = {2, 1};
  EXPECT_EQ(a.compose(c), 7u);
  EXPECT_EQ(a.component(7, 0), 2u);
  EXPECT_EQ(a.component(7, 1), 1u);
}

TEST(Spaces, HashIgnoresUnitsButNotNamesOrOrder) {
  const ActionSet a({{"u", {0, 1}, ""}});
  EXPECT_EQ(space_hash(StateSpace({{"x", 0, 1, "m"}}), a), space_hash(StateSpace({{"x", 0, 1, "km"}}), a));
  EXPECT_NE(space_hash(StateSpace({{"x", 0, 1, ""}}), a), space_hash(StateSpace({{"y", 0, 1, ""}}), a));
  const StateSpace s({{"x", 0, 1, ""}});
  EXPECT_NE(space_hash(s, ActionSet({{"u", {0, 1}, ""}})), space_hash(s, ActionSet({{"u", {1, 0}, ""}})));
  EXPECT_NE(space_hash(s, ActionSet({{"u", {0, 1}, ""}})), space_hash(s, ActionSet({{"v", {0, 1}, ""}})));
}
