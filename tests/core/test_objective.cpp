// The problem's objective (issue 24): a figure and a direction, read strictly from `objective:`,
// the mean reward maximised by default, `report.rank_by` honoured for files from before; and
// Mountain Car's energy-pumping law, whose gain moves that objective.
#include <gtest/gtest.h>

#include <cmath>

#include "mdp/controller_spec.hpp"
#include "mdp/evaluate.hpp"
#include "mdp/plugins/all.hpp"
#include "mdp/problem.hpp"
#include "test_util.hpp"

using namespace mdp;
using mdp::test::edit;
using mdp::test::error_of;

namespace {

class ObjectiveTest : public ::testing::Test {
 protected:
  void SetUp() override { register_all_plugins(registry); }
  std::shared_ptr<const Problem> load(const std::string& text) {
    return Problem::load_string(text, "mc.yaml", registry);
  }
  std::string mc = mdp::test::mountaincar_yaml();
  Registry registry;
};

const std::string kDeclared = "objective: {figure: return, direction: max}\n";

}  // namespace

TEST_F(ObjectiveTest, MountainCarDeclaresItsReturnMaximised) {
  const auto p = load(mc);
  EXPECT_EQ(p->objective().figure, "return");
  EXPECT_TRUE(p->objective().maximise);
  EXPECT_EQ(p->report().rank_by, "return");
  EXPECT_TRUE(p->objective().better(-100, -200));
}

TEST_F(ObjectiveTest, DefaultIsTheMeanRewardMaximised) {
  const auto p = load(edit(mc, kDeclared, ""));
  EXPECT_EQ(p->objective().figure, "mean_reward");
  EXPECT_TRUE(p->objective().maximise);
  EXPECT_TRUE(p->objective().normalisable());
  EXPECT_EQ(p->report().rank_by, "mean_reward");
}

TEST_F(ObjectiveTest, AFileFromBeforeRanksByReportRankBy) {
  const auto p = load(edit(mc, kDeclared + "\n# What `mdp compare` reports.\nreport:\n",
                           "\n# What `mdp compare` reports.\nreport:\n  rank_by: steps\n"));
  EXPECT_EQ(p->objective().figure, "steps");
  EXPECT_TRUE(p->objective().maximise);
}

TEST_F(ObjectiveTest, MinimisedFigureScoresNegated) {
  const auto p = load(edit(mc, kDeclared, "objective: {figure: steps, direction: min}\n"));
  const auto& o = p->objective();
  EXPECT_FALSE(o.maximise);
  EXPECT_FALSE(o.normalisable());
  EXPECT_EQ(o.direction(), "min");
  EXPECT_EQ(o.score(120), -120);
  EXPECT_TRUE(o.better(100, 120));
  EXPECT_FALSE(o.better(120, 100));
}

TEST_F(ObjectiveTest, BadObjectivesFailWithTheirPosition) {
  const auto unknown = error_of([&] { load(edit(mc, kDeclared, "objective: {figure: retrun}\n")); });
  EXPECT_NE(unknown.find("mc.yaml:"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("objective.figure"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("return"), std::string::npos) << unknown;  // (did you mean)
  const auto direction = error_of([&] { load(edit(mc, kDeclared, "objective: {figure: return, direction: up}\n")); });
  EXPECT_NE(direction.find("objective.direction"), std::string::npos) << direction;
  const auto stray = error_of([&] { load(edit(mc, kDeclared, "objective: {figure: return, sense: max}\n")); });
  EXPECT_NE(stray.find("sense"), std::string::npos) << stray;
  const auto conflict = error_of([&] {
    load(edit(mc, "\n# What `mdp compare` reports.\nreport:\n",
              "\n# What `mdp compare` reports.\nreport:\n  rank_by: steps\n"));
  });
  EXPECT_NE(conflict.find("report.rank_by"), std::string::npos) << conflict;
  EXPECT_NE(conflict.find("objective.figure"), std::string::npos) << conflict;
}

// The law by hand: throttle +1 when v + gain (x + pi/6) >= 0; gain 0 is pure pumping, which from
// the valley floor reaches the goal in the steps the book's equations give.
TEST_F(ObjectiveTest, EnergyPumpingFollowsItsLawAndItsGainMovesTheReturn) {
  const auto p = load(mc);
  auto pump = p->make_named_controller("pump");
  const auto params = pump->parameters();
  ASSERT_EQ(params.size(), 1u);
  EXPECT_EQ(params[0].name, "gain");
  EXPECT_DOUBLE_EQ(params[0].value, 0.01);
  const auto returns = [&](double gain) {
    const double g[1] = {gain};
    pump->set_parameters(g);
    double total = 0;
    for (const auto& x0 : p->test_scenarios()) {
      auto ep = p->make_episode();
      total += run_episode(*p, *pump, ep, x0).values[1];
    }
    return total / static_cast<double>(p->test_scenarios().size());
  };
  // Independent count of pure pumping (gain 0) from every test start, with the book's equations.
  double expected = 0;
  for (const auto& x0 : p->test_scenarios()) {
    double x = x0[0], v = x0[1];
    int steps = 0;
    while (x < 0.5 && steps < 5000) {
      const double a = v + 0.0 * (x + std::acos(-1.0) / 6) >= 0 ? 1 : -1;
      v = std::min(0.07, std::max(-0.07, v + 0.001 * a - 0.0025 * std::cos(3 * x)));
      x = std::min(0.5, std::max(-1.2, x + v));
      if (x == -1.2) v = 0;
      ++steps;
    }
    expected -= steps;
  }
  expected /= static_cast<double>(p->test_scenarios().size());
  EXPECT_DOUBLE_EQ(returns(0.0), expected);
  // The default gain switches late and loses whole swings; the mean reward cannot tell (-1 a step).
  EXPECT_LT(returns(0.01), returns(0.0) - 50);
}
