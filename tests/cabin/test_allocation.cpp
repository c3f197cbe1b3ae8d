// The hot path allocates nothing: Transition::step and Problem::step under a counting allocator.
#include <gtest/gtest.h>

#include "../common/counting_new.hpp"
#include "cabin_fixture.hpp"
#include "ev_expression_fixture.hpp"

using namespace cabin_test;

TEST(HotPath, SteppingAllocatesNothing) {
  for (const char* f : {"cabin/paper.yaml", "cabin/two-zone.yaml"}) {
    for (const char* integ : {"exact", "rk4"}) {
      auto P = load(example(f), {std::string("transition.integrator=") + integ});
      auto ep = P->make_episode(3);
      P->reset(ep, P->test_scenarios()[0]);
      std::vector<double> x = P->test_scenarios()[0], xn(x.size()), info(P->info_names().size());
      mdp::Rng rng(5);
      const long before = mdp::test::allocation_count();
      for (int t = 0; t < 1000; ++t) {
        const auto a = static_cast<std::size_t>(rng.below(P->actions().size()));
        P->transition().step(x, P->actions().values(a), xn, info, rng);
        const auto o = P->step(ep, a);
        if (o.truncated) P->reset(ep, P->test_scenarios()[1]);
        P->observe(ep);
      }
      EXPECT_EQ(mdp::test::allocation_count() - before, 0) << f << " " << integ;
    }
  }
}

TEST(HotPath, EvCabinSteppingAllocatesNothing) {
  for (const char* integ : {"exact", "rk4"}) {
    auto P = load(example("cabin/ev.yaml"), {std::string("transition.integrator=") + integ});
    auto ep = P->make_episode(3);
    P->reset(ep, P->test_scenarios()[0]);
    mdp::Rng rng(5);
    const long before = mdp::test::allocation_count();
    for (int t = 0; t < 1000; ++t) {
      const auto o = P->step(ep, static_cast<std::size_t>(rng.below(P->actions().size())));
      if (o.truncated) P->reset(ep, P->test_scenarios()[1]);
      P->observe(ep);
    }
    EXPECT_EQ(mdp::test::allocation_count() - before, 0) << integ;
  }
}

// The glass-ambient conductance as a muparser expression of v_car: compiled once, evaluated per step.
TEST(HotPath, EvGlassExpressionSteppingAllocatesNothing) {
  const auto b = ev_expression_test::build(ev_expression_test::with_expression("1.163*(4+10*sqrt(v_car))", 90));
  auto& P = *b->problem;
  auto ep = P.make_episode(3);
  P.reset(ep, P.test_scenarios()[0]);
  mdp::Rng rng(5);
  const long before = mdp::test::allocation_count();
  for (int t = 0; t < 1000; ++t) {
    const auto o = P.step(ep, static_cast<std::size_t>(rng.below(P.actions().size())));
    if (o.truncated) P.reset(ep, P.test_scenarios()[1]);
    P.observe(ep);
  }
  EXPECT_EQ(mdp::test::allocation_count() - before, 0);
}
