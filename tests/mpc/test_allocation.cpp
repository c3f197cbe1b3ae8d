// act() allocates nothing: a whole cabin episode under a counting operator new, also after
// set_parameters and in a clone.
#include <gtest/gtest.h>

#include "../common/counting_new.hpp"
#include "mpc_fixture.hpp"

namespace mdp::mpc {
namespace {

long allocations_over_episode(const Problem& p, Controller& c, int steps) {
  Episode ep = p.make_episode(1);
  p.reset(ep, p.train_scenarios()[0]);
  c.reset();
  const long before = mdp::test::allocation_count();
  for (int t = 0; t < steps; ++t) {
    const auto a = c.act(p.observe(ep));
    p.step(ep, a);
  }
  return mdp::test::allocation_count() - before;
}

TEST(MpcHotPath, ActAllocatesNothing) {
  testing::Fixture f;
  auto p = f.cabin({"controllers.m.horizon=6", "controllers.m.block=3", "controllers.m.step_reward_bound=0",
                    "controllers.m.terminal.hold=4", "controllers.m.reachable_bound=true"});
  auto c = p->make_named_controller("m");
  EXPECT_EQ(allocations_over_episode(*p, *c, 20), 0);
  c->set_parameters(std::vector<double>{8, 4});
  EXPECT_EQ(allocations_over_episode(*p, *c, 20), 0);
  auto copy = c->clone();
  EXPECT_EQ(allocations_over_episode(*p, *copy, 20), 0);
}

TEST(MpcHotPath, ActAtTheEpisodesEndAllocatesNothing) {
  testing::Fixture f;
  auto p = f.tiny("type: mpc, horizon: 5, block: 2, terminal: {hold: 3}", 0.37, 9);
  auto c = p->make_named_controller("mpc");
  EXPECT_EQ(allocations_over_episode(*p, *c, p->horizon()), 0);
}

TEST(MpcHotPath, ActWithSignalsAllocatesNothing) {
  // The EV cabin's drive-cycle speed: the root restarted at the observed step with the scenario's
  // draws (perfect forecast) or with the signals now held.
  Registry reg;
  register_all_plugins(reg);
  const auto p = Problem::load(testing::example("cabin/ev.yaml"), reg,
                               {parse_override("controllers={perfect: {type: mpc, horizon: 3, block: 3}, held: {type: "
                                               "mpc, horizon: 3, block: 3, forecast: hold}}")});
  for (const char* name : {"perfect", "held"}) {
    auto c = p->make_named_controller(name);
    EXPECT_EQ(allocations_over_episode(*p, *c, 20), 0) << name;
  }
}

}  // namespace
}  // namespace mdp::mpc
