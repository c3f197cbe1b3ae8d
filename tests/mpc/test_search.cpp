// Branch-and-bound returns what exhaustive search returns (it only skips what cannot win); the
// plan does not depend on history; clones and parameters.
#include <gtest/gtest.h>

#include "mpc_fixture.hpp"

namespace mdp::mpc {
namespace {

using testing::controller;
using testing::Fixture;

struct Plan {
  std::size_t action;
  double value;
  long blocks;
  long steps;
};

Plan plan_at(const Problem& p, MpcController& c, std::span<const double> x0, int t = 0) {
  Episode ep = p.make_episode(1);
  p.reset(ep, x0);
  ep.t = t;
  const auto a = c.act(p.observe(ep));
  return {a, c.last_value(), c.last_blocks_stepped(), c.last_steps_taken()};
}

std::vector<std::string> cabin_mpc(const std::string& extra) {
  std::vector<std::string> s{"controllers.m.horizon=6", "controllers.m.block=3"};
  if (!extra.empty()) s.push_back(extra);
  return s;
}

// The cabin's reward is never positive: 0 bounds one step's reward.
TEST(MpcBranchAndBound, SameActionAsExhaustiveOnTheCabin) {
  Fixture f;
  auto exhaustive = f.cabin(cabin_mpc(""));
  auto bounded = f.cabin(cabin_mpc("controllers.m.step_reward_bound=0"));
  auto loose = f.cabin(cabin_mpc("controllers.m.step_reward_bound=3"));
  auto e = controller(*exhaustive, "m"), b = controller(*bounded, "m"), l = controller(*loose, "m");
  long pruned_blocks = 0, all_blocks = 0;
  const auto& S = exhaustive->train_scenarios();
  std::vector<std::vector<double>> states(S.begin(), S.begin() + 6);
  states.push_back({45, 45, 20});
  states.push_back({24, 24, 24});  // in comfort: many near-ties
  for (std::size_t i = 0; i < states.size(); ++i) {
    SCOPED_TRACE(fmt::format("state {}", i));
    const auto pe = plan_at(*exhaustive, *e, states[i]), pb = plan_at(*bounded, *b, states[i]),
               pl = plan_at(*loose, *l, states[i]);
    EXPECT_EQ(pe.action, pb.action);
    EXPECT_EQ(pe.action, pl.action);
    EXPECT_EQ(pe.value, pb.value);
    EXPECT_EQ(pe.value, pl.value);
    EXPECT_EQ(std::vector<std::size_t>(e->last_plan().begin(), e->last_plan().end()),
              std::vector<std::size_t>(b->last_plan().begin(), b->last_plan().end()));
    EXPECT_EQ(pe.blocks, 60 + 60 * 60);  // every node of the two-level tree
    pruned_blocks += pb.blocks;
    all_blocks += pe.blocks;
  }
  EXPECT_LT(pruned_blocks, all_blocks);  // the bound really prunes
}

// The model's reachable-set bound (Problem::reward_bounds) is a valid bound, so it only skips work:
// the paper's own setting (H 30, B 15, tail 100) plans exactly what exhaustive search plans.
TEST(MpcBranchAndBound, ReachableBoundPlansWhatExhaustiveSearchPlans) {
  Fixture f;
  const std::vector<std::string> paper{"controllers.m.horizon=30", "controllers.m.block=15",
                                       "controllers.m.terminal.hold=100"};
  auto with = [&](std::vector<std::string> extra) {
    extra.insert(extra.end(), paper.begin(), paper.end());
    return f.cabin(extra);
  };
  auto exhaustive = with({}), declared = with({"controllers.m.step_reward_bound=0"}),
       reachable = with({"controllers.m.reachable_bound=true"}),
       both = with({"controllers.m.step_reward_bound=0", "controllers.m.reachable_bound=true"});
  auto e = controller(*exhaustive, "m"), d = controller(*declared, "m"), r = controller(*reachable, "m"),
       b = controller(*both, "m");
  const auto& S = exhaustive->train_scenarios();
  std::vector<std::vector<double>> states(S.begin(), S.begin() + 4);
  for (auto x : {std::vector<double>{45, 45, 20}, {3, 8, 0}, {24, 24, 24}, {49, 40, 40}}) states.push_back(x);
  long declared_steps = 0, both_steps = 0;
  for (std::size_t i = 0; i < states.size(); ++i) {
    SCOPED_TRACE(fmt::format("state {}", i));
    const auto pe = plan_at(*exhaustive, *e, states[i]), pd = plan_at(*declared, *d, states[i]),
               pr = plan_at(*reachable, *r, states[i]), pb = plan_at(*both, *b, states[i]);
    for (const auto& other : {pd, pr, pb}) {
      EXPECT_EQ(pe.action, other.action);
      EXPECT_EQ(pe.value, other.value);
    }
    EXPECT_EQ(std::vector<std::size_t>(e->last_plan().begin(), e->last_plan().end()),
              std::vector<std::size_t>(b->last_plan().begin(), b->last_plan().end()));
    EXPECT_LE(pb.steps, pd.steps);
    declared_steps += pd.steps;
    both_steps += pb.steps;
  }
  EXPECT_LT(both_steps, declared_steps);  // it prunes more than the declared bound alone
}

// The fused planning step gives Problem::step's numbers, so plans and their values are the same.
TEST(MpcSearch, FusedStepPlansWhatProblemStepPlans) {
  Fixture f;
  const std::vector<std::string> paper{"controllers.m.horizon=30", "controllers.m.block=15",
                                       "controllers.m.terminal.hold=100", "controllers.m.step_reward_bound=0",
                                       "controllers.m.reachable_bound=true"};
  auto plain_sets = paper;
  plain_sets.push_back("controllers.m.fused_step=false");
  auto fused = f.cabin(paper), plain = f.cabin(plain_sets);
  auto a = controller(*fused, "m"), b = controller(*plain, "m");
  const auto& S = fused->test_scenarios();
  for (std::size_t i = 0; i < 6; ++i) {
    const auto pa = plan_at(*fused, *a, S[i]), pb = plan_at(*plain, *b, S[i]);
    EXPECT_EQ(pa.action, pb.action);
    EXPECT_EQ(pa.value, pb.value);
    EXPECT_EQ(pa.steps, pb.steps);  // the same search, step for step
  }
}

TEST(MpcBranchAndBound, ReachableBoundWithTheDiscountedObjective) {
  Fixture f;
  auto exhaustive = f.cabin(cabin_mpc("controllers.m.discounted=true"));
  auto reachable = f.cabin({"controllers.m.horizon=6", "controllers.m.block=3", "controllers.m.discounted=true",
                            "controllers.m.reachable_bound=true", "controllers.m.terminal.hold=20"});
  auto exhaustive_tail = f.cabin({"controllers.m.horizon=6", "controllers.m.block=3", "controllers.m.discounted=true",
                                  "controllers.m.terminal.hold=20"});
  auto e = controller(*exhaustive_tail, "m"), r = controller(*reachable, "m");
  for (const auto& x0 : {std::vector<double>{10, 12, 5}, {40, 38, 35}, {23.5, 24, 20}}) {
    const auto pe = plan_at(*exhaustive_tail, *e, x0), pr = plan_at(*reachable, *r, x0);
    EXPECT_EQ(pe.action, pr.action);
    EXPECT_EQ(pe.value, pr.value);
  }
}

TEST(MpcBranchAndBound, SameActionAsExhaustiveOnTheIntegrator) {
  Fixture f;
  for (const char* extra : {"", ", terminal: {hold: 2}"}) {
    auto pe = f.tiny(std::string("type: mpc, horizon: 6, block: 2") + extra, 0.37, 9);
    auto pb = f.tiny(std::string("type: mpc, horizon: 6, block: 2, step_reward_bound: 0") + extra, 0.37, 9);
    auto e = controller(*pe), b = controller(*pb);
    for (const auto& x0 : {std::vector<double>{0.3, 6.3}, {8.8, 2.2}, {9.9, 14.0}, {5, 5}, {10, 20}})
      for (int t : {0, 2, 5}) {
        const auto a = plan_at(*pe, *e, x0, t), c = plan_at(*pb, *b, x0, t);
        EXPECT_EQ(a.action, c.action) << x0[0] << " " << x0[1] << " t " << t << extra;
        EXPECT_EQ(a.value, c.value);
      }
  }
}

// The previous plan only orders the search: a controller with a history plans what a fresh one does.
TEST(MpcSearch, PlanDoesNotDependOnHistory) {
  Fixture f;
  auto p = f.cabin(cabin_mpc("controllers.m.step_reward_bound=0"));
  auto used = controller(*p, "m");
  const auto& S = p->train_scenarios();
  for (std::size_t i = 0; i < 4; ++i) plan_at(*p, *used, S[i]);
  for (std::size_t i = 4; i < 8; ++i) {
    auto fresh = controller(*p, "m");
    const auto a = plan_at(*p, *used, S[i]), b = plan_at(*p, *fresh, S[i]);
    EXPECT_EQ(a.action, b.action);
    EXPECT_EQ(a.value, b.value);
  }
}

TEST(MpcSearch, CloneIsIndependent) {
  Fixture f;
  auto p = f.tiny("type: mpc, horizon: 6, block: 2", 0.37, 9);
  auto c = controller(*p);
  auto copy = c->clone();
  c->set_parameters(std::vector<double>{2, 1});
  const std::vector<double> x0{0.3, 6.3};
  Episode ep = p->make_episode(1);
  p->reset(ep, x0);
  const auto obs = p->observe(ep);
  copy->act(obs);
  auto* m = dynamic_cast<MpcController*>(copy.get());
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->options().horizon, 6);
  EXPECT_EQ(m->last_plan().size(), 3u);
  c->act(obs);
  EXPECT_EQ(c->last_plan().size(), 2u);
}

TEST(MpcSearch, SetParametersResizesAndClampsTheBlock) {
  Fixture f;
  auto p = f.tiny("type: mpc, horizon: 3, block: 1", 0.37, 9);
  auto c = controller(*p);
  c->set_parameters(std::vector<double>{7, 30});  // block > horizon: shortened to the horizon
  EXPECT_EQ(c->options().horizon, 7);
  EXPECT_EQ(c->options().block, 7);
  c->set_parameters(std::vector<double>{500, 2});  // clamped to the bounds
  EXPECT_EQ(c->options().horizon, 200);
  const std::vector<double> x0{0.3, 6.3};
  plan_at(*p, *c, x0);
  EXPECT_EQ(c->last_plan().size(), 5u);  // clipped to the 9-step episode, blocks of 2
  EXPECT_EQ(c->parameters().value(0), 200);
}

}  // namespace
}  // namespace mdp::mpc
