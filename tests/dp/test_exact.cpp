// DP against brute force on the tiny integrator (exact grid), and bounds on a non-aligned grid.
#include <gtest/gtest.h>

#include "mdp/dp/oracle.hpp"
#include "tiny_problem.hpp"

namespace mdp::dp {
namespace {

using testing::brute_force;
using testing::tiny_yaml;

struct Fixture : ::testing::Test {
  Registry registry;
  void SetUp() override { testing::register_test_plugins(registry); }
  std::shared_ptr<const Problem> load(const std::string& yaml) {
    return Problem::load_string(yaml, "tiny.yaml", registry);
  }
};

DpOptions options(int points, int hold, bool discounted = false) {
  DpOptions o;
  o.grid = {{"x", points}};
  o.hold = hold;
  o.discounted = discounted;
  return o;
}

std::vector<std::vector<double>> starts() {
  std::vector<std::vector<double>> s;
  for (double c : {3.0, 12.0, 15.0, 20.0})  // 12: the best is the bound; 15, 20: leaving (absorbed) pays best
    for (double x : {0.0, 4.0, 9.0, 10.0}) s.push_back({x, c});
  return s;
}

// On an exact grid (every successor a grid point) both the grid's V_0 and the rollout of the DP
// policy equal the brute-force optimum over held action sequences, including the shorter last
// stage (horizon 7 = 3 + 3 + 1) and absorption (penalty -0.5 per step beats -2.5 at x = 10 when c = 15).
TEST_F(Fixture, ExactGridEqualsBruteForce) {
  auto p = load(tiny_yaml());
  const auto S = starts();
  for (int hold : {1, 2, 3, 7}) {
    auto r = solve_optimal(*p, options(11, hold), S, 1);
    for (std::size_t i = 0; i < S.size(); ++i) {
      const double bf = brute_force(*p, S[i], hold, 1.0);
      SCOPED_TRACE(fmt::format("hold {} x0 = {} c = {}", hold, S[i][0], S[i][1]));
      EXPECT_NEAR(r.grid_value[i], bf, 1e-9);
      EXPECT_NEAR(r.rollout.scenarios[i].values[1], bf, 1e-9);  // "return"
      EXPECT_NEAR(r.grid_estimate[i], bf / p->horizon(), 1e-12);
    }
  }
}

// Absorption is really exercised: from x = 10 with c = 20 the optimum leaves at once.
TEST_F(Fixture, AbsorbingIsChosenWhenItPaysBest) {
  auto p = load(tiny_yaml());
  const std::vector<std::vector<double>> S{{10.0, 20.0}};
  auto r = solve_optimal(*p, options(11, 1), S, 1);
  EXPECT_NEAR(r.grid_value[0], 7 * -0.5, 1e-12);
  // And with a harsh penalty it stays at the bound instead: -(10 - 20)^2/10 = -10 per step.
  auto q = load(tiny_yaml(1.0, 7, -50.0));
  auto s = solve_optimal(*q, options(11, 1), S, 1);
  EXPECT_NEAR(s.grid_value[0], 7 * -10.0, 1e-12);
}

TEST_F(Fixture, DiscountedEqualsBruteForce) {
  auto p = load(tiny_yaml(1.0, 7, -0.5, 0.8));
  const auto S = starts();
  for (int hold : {1, 3}) {
    auto r = solve_optimal(*p, options(11, hold, true), S, 1);
    for (std::size_t i = 0; i < S.size(); ++i)
      EXPECT_NEAR(r.grid_value[i], brute_force(*p, S[i], hold, 0.8), 1e-9) << "hold " << hold << " start " << i;
  }
}

// Off the grid: the rollout is a policy in the exact simulator, so it can never beat the true
// optimum (brute force over every per-step sequence). With a harsh penalty (never worth leaving)
// the value is continuous and the grid's estimate converges at the second order of linear
// interpolation; the rollout beats the estimate by no more than that error.
TEST_F(Fixture, OffGridRolloutIsALowerBoundAndEstimatesConverge) {
  auto p = load(tiny_yaml(0.37, 9, -50.0));
  const std::vector<std::vector<double>> S{{0.3, 6.3}, {8.8, 2.2}, {5.05, 5.5}, {9.9, 14.0}};
  std::vector<double> opt;
  for (const auto& x : S) opt.push_back(brute_force(*p, x, 1, 1.0));
  std::vector<double> errors;
  for (int points : {11, 41, 161}) {
    auto r = solve_optimal(*p, options(points, 1), S, 1);
    double err = 0.0;
    for (std::size_t i = 0; i < S.size(); ++i) err = std::max(err, std::abs(r.grid_value[i] - opt[i]));
    for (std::size_t i = 0; i < S.size(); ++i) {
      const double ret = r.rollout.scenarios[i].values[1];
      SCOPED_TRACE(
          fmt::format("{} points, start {}: rollout {} grid {} optimum {}", points, i, ret, r.grid_value[i], opt[i]));
      EXPECT_LE(ret, opt[i] + 1e-9);
      EXPECT_LE(ret, r.grid_value[i] + err + 1e-12);
      if (points == 161) {
        EXPECT_NEAR(ret, opt[i], 1e-3);
      }
    }
    errors.push_back(err);
  }
  EXPECT_GT(errors[0], 8 * errors[1]) << errors[0] << " " << errors[1];  // 4x finer: ~16x smaller
  EXPECT_GT(errors[1], 8 * errors[2]) << errors[1] << " " << errors[2];
  EXPECT_LT(errors[2], 2e-3);
}

// Where leaving pays best the value jumps at the bound, so near it the estimate converges only
// at first order; the rollout stays a lower bound.
TEST_F(Fixture, NearAnAbsorbingBoundTheRolloutStaysALowerBound) {
  auto p = load(tiny_yaml(0.37, 9));
  const std::vector<std::vector<double>> S{{0.3, 6.3}, {9.9, 14.0}, {0.9, 3.0}};
  double prev = std::numeric_limits<double>::infinity();
  for (int points : {11, 41, 161}) {
    auto r = solve_optimal(*p, options(points, 1), S, 1);
    double err = 0.0;
    for (std::size_t i = 0; i < S.size(); ++i) {
      const double opt = brute_force(*p, S[i], 1, 1.0);
      EXPECT_LE(r.rollout.scenarios[i].values[1], opt + 1e-9) << points << " points, start " << i;
      err = std::max(err, std::abs(r.grid_value[i] - opt));
    }
    EXPECT_LT(err, prev) << points << " points";
    prev = err;
  }
}

TEST_F(Fixture, ReplanningRolloutIsStillALowerBound) {
  auto p = load(tiny_yaml(0.37, 9));
  const std::vector<std::vector<double>> S{{0.3, 6.3}, {8.8, 2.2}};
  auto o = options(41, 3);
  o.replan = true;
  auto r = solve_optimal(*p, o, S, 1);
  for (std::size_t i = 0; i < S.size(); ++i)
    EXPECT_LE(r.rollout.scenarios[i].values[1], brute_force(*p, S[i], 1, 1.0) + 1e-9);
}

// constants: grid interpolates between slices; on a slice value it equals the per-episode solve.
TEST_F(Fixture, ConstantGridMatchesEpisodeSolveOnItsValues) {
  auto p = load(tiny_yaml());
  auto o = options(11, 2);
  const std::vector<std::vector<double>> S{{4.0, 5.0}, {9.0, 15.0}, {2.0, 10.0}};
  auto exact = solve_optimal(*p, o, S, 1);
  o.constants = DpOptions::Constants::grid;
  o.constant_grid = {{"c", 5}};  // 0, 5, 10, 15, 20
  auto grid = solve_optimal(*p, o, S, 1);
  for (std::size_t i = 0; i < S.size(); ++i) {
    EXPECT_NEAR(grid.grid_value[i], exact.grid_value[i], 1e-12);
    EXPECT_EQ(grid.rollout.scenarios[i].values, exact.rollout.scenarios[i].values);
  }
  // Between slices it interpolates the value (here between c = 5 and c = 10).
  auto mid = solve_optimal(*p, o, {{4.0, 7.5}}, 1);
  auto lo = solve_optimal(*p, options(11, 2), {{4.0, 5.0}, {4.0, 10.0}}, 1);
  EXPECT_NEAR(mid.grid_value[0], 0.5 * (lo.grid_value[0] + lo.grid_value[1]), 1e-12);
}

TEST_F(Fixture, DeterministicForAnyThreadCount) {
  auto p = load(tiny_yaml(0.37, 9));
  std::vector<std::vector<double>> S;
  for (int i = 0; i < 12; ++i) S.push_back({0.8 * i, 20.0 - 1.6 * i});
  auto one = solve_optimal(*p, options(41, 2), S, 1);
  auto two = solve_optimal(*p, options(41, 2), S, 2);
  auto four = solve_optimal(*p, options(41, 2), S, 4);
  EXPECT_EQ(one.grid_value, two.grid_value);
  EXPECT_EQ(one.grid_value, four.grid_value);
  for (std::size_t i = 0; i < S.size(); ++i) {
    EXPECT_EQ(one.rollout.scenarios[i].values, two.rollout.scenarios[i].values);
    EXPECT_EQ(one.rollout.scenarios[i].values, four.rollout.scenarios[i].values);
  }
  auto o = options(41, 2);
  o.constants = DpOptions::Constants::grid;
  o.constant_grid = {{"c", 9}};
  auto g1 = solve_optimal(*p, o, S, 1), g3 = solve_optimal(*p, o, S, 3);
  EXPECT_EQ(g1.grid_value, g3.grid_value);
}

}  // namespace
}  // namespace mdp::dp
