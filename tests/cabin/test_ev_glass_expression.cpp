// The EV cabin's glass-ambient conductance declared as an expression of the signals (issue 26):
// the film law written as an expression steps the same trajectories, bad text fails at its
// FILE:LINE and a value outside [0, max] fails the step (no allocation: test_allocation.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "ev_expression_fixture.hpp"
#include "mdp/cabin/ev.hpp"
#include "mdp/error.hpp"

using namespace cabin_test;
using namespace ev_expression_test;

namespace {

std::string load_error(const std::string& text) {
  try {
    build(text);
  } catch (const mdp::Error& e) {
    return e.what();
  }
  return "";
}

TEST(EvGlassExpression, FilmLawAsAnExpressionStepsTheSameTrajectories) {
  const auto fixed = load(example("cabin/ev.yaml"));
  // 40 m/s, the signal's declared max: the same bound as the film law's, so the same phi1 degree.
  const double max = 1.163 * (4 + 10 * std::sqrt(40.0));
  const auto expr = build(with_expression("1.163*(4+10*sqrt(v_car))", max));
  const auto& a = dynamic_cast<const mdp::cabin::EvCabinTransition&>(fixed->transition()).model();
  const auto& b = dynamic_cast<const mdp::cabin::EvCabinTransition&>(expr->problem->transition()).model();
  EXPECT_EQ(a.series_degree(), b.series_degree());
  EXPECT_EQ(a.substeps(), b.substeps());
  for (std::size_t s = 0; s < 3; ++s) {
    auto ea = fixed->make_episode(1), eb = expr->problem->make_episode(1);
    fixed->reset(ea, fixed->test_scenarios()[s]);
    expr->problem->reset(eb, expr->problem->test_scenarios()[s]);
    mdp::Rng rng(s + 3);
    for (int t = 0; t < 360; ++t) {
      const auto act = static_cast<std::size_t>(rng.below(fixed->actions().size()));
      const auto oa = fixed->step(ea, act);
      const auto ob = expr->problem->step(eb, act);
      ASSERT_GT(ea.signals.size(), 0u);
      for (std::size_t i = 0; i < ea.x.size(); ++i)
        ASSERT_NEAR(ea.x[i], eb.x[i], 1e-12 * (1 + std::abs(ea.x[i]))) << s << " " << t << " " << i;
      ASSERT_NEAR(oa.reward, ob.reward, 1e-12 * (1 + std::abs(oa.reward)));
      if (oa.truncated) break;
    }
  }
}

TEST(EvGlassExpression, ABadExpressionFailsAtItsLine) {
  // ev.yaml's `glass_area:` line, where the block is inserted, gives the expected line.
  const std::string text = with_expression("1.163*(4+10*sqrt(v_cr))", 60);
  const auto line = std::count(text.begin(), text.begin() + static_cast<long>(text.find("expr:")), '\n') + 1;
  const auto unknown = load_error(text);
  EXPECT_NE(unknown.find("ev-expr.yaml:" + std::to_string(line) + ":"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("v_cr"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("v_car"), std::string::npos) << unknown;  // the signals it could name
  const auto syntax = load_error(with_expression("1.163*(4+", 60));
  EXPECT_NE(syntax.find("ev-expr.yaml:" + std::to_string(line) + ":"), std::string::npos) << syntax;
  EXPECT_NE(load_error(with_expression("v_car = 3", 60)).find("assignment"), std::string::npos);
  // The film law's keys beside the expression: one or the other.
  std::string both = with_expression("4", 60);
  both.insert(both.find("  glass_area:"), "  glass_film_a: 4\n");
  EXPECT_NE(load_error(both).find("alternatives"), std::string::npos) << load_error(both);
}

TEST(EvGlassExpression, AValueOutsideZeroToMaxFailsTheStep) {
  for (const char* e : {"10 - v_car", "1.163*(4+10*sqrt(v_car))", "sqrt(v_car - 1e9)"}) {
    const auto b = build(with_expression(e, 30));  // 10 - v: negative above 10 m/s; film law: above 30 W/K
    auto ep = b->problem->make_episode(1);
    bool threw = false;
    for (std::size_t s = 0; s < 20 && !threw; ++s) {
      b->problem->reset(ep, b->problem->test_scenarios()[s]);
      try {
        for (int t = 0; t < 360; ++t) b->problem->step(ep, 0);
      } catch (const mdp::Error& err) {
        threw = true;
        EXPECT_NE(std::string(err.what()).find("ev-expr.yaml:"), std::string::npos) << err.what();
        EXPECT_NE(std::string(err.what()).find("outside [0, 30]"), std::string::npos) << err.what();
      }
    }
    EXPECT_TRUE(threw) << e;
  }
}

}  // namespace
