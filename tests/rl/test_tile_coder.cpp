// Tile coder against hand-computed indices (layout and offsets as documented in tile_coder.hpp).
#include <gtest/gtest.h>

#include "common.hpp"
#include "mdp/error.hpp"
#include "mdp/rl/tile_coder.hpp"

namespace mdp::rl {
namespace {

StateSpace xy() { return StateSpace({{"x", 0.0, 1.0, ""}, {"y", 0.0, 2.0, ""}}); }
ActionSet u01() { return ActionSet({{"u", {0.0, 1.0}, ""}}); }

TileVariable var(std::string name, bool action, double lo, double hi, std::uint32_t n) {
  return TileVariable{std::move(name), action, lo, hi, n};
}

std::vector<TileCoder::Index> features(const TileCoder& c, std::vector<double> x, std::size_t a) {
  std::vector<std::uint64_t> sp(c.tilings());
  c.state_part(x, sp.data());
  std::vector<TileCoder::Index> f(c.tilings());
  c.features(sp.data(), a, f.data());
  return f;
}

TEST(TileCoder, OffsetsFollowSuttonBarto) {
  // uniform: k/n for every variable; asymmetric: (k (2i+1) mod n)/n.
  EXPECT_DOUBLE_EQ(tiling_offset(Offsets::uniform, 3, 4, 5), 0.75);
  EXPECT_DOUBLE_EQ(tiling_offset(Offsets::asymmetric, 1, 4, 0), 0.25);
  EXPECT_DOUBLE_EQ(tiling_offset(Offsets::asymmetric, 1, 4, 1), 0.75);
  EXPECT_DOUBLE_EQ(tiling_offset(Offsets::asymmetric, 3, 8, 2), 7.0 / 8.0);  // 15 mod 8
  EXPECT_DOUBLE_EQ(tiling_offset(Offsets::asymmetric, 0, 8, 3), 0.0);
}

TEST(TileCoder, UniformOffsetsWithAnActionVariable) {
  // x in [0,1] with 2 intervals, u in [0,1] with 1 interval, 2 tilings: 3 x 2 = 6 cells per tiling,
  // strides u: 1 (actions innermost), x: 2. x = 0.3 -> scaled 0.6; tiling 1 shifts by 0.5.
  TilingGroup g{"g", 2, Offsets::uniform, 0, {var("x", false, 0, 1, 2), var("u", true, 0, 1, 1)}};
  TileCoder c({g}, xy(), u01());
  EXPECT_EQ(c.size(), 12u);
  EXPECT_EQ(c.tilings(), 2u);
  // action u=1 (index 1): tiling 0: x tile 0, u tile 1 -> 1; tiling 1: x tile floor(1.1)=1, u tile floor(1.5)=1 ->
  // 6+2+1
  EXPECT_EQ(features(c, {0.3, 0.0}, 1), (std::vector<TileCoder::Index>{1, 9}));
  EXPECT_EQ(features(c, {0.3, 0.0}, 0), (std::vector<TileCoder::Index>{0, 8}));
  // y is not in the group: it does not matter.
  EXPECT_EQ(features(c, {0.3, 1.9}, 0), (std::vector<TileCoder::Index>{0, 8}));
}

TEST(TileCoder, AsymmetricOffsets) {
  // x: 2 intervals (scaled 0.6 at x=0.3), y in [0,2] with 4 intervals (scaled 2.6 at y=1.3), 4 tilings.
  // Offsets (x, y): k0 (0,0) k1 (.25,.75) k2 (.5,.5) k3 (.75,.25) -> tiles (0,2) (0,3) (1,3) (1,2).
  // 3 x 5 = 15 cells, strides y: 1, x: 5.
  TilingGroup g{"g", 4, Offsets::asymmetric, 0, {var("x", false, 0, 1, 2), var("y", false, 0, 2, 4)}};
  TileCoder c({g}, xy(), u01());
  EXPECT_EQ(c.size(), 60u);
  EXPECT_EQ(features(c, {0.3, 1.3}, 0), (std::vector<TileCoder::Index>{2, 18, 38, 52}));
  EXPECT_EQ(features(c, {0.3, 1.3}, 1), (std::vector<TileCoder::Index>{2, 18, 38, 52}));
}

TEST(TileCoder, ClampsOutsideTheRange) {
  TilingGroup g{"g", 4, Offsets::asymmetric, 0, {var("x", false, 0, 1, 2), var("y", false, 0, 2, 4)}};
  TileCoder c({g}, xy(), u01());
  // x = 5 clamps to 1 (scaled 2, top tile 2); y = -1 clamps to 0 (tile 0 at every offset < 1).
  EXPECT_EQ(features(c, {5.0, -1.0}, 0), (std::vector<TileCoder::Index>{10, 25, 40, 55}));
  EXPECT_EQ(features(c, {1.0, 0.0}, 0), features(c, {5.0, -1.0}, 0));
  EXPECT_EQ(tile_coordinate(-3.0, 0, 1, 2, 0.9), 0u);
  EXPECT_EQ(tile_coordinate(9.0, 0, 1, 2, 0.9), 2u);
}

TEST(TileCoder, GroupsAreStackedInOrder) {
  TilingGroup a{"a", 2, Offsets::uniform, 0, {var("x", false, 0, 1, 2), var("u", true, 0, 1, 1)}};
  TilingGroup b{"b", 4, Offsets::asymmetric, 0, {var("x", false, 0, 1, 2), var("y", false, 0, 2, 4)}};
  TileCoder c({a, b}, xy(), u01());
  EXPECT_EQ(c.size(), 72u);
  EXPECT_EQ(features(c, {0.3, 1.3}, 1), (std::vector<TileCoder::Index>{1, 9, 14, 30, 50, 64}));
}

TEST(TileCoder, HashedGroupsStayInRange) {
  TilingGroup a{"a", 2, Offsets::uniform, 0, {var("x", false, 0, 1, 2), var("u", true, 0, 1, 1)}};
  TilingGroup h{
      "h", 8, Offsets::asymmetric, 7, {var("x", false, 0, 1, 50), var("y", false, 0, 2, 50), var("u", true, 0, 1, 1)}};
  TileCoder c({a, h}, xy(), u01());
  EXPECT_EQ(c.size(), 12u + 7u);
  Rng rng(5);
  std::vector<int> hits(7, 0);
  for (int i = 0; i < 2000; ++i) {
    const auto f = features(c, {rng.uniform(-0.5, 1.5), rng.uniform(-1, 3)}, rng.below(2));
    for (std::size_t t = 2; t < f.size(); ++t) {
      ASSERT_GE(f[t], 12u);
      ASSERT_LT(f[t], 19u);
      ++hits[f[t] - 12];
    }
  }
  for (int k : hits) EXPECT_GT(k, 1000);  // 16000 draws over 7 cells: all used
}

TEST(TileCoder, RejectsWhatDoesNotFit) {
  TilingGroup g{"g", 2, Offsets::uniform, 0, {var("speed", false, 0, 1, 2)}};
  EXPECT_THROW(TileCoder({g}, xy(), u01()), Error);
  TilingGroup k{"g", 2, Offsets::uniform, 0, {var("x", true, 0, 1, 2)}};  // x is a state variable
  EXPECT_THROW(TileCoder({k}, xy(), u01()), Error);
  TilingGroup big{"g",
                  100,
                  Offsets::uniform,
                  0,
                  {var("x", false, 0, 1, 10000), var("y", false, 0, 2, 10000), var("u", true, 0, 1, 1)}};
  EXPECT_THROW(TileCoder({big}, xy(), u01()), Error);
}

TEST(TileCoder, ConfigErrorsNameTheKey) {
  auto bad = [](const std::string& tiles) {
    try {
      test::mountain_car({"solver.tiles=" + tiles});
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(bad("[{tilings: 8, variables: {speed: {intervals: 8}}}]").find("solver.tiles.0.variables.speed"),
            std::string::npos);
  EXPECT_NE(bad("[{tilings: 8, variables: {position: {intervals: 0}}}]").find("intervals"), std::string::npos);
  EXPECT_NE(bad("[{tilings: 8, variables: {position: {min: 1, max: 0, intervals: 4}}}]").find("max"),
            std::string::npos);
  EXPECT_NE(bad("[{tilings: 8, offsets: diagonal, variables: {position: {intervals: 4}}}]").find("offsets"),
            std::string::npos);
  EXPECT_NE(bad("[{tilings: 8, variables: {position: {intervals: 4, size: 3}}}]").find("unknown key"),
            std::string::npos);
}

}  // namespace
}  // namespace mdp::rl
