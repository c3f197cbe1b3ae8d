// The fused planning step (Problem::planning_step) against Problem::step: the same next state,
// reward and absorption bit for bit, over random held-action rollouts on the paper's cabin, the
// two-zone cabin and the RK4 integrator; and none where the reward is not the comfort-energy one.
#include <gtest/gtest.h>

#include <random>

#include <fmt/format.h>

#include "cabin_fixture.hpp"

using namespace mdp;
using cabin_test::example;

namespace {

std::vector<std::vector<double>> starts(const Problem& p) {
  const auto& S = p.train_scenarios();
  std::vector<std::vector<double>> out(S.begin(), S.begin() + 40);
  std::vector<double> hot(S[0].size()), cold(S[0].size());
  for (std::size_t i = 0; i < hot.size(); ++i) {
    hot[i] = p.state_space().dims()[i].max - 0.5;  // heating leaves the legal region at once
    cold[i] = p.state_space().dims()[i].min + 0.5;
  }
  out.push_back(hot);
  out.push_back(cold);
  return out;
}

/// Steps both ways along random held actions; returns the steps compared.
long compare_rollouts(const Problem& p) {
  const auto fast = p.planning_step();
  EXPECT_NE(fast, nullptr);
  if (!fast) return 0;
  std::mt19937_64 rng(7);
  long compared = 0, absorbed_runs = 0;
  const auto states = starts(p);
  for (std::size_t s = 0; s < states.size(); ++s) {
    const auto& x0 = states[s];
    const bool full_heat = s + 2 == states.size();  // the hot start, heated until it leaves
    Episode ep = p.make_episode(1);
    p.reset(ep, x0);
    std::vector<double> x = x0;
    std::size_t a = 0;
    for (int k = 0, hold = 0; k < 400; ++k, --hold) {
      if (hold <= 0) {
        a = full_heat ? p.actions().size() - 1 : rng() % p.actions().size();
        hold = 1 + static_cast<int>(rng() % 30);
      }
      bool absorbed = false;
      const double r = fast->step(x, a, absorbed);
      const auto out = p.step(ep, a);
      if (r != out.reward || absorbed != out.absorbed || x != ep.x) {
        ADD_FAILURE() << "step " << k << " from " << x0[0] << ": reward " << r << " vs " << out.reward << ", T_c "
                      << x[0] << " vs " << ep.x[0];
        return compared;
      }
      ++compared;
      if (absorbed) {
        ++absorbed_runs;
        break;  // the fused step takes unabsorbed states only
      }
    }
  }
  EXPECT_GT(absorbed_runs, 0);
  return compared;
}

TEST(PlanningStep, PaperCabinIsProblemStepBitForBit) {
  auto l = cabin_test::load(example("cabin/paper.yaml"));
  EXPECT_GT(compare_rollouts(*l), 10000);
}

TEST(PlanningStep, TwoZoneCabinIsProblemStepBitForBit) {
  auto l = cabin_test::load(example("cabin/two-zone.yaml"));
  EXPECT_GT(compare_rollouts(*l), 10000);
}

TEST(PlanningStep, Rk4IntegratorIsProblemStepBitForBit) {
  auto l = cabin_test::load(example("cabin/paper.yaml"), {"transition.integrator=rk4"});
  EXPECT_GT(compare_rollouts(*l), 10000);
}

TEST(PlanningStep, NoneForOtherRewardsOrModels) {
  auto car = cabin_test::load(example("mountaincar/mountaincar.yaml"));
  EXPECT_EQ(car->planning_step(), nullptr);
  // The example plugin's reward wraps comfort-energy: the fused step does not know it.
  auto noise = cabin_test::load(example("cabin/fan-noise.yaml"), {fmt::format("plugins=[{}]", MDP_FAN_NOISE)});
  EXPECT_EQ(noise->planning_step(), nullptr);
}

}  // namespace
