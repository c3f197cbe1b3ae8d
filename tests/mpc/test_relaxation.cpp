// method: relaxation plans a valid sequence, exactly evaluated, never above the exact optimum.
#include <gtest/gtest.h>

#include "mpc_fixture.hpp"

namespace mdp::mpc {
namespace {

using testing::controller;
using testing::Fixture;

TEST(MpcRelaxation, NeverBeatsTheExactSearchAndStaysInTheActionSet) {
  Fixture f;
  const std::vector<std::string> base{"controllers.m.horizon=20", "controllers.m.block=10"};
  auto exact = f.cabin(base);
  auto relaxed_sets = base;
  relaxed_sets.push_back("controllers.m.method=relaxation");
  relaxed_sets.push_back("controllers.m.relaxation.max_evaluations=60");
  auto relaxed = f.cabin(relaxed_sets);
  auto e = controller(*exact, "m"), r = controller(*relaxed, "m");
  for (std::size_t i = 0; i < 3; ++i) {
    Episode ep = exact->make_episode(1);
    exact->reset(ep, exact->train_scenarios()[i]);
    const auto obs = exact->observe(ep);
    const auto ae = e->act(obs), ar = r->act(obs);
    EXPECT_LT(ar, exact->actions().size());
    EXPECT_LE(r->last_value(), e->last_value() + 1e-9);
    EXPECT_EQ(r->last_plan().size(), 2u);
    (void)ae;
  }
}

// On the integrator (continuous u accepted) the relaxation finds the optimum of a simple case.
TEST(MpcRelaxation, FindsAnEasyOptimum) {
  Fixture f;
  auto p = f.tiny("type: mpc, horizon: 3, block: 3, method: relaxation, relaxation: {max_evaluations: 100}", 1.0, 7);
  auto c = controller(*p);
  Episode ep = p->make_episode(1);
  p->reset(ep, std::vector<double>{2, 9});
  EXPECT_EQ(c->act(p->observe(ep)), 2u);  // +1, toward the target
}

}  // namespace
}  // namespace mdp::mpc
