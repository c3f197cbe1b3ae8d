// The plan is the exact optimum over held-action sequences: against a closed form and brute force
// on the tiny integrator, and against the DP oracle's return and grid estimate.
#include <gtest/gtest.h>

#include <functional>
#include <limits>

#include "mdp/dp/oracle.hpp"
#include "mpc_fixture.hpp"

namespace mdp::mpc {
namespace {

using dp::testing::brute_force;
using testing::controller;
using testing::Fixture;
using testing::rollout;

std::size_t first_act(const Problem& p, MpcController& c, std::vector<double> x0, int t = 0) {
  Episode ep = p.make_episode(1);
  p.reset(ep, x0);
  ep.t = t;
  return c.act(p.observe(ep));
}

// x' = x + u toward a reachable target c: the optimum steps toward c once per step, then holds
// u = 0 (index 1); every other sequence is strictly worse (a harsh penalty: leaving never pays).
TEST(MpcOptimum, ReproducesTheClosedFormOpenLoopSequence) {
  Fixture f;
  auto p = f.tiny("type: mpc, horizon: 7, block: 1", 1.0, 7, -50);
  auto c = controller(*p);
  struct Case {
    double x0, target;
  };
  for (const Case k : {Case{2, 5}, Case{9, 4}, Case{6, 6}, Case{0, 7}}) {
    SCOPED_TRACE(fmt::format("x0 = {} c = {}", k.x0, k.target));
    c->reset();
    first_act(*p, *c, {k.x0, k.target});
    std::vector<std::size_t> expected;
    double x = k.x0;
    for (int t = 0; t < 7; ++t) {
      const std::size_t a = x < k.target ? 2 : x > k.target ? 0 : 1;
      x += static_cast<double>(a) - 1.0;
      expected.push_back(a);
    }
    const auto plan = c->last_plan();
    EXPECT_EQ(std::vector<std::size_t>(plan.begin(), plan.end()), expected);
    EXPECT_NEAR(c->last_value(), brute_force(*p, std::vector<double>{k.x0, k.target}, 1, 1.0), 1e-12);
    const double planned = c->last_value();
    EXPECT_NEAR(rollout(*p, *c, std::vector<double>{k.x0, k.target}), planned, 1e-12);  // re-planning agrees
  }
}

// Every held-action sequence enumerated independently (ties: the lowest indices, in order).
std::vector<std::size_t> enumerate_best(const Problem& p, std::vector<double> x0, int block, double* value) {
  const int H = p.horizon(), D = (H + block - 1) / block;
  const std::size_t A = p.actions().size();
  std::vector<std::size_t> seq(static_cast<std::size_t>(D), 0), best;
  double best_v = -std::numeric_limits<double>::infinity();
  for (;;) {
    Episode ep = p.make_episode();
    p.reset(ep, x0);
    double v = 0.0;
    for (int t = 0; t < H && !ep.terminated; ++t) v += p.step(ep, seq[static_cast<std::size_t>(t / block)]).reward;
    if (v > best_v) best_v = v, best = seq;
    std::size_t d = seq.size();
    while (d > 0 && ++seq[d - 1] == A) seq[--d] = 0;
    if (d == 0) break;
  }
  *value = best_v;
  return best;
}

TEST(MpcOptimum, MoveBlockedPlanEqualsEnumerationWithAShorterLastBlock) {
  Fixture f;
  for (double gain : {1.0, 0.37}) {
    for (int block : {1, 2, 3, 7}) {
      auto p = f.tiny(fmt::format("type: mpc, horizon: 7, block: {}", block), gain);
      auto c = controller(*p);
      for (const auto& x0 : {std::vector<double>{0.3, 6.3}, {8.8, 2.2}, {10, 20}, {4, 12}}) {
        SCOPED_TRACE(fmt::format("gain {} block {} x0 = {} c = {}", gain, block, x0[0], x0[1]));
        double value = 0.0;
        const auto best = enumerate_best(*p, x0, block, &value);
        c->reset();
        first_act(*p, *c, x0);
        const auto plan = c->last_plan();
        EXPECT_EQ(std::vector<std::size_t>(plan.begin(), plan.end()), best);
        EXPECT_NEAR(c->last_value(), value, 1e-12);
      }
    }
  }
}

TEST(MpcOptimum, HorizonIsClippedToTheStepsLeft) {
  Fixture f;
  auto p = f.tiny("type: mpc, horizon: 7, block: 3");
  auto c = controller(*p);
  first_act(*p, *c, {2, 5}, 0);
  EXPECT_EQ(c->last_plan().size(), 3u);  // 3 + 3 + 1
  first_act(*p, *c, {4, 5}, 5);
  EXPECT_EQ(c->last_plan().size(), 1u);  // 2 steps left: one block of 2
  // From x = 4 toward 5: holding +1 pays 0 then -0.1 (overshoot), holding 0 pays -0.1 twice.
  EXPECT_EQ(c->last_plan()[0], 2u);
  EXPECT_NEAR(c->last_value(), -0.1, 1e-12);
}

TEST(MpcOptimum, DiscountedObjectiveUsesTheProblemDiscount) {
  Fixture f;
  auto p = Problem::load_string(dp::testing::tiny_yaml(0.37, 7, -0.5, 0.8) +
                                    "controllers:\n  mpc: {type: mpc, horizon: 7, block: 2, discounted: true}\n",
                                "tiny.yaml", *f.registry);
  auto c = controller(*p);
  for (const auto& x0 : {std::vector<double>{0.3, 6.3}, {9.9, 14}}) {
    first_act(*p, *c, x0);
    EXPECT_NEAR(c->last_value(), brute_force(*p, x0, 2, 0.8), 1e-12);
  }
}

// Terminal hold: the leaf's last action held N more steps, within the episode.
TEST(MpcOptimum, TerminalHoldExtendsTheLeafsLastAction) {
  Fixture f;
  auto p = f.tiny("type: mpc, horizon: 2, block: 1, terminal: {hold: 3}", 1.0, 7, -50);
  auto c = controller(*p);
  first_act(*p, *c, {0, 9});
  // Two planned steps then three more of the second action: +1 all along is best (x = 5).
  double expected = 0.0;
  for (int x = 1; x <= 5; ++x) expected -= (x - 9.0) * (x - 9.0) / 10.0;
  EXPECT_NEAR(c->last_value(), expected, 1e-12);
  first_act(*p, *c, {0, 9}, 4);  // 3 steps left: 2 planned, a tail of 1
  EXPECT_NEAR(c->last_value(), -(1 - 9.0) * (1 - 9.0) / 10 - (2 - 9.0) * (2 - 9.0) / 10 - (3 - 9.0) * (3 - 9.0) / 10,
              1e-12);
}

struct OracleCase {
  double gain;
  int horizon, points, hold;
  double penalty;
};

// MPC over the whole episode with B = the oracle's hold optimises over the same held sequences
// exactly: its value is at least the oracle's rollout and within the grid's error of V_0. On an
// exact grid that error is 0; off it, the oracle's own estimate of it is the change of V_0 from a
// 4x coarser grid (second-order convergence: about 15 times the finer grid's error).
TEST(MpcOptimum, MatchesTheDpOracle) {
  Fixture f;
  // Integer starts on the exact grid (every successor a grid point), any starts off it.
  const std::vector<std::vector<double>> exact{{0, 3}, {4, 12}, {9, 15}, {10, 20}, {4, 3}};
  const std::vector<std::vector<double>> off{{0.3, 6.3}, {8.8, 2.2}, {5.05, 5.5}, {9.9, 14.0}};
  for (const OracleCase k : {OracleCase{1.0, 7, 11, 2, -0.5}, OracleCase{1.0, 7, 11, 3, -0.5},
                             OracleCase{0.37, 9, 161, 1, -50}, OracleCase{0.37, 9, 161, 3, -50}}) {
    auto p = f.tiny(fmt::format("type: mpc, horizon: {}, block: {}", k.horizon, k.hold), k.gain, k.horizon, k.penalty);
    const auto& S = k.gain == 1.0 ? exact : off;
    dp::DpOptions o;
    o.grid = {{"x", k.points}};
    o.hold = k.hold;
    const auto r = dp::solve_optimal(*p, o, S, 1);
    o.grid = {{"x", (k.points - 1) / 4 + 1}};
    const auto coarse = dp::solve_optimal(*p, o, S, 1);
    auto c = controller(*p);
    for (std::size_t i = 0; i < S.size(); ++i) {
      SCOPED_TRACE(fmt::format("gain {} hold {} start {}", k.gain, k.hold, i));
      const double grid_error = k.gain == 1.0 ? 1e-9 : std::abs(r.grid_value[i] - coarse.grid_value[i]);
      c->reset();
      first_act(*p, *c, S[i]);
      EXPECT_GE(c->last_value(), r.rollout.scenarios[i].values[1] - 1e-9);  // "return"
      EXPECT_NEAR(c->last_value(), r.grid_value[i], grid_error);
      EXPECT_LT(grid_error, 0.1 * (1 + std::abs(r.grid_value[i])));  // a sane grid
    }
  }
}

// With B = 1 and the whole episode the closed loop is the true optimum: never below the oracle.
TEST(MpcOptimum, ClosedLoopWithBlockOneIsTheOptimum) {
  Fixture f;
  auto p = f.tiny("type: mpc, horizon: 9, block: 1", 0.37, 9, -50);
  dp::DpOptions o;
  o.grid = {{"x", 41}};
  o.hold = 3;
  const std::vector<std::vector<double>> S{{0.3, 6.3}, {8.8, 2.2}};
  const auto r = dp::solve_optimal(*p, o, S, 1);
  auto c = controller(*p);
  for (std::size_t i = 0; i < S.size(); ++i) {
    const double ret = rollout(*p, *c, S[i]);
    EXPECT_NEAR(ret, brute_force(*p, S[i], 1, 1.0), 1e-9);
    EXPECT_GE(ret, r.rollout.scenarios[i].values[1] - 1e-9);
  }
}

}  // namespace
}  // namespace mdp::mpc
