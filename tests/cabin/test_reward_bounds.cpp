// Problem::reward_bounds on the paper's cabin: no realised reward ever exceeds its bound (random
// held-action policies, absorption included), the bound bites where comfort is out of reach, the
// one-step box is the hull of the successors (the exact step is monotone), and models that cannot
// bound boxes say so.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include <fmt/format.h>

#include "cabin_fixture.hpp"

using namespace mdp;
using cabin_test::example;

namespace {

std::string paper() { return example("cabin/paper.yaml"); }

std::vector<std::vector<double>> probe_states(const Problem& p) {
  const auto& S = p.train_scenarios();
  std::vector<std::vector<double>> states(S.begin(), S.begin() + 30);
  states.push_back({49.5, 49.5, 40});  // heating leaves the legal region: absorbed
  states.push_back({0.5, 0.5, 0});
  states.push_back({24, 24, 24});
  return states;
}

void expect_no_reward_above_its_bound(const Problem& p) {
  ASSERT_TRUE(p.bounds_rewards());
  const int steps = 300;
  std::vector<double> bounds(steps), work(4 * p.state_space().dims().size());
  std::mt19937_64 rng(42);
  long checks = 0, biting = 0, absorbed = 0;
  for (const auto& x0 : probe_states(p)) {
    ASSERT_TRUE(p.reward_bounds(x0, bounds, work));
    for (int policy = 0; policy < 8; ++policy) {
      Episode ep = p.make_episode(1);
      p.reset(ep, x0);
      std::size_t a = 0;
      for (int k = 0, hold = 0; k < steps; ++k, --hold) {
        if (hold <= 0) {
          a = policy == 0 ? p.actions().size() - 1 : rng() % p.actions().size();  // policy 0: full heat
          hold = 1 + static_cast<int>(rng() % 40);
        }
        const auto out = p.step(ep, a);
        ASSERT_LE(out.reward, bounds[static_cast<std::size_t>(k)]) << "step " << k + 1 << " from " << x0[0];
        ++checks;
        if (bounds[static_cast<std::size_t>(k)] <= -1.0) ++biting;
        if (out.absorbed) ++absorbed;
      }
    }
  }
  EXPECT_GT(biting, checks / 20);  // the bound is not 0 everywhere
  EXPECT_GT(absorbed, 0);          // and the penalty path was exercised
}

TEST(RewardBounds, NoRealisedRewardExceedsItsBound) { expect_no_reward_above_its_bound(*cabin_test::load(paper())); }

TEST(RewardBounds, NoRealisedRewardExceedsItsBoundWithRk4) {
  expect_no_reward_above_its_bound(*cabin_test::load(paper(), {"transition.integrator=rk4"}));
}

TEST(RewardBounds, FirstStepBoundsAreTheClosedFormValues) {
  auto l = cabin_test::load(paper());
  std::vector<double> bounds(1), work(12);
  const double fan_only = -2.0 * 1.0 / 30000.0;  // 1 l/s at 2 W per l/s, energy weight 30000
  ASSERT_TRUE(l->reward_bounds(std::vector<double>{24, 24, 24}, bounds, work));
  EXPECT_DOUBLE_EQ(bounds[0], fan_only);  // in comfort: only the fan's power is unavoidable
  ASSERT_TRUE(l->reward_bounds(std::vector<double>{2, 2, 0}, bounds, work));
  EXPECT_DOUBLE_EQ(bounds[0], -1.0 + fan_only);  // 21 K below comfort: one 2-s step cannot get there
}

TEST(RewardBounds, OneStepBoxIsTheHullOfTheSuccessors) {
  auto l = cabin_test::load(paper());
  const Problem& p = *l;
  const auto& box = dynamic_cast<const BoxTransition&>(p.transition());
  for (const auto& x0 : probe_states(p)) {
    std::vector<double> lo(3), hi(3), x_min(3, 1e300), x_max(3, -1e300);
    box.successor_box(x0, x0, lo, hi);
    for (std::size_t a = 0; a < p.actions().size(); ++a) {
      Episode ep = p.make_episode(1);
      p.reset(ep, x0);
      p.step(ep, a);
      for (std::size_t i = 0; i < 3; ++i) {
        x_min[i] = std::min(x_min[i], ep.x[i]);
        x_max[i] = std::max(x_max[i], ep.x[i]);
      }
    }
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_NEAR(lo[i], x_min[i], 1e-12);
      EXPECT_NEAR(hi[i], x_max[i], 1e-12);
    }
  }
}

TEST(RewardBounds, OnlyWhereTheModelCanBoundBoxes) {
  auto car = cabin_test::load(example("mountaincar/mountaincar.yaml"));
  EXPECT_FALSE(car->bounds_rewards());
  std::vector<double> bounds(5, 7.0), work(8);
  EXPECT_FALSE(car->reward_bounds(std::vector<double>{-0.5, 0.0}, bounds, work));
  EXPECT_EQ(bounds[0], 7.0);  // nothing written
  // The example plugin's reward wraps comfort-energy and does not bound itself over boxes.
  auto noise = cabin_test::load(example("cabin/fan-noise.yaml"), {fmt::format("plugins=[{}]", MDP_FAN_NOISE)});
  EXPECT_FALSE(noise->bounds_rewards());
}

}  // namespace
