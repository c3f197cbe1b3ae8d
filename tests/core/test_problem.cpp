// Problem loading and step semantics, on Mountain Car (Sutton & Barto 2nd ed., Example 10.1) and
// on the test-only drift problem.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "mdp/controller_spec.hpp"
#include "mdp/evaluate.hpp"
#include "mdp/plugins/all.hpp"
#include "mdp/problem.hpp"
#include "test_plugins.hpp"
#include "test_util.hpp"

using namespace mdp;
using mdp::test::error_of;

namespace {

struct McState {
  double x, v;
};

// Example 10.1 written out from the book, independently of the plugin.
McState mc_step(McState s, int a) {
  double v = s.v + 0.001 * a - 0.0025 * std::cos(3 * s.x);
  v = std::min(0.07, std::max(-0.07, v));
  double x = std::min(0.5, std::max(-1.2, s.x + v));
  if (x == -1.2) v = 0;
  return {x, v};
}

class MountainCar : public ::testing::Test {
 protected:
  void SetUp() override { register_all_plugins(registry); }
  std::shared_ptr<const Problem> load(std::vector<std::string> sets = {}) {
    std::vector<Override> ov;
    for (const auto& s : sets) ov.push_back(parse_override(s));
    return Problem::load(mdp::test::mountaincar_file(), registry, std::move(ov));
  }
  // Index of throttle value a in {-1, 0, 1}.
  static std::size_t act(const Problem& p, double a) {
    const double v[1] = {a};
    return *p.actions().find(v);
  }
  Registry registry;
};

}  // namespace

TEST_F(MountainCar, LoadsTheExample) {
  auto p = load();
  EXPECT_EQ(p->name(), "mountain-car");
  ASSERT_EQ(p->state_space().size(), 2u);
  EXPECT_EQ(p->state_space()[0].name, "position");
  EXPECT_EQ(p->state_space()[0].min, -1.2);
  EXPECT_EQ(p->state_space()[1].max, 0.07);
  EXPECT_EQ(p->actions().size(), 3u);
  EXPECT_EQ(p->horizon(), 5000);
  EXPECT_EQ(p->discount(), 1.0);
  EXPECT_EQ(p->dt(), 1.0);
  EXPECT_EQ(p->term_names(), (std::vector<std::string>{"step"}));
  EXPECT_EQ(p->initial_action()[0], 0.0);
  EXPECT_EQ(p->controller_names(), (std::vector<std::string>{"coast", "full-throttle", "pump"}));
}

TEST_F(MountainCar, ScenarioSetsAreSeededFixedAndDistinct) {
  auto p = load(), q = load();
  ASSERT_EQ(p->test_scenarios().size(), 50u);
  ASSERT_EQ(p->train_scenarios().size(), 50u);
  EXPECT_EQ(p->test_scenarios(), q->test_scenarios());  // same file, same start states
  EXPECT_NE(p->test_scenarios(), p->train_scenarios());
  for (const auto& x : p->test_scenarios()) {
    EXPECT_GE(x[0], -0.6);
    EXPECT_LT(x[0], -0.4);
    EXPECT_EQ(x[1], 0.0);
  }
  auto r = load({"scenarios.test.seed=12", "scenarios.test.count=7"});
  ASSERT_EQ(r->test_scenarios().size(), 7u);
  EXPECT_NE(r->test_scenarios()[0], p->test_scenarios()[0]);
  EXPECT_EQ(r->solver_seed(), 3003u);
  EXPECT_NE(error_of([&] { load({"scenarios.train.seed=11"}); }).find("must use different seeds"), std::string::npos);
}

TEST_F(MountainCar, StepFollowsExample10_1) {
  auto p = load();
  auto ep = p->make_episode();
  Rng rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    McState s{rng.uniform(-1.2, 0.45), rng.uniform(-0.07, 0.07)};
    const double x0[2] = {s.x, s.v};
    p->reset(ep, x0);
    for (int t = 0; t < 200 && !ep.terminated; ++t) {
      const int a = static_cast<int>(rng.below(3)) - 1;
      const auto out = p->step(ep, act(*p, a));
      const McState e = mc_step(s, a);
      ASSERT_DOUBLE_EQ(ep.x[0], e.x) << "trial " << trial << " step " << t;
      ASSERT_DOUBLE_EQ(ep.x[1], e.v) << "trial " << trial << " step " << t;
      EXPECT_EQ(ep.prev[0], s.x);  // the state at the start of the step
      EXPECT_EQ(ep.action[0], a);
      EXPECT_EQ(out.reward, -1.0);
      EXPECT_EQ(ep.terms[0], -1.0);
      EXPECT_EQ(out.terminated, e.x >= 0.5);
      s = e;
    }
  }
}

TEST_F(MountainCar, LeftWallStopsTheCar) {
  auto p = load();
  auto ep = p->make_episode();
  const double x0[2] = {-1.19, -0.05};
  p->reset(ep, x0);
  p->step(ep, act(*p, -1));
  EXPECT_EQ(ep.x[0], -1.2);
  EXPECT_EQ(ep.x[1], 0.0);
}

TEST_F(MountainCar, TerminatedAtTheGoalNotTruncated) {
  auto p = load({"horizon=1"});  // the goal step is also the horizon step: termination wins
  auto ep = p->make_episode();
  const double x0[2] = {0.45, 0.07};
  p->reset(ep, x0);
  EXPECT_FALSE(ep.terminated);
  const auto out = p->step(ep, act(*p, 1));
  EXPECT_TRUE(out.terminated);
  EXPECT_FALSE(out.truncated);
  EXPECT_EQ(ep.x[0], 0.5);
  EXPECT_NE(error_of([&] { p->step(ep, act(*p, 0)); }).find("the episode has terminated"), std::string::npos);
  // A start state at the goal is terminal from the start.
  const double at_goal[2] = {0.5, 0.0};
  p->reset(ep, at_goal);
  EXPECT_TRUE(ep.terminated);
}

TEST_F(MountainCar, TruncatedAtTheHorizonNotTerminated) {
  auto p = load({"horizon=10"});
  auto ep = p->make_episode();
  const double x0[2] = {-0.5, 0.0};
  p->reset(ep, x0);
  for (int t = 1; t <= 10; ++t) {
    const auto out = p->step(ep, act(*p, 0));
    EXPECT_FALSE(out.terminated);
    EXPECT_EQ(out.truncated, t == 10) << t;
    EXPECT_EQ(ep.t, t);
  }
  auto coast = p->make_named_controller("coast");
  auto ep2 = p->make_episode();
  const auto f = run_episode(*p, *coast, ep2, x0);
  EXPECT_EQ(f.values[2], 10.0);   // steps
  EXPECT_EQ(f.values[1], -10.0);  // return
  EXPECT_EQ(f.values[0], -1.0);   // mean reward per step
}

TEST_F(MountainCar, EnergyPumpingReachesTheGoalInTheHandComputedNumberOfSteps) {
  // a = sign(v) (push along the velocity) from the bottom: count steps with the book's equations.
  struct Pump final : Controller {
    std::size_t act(const Observation& o) override { return o.state[1] < 0 ? 0 : 2; }
    std::unique_ptr<Controller> clone() const override { return std::make_unique<Pump>(*this); }
  } pump;
  auto p = load();
  McState s{-0.5, 0.0};
  int expected = 0;
  while (s.x < 0.5 && expected < 5000) {
    s = mc_step(s, s.v < 0 ? -1 : 1);
    ++expected;
  }
  ASSERT_LT(expected, 5000);
  auto ep = p->make_episode();
  const double x0[2] = {-0.5, 0.0};
  const auto f = run_episode(*p, pump, ep, x0);
  EXPECT_EQ(f.values[2], expected);
  EXPECT_EQ(f.values[1], -expected);
  EXPECT_EQ(f.values[3], -1.0);  // r_step per step
  EXPECT_EQ(f.values[4], 0.5);   // final_position metric
  EXPECT_TRUE(ep.terminated);
}

TEST_F(MountainCar, ResetChecksTheStartState) {
  auto p = load();
  auto ep = p->make_episode();
  const double nan_x[2] = {std::nan(""), 0.0};
  const double inf_v[2] = {-0.5, INFINITY};
  const double out_x[2] = {0.6, 0.0};
  const double out_v[2] = {-0.5, -0.08};
  EXPECT_EQ(error_of([&] { p->reset(ep, nan_x); }), "start state: position is nan (not finite)");
  EXPECT_EQ(error_of([&] { p->reset(ep, inf_v); }), "start state: velocity is inf (not finite)");
  EXPECT_EQ(error_of([&] { p->reset(ep, out_x); }), "start state: position = 0.6 is outside [-1.2, 0.5]");
  EXPECT_EQ(error_of([&] { p->reset(ep, out_v); }), "start state: velocity = -0.08 is outside [-0.07, 0.07]");
  EXPECT_THROW(p->reset(ep, nan_x), NumericError);
  const double one[1] = {0.0};
  EXPECT_EQ(error_of([&] { p->reset(ep, one); }), "start state has 1 values, the state space has 2");
}

TEST_F(MountainCar, StepRejectsActionsOutsideTheSet) {
  auto p = load();
  auto ep = p->make_episode();
  const double x0[2] = {-0.5, 0.0};
  p->reset(ep, x0);
  EXPECT_EQ(error_of([&] { p->step(ep, 3); }), "action index 3 is outside the action set (size 3)");
}

TEST_F(MountainCar, StepReusesTheEpisodeBuffers) {
  auto p = load();
  auto ep = p->make_episode();
  const double x0[2] = {-0.5, 0.0};
  p->reset(ep, x0);
  const double* a = ep.x.data();
  const double* b = ep.prev.data();
  for (int t = 0; t < 100; ++t) {
    p->step(ep, act(*p, 1));
    EXPECT_TRUE((ep.x.data() == a && ep.prev.data() == b) || (ep.x.data() == b && ep.prev.data() == a));
  }
}

TEST_F(MountainCar, ObserveGivesSensorsAndTheInitialActionFirst) {
  auto p = load();
  auto ep = p->make_episode();
  const double x0[2] = {-0.45, 0.01};
  p->reset(ep, x0);
  auto o = p->observe(ep);
  EXPECT_EQ(o.step, 0);
  EXPECT_EQ(o.last_action[0], 0.0);  // initial_action
  ASSERT_EQ(o.sensors.size(), 1u);
  EXPECT_EQ(o.sensors[0], -0.45);
  p->step(ep, act(*p, -1));
  o = p->observe(ep);
  EXPECT_EQ(o.step, 1);
  EXPECT_EQ(o.last_action[0], -1.0);
  EXPECT_EQ(o.sensors[0], ep.x[0]);
}

TEST_F(MountainCar, ResolvedConfigurationReloadsAsTheSameProblem) {
  auto p = load({"horizon=77", "scenarios.test.count=9"});
  const std::string text = p->resolved_yaml();
  EXPECT_NE(text.find("horizon: 77"), std::string::npos) << text;
  EXPECT_NE(text.find("per_step: -1"), std::string::npos) << text;       // explicit value
  EXPECT_NE(text.find("force: 0.001"), std::string::npos) << text;       // plugin default
  EXPECT_NE(text.find("solver_seed: 3003"), std::string::npos) << text;  // core default
  auto q = Problem::load_string(text, "resolved.yaml", registry);
  EXPECT_EQ(q->horizon(), 77);
  EXPECT_EQ(q->test_scenarios(), p->test_scenarios());
  EXPECT_EQ(q->space_hash(), p->space_hash());
  EXPECT_EQ(q->resolved_yaml(), text);  // a fixed point
}

TEST_F(MountainCar, ConstantControllerSpecs) {
  auto p = load();
  EXPECT_NE(error_of([&] { make_controller(*p, "constant:throttle=0.5"); }).find("not in the action set"),
            std::string::npos);
  EXPECT_NE(error_of([&] { make_controller(*p, "constant:brake=1"); }).find("'brake' is not an action dimension"),
            std::string::npos);
  EXPECT_NE(error_of([&] { make_controller(*p, "constant:throttle=x"); }).find("'x' is not a number"),
            std::string::npos);
  EXPECT_NE(error_of([&] { make_controller(*p, "nope"); }).find("unknown controller 'nope'"), std::string::npos);
  auto c = make_controller(*p, "constant:throttle=1");
  auto ep = p->make_episode();
  const double x0[2] = {-0.5, 0.0};
  p->reset(ep, x0);
  EXPECT_EQ(c.controller->act(p->observe(ep)), act(*p, 1));
}

// ---- out-of-bounds absorption (test-only drift problem) -----------------------------------------

TEST(OutOfBounds, LeavingTheLegalRegionAbsorbsWithThePenalty) {
  Registry reg;
  register_all_plugins(reg);
  mdp::test::register_test_plugins(reg);
  auto p = Problem::load_string(mdp::test::drift_problem("{type: test-drift, gain: 10}", "{type: test-reward}",
                                                         "out_of_bounds: {variables: [x], penalty: -7}\n"),
                                "drift.yaml", reg);
  EXPECT_EQ(p->term_names(), (std::vector<std::string>{"distance", "out_of_bounds"}));
  auto ep = p->make_episode();
  const double x0[2] = {0.5, 0};
  p->reset(ep, x0);
  auto out = p->step(ep, 2);  // a = +0.1, gain 10: x = 1.5
  EXPECT_TRUE(out.absorbed);
  EXPECT_EQ(out.reward, -7.0);
  EXPECT_EQ(ep.terms[0], 0.0);
  EXPECT_EQ(ep.terms[1], -7.0);
  EXPECT_FALSE(out.terminated);
  const double frozen = ep.x[0];
  for (int t = 0; t < 5; ++t) {
    out = p->step(ep, 0);
    EXPECT_TRUE(out.absorbed);
    EXPECT_EQ(out.reward, -7.0);
    EXPECT_EQ(ep.x[0], frozen);
  }
  // Inside the region the out_of_bounds term is zero.
  p->reset(ep, x0);
  out = p->step(ep, 1);
  EXPECT_FALSE(out.absorbed);
  EXPECT_EQ(ep.terms[1], 0.0);
  EXPECT_EQ(out.reward, -0.5);
  // penalty: worst uses the reward's worst step value (-10 for test-reward).
  auto w = Problem::load_string(
      mdp::test::drift_problem("{type: test-drift}", "{type: test-reward}", "out_of_bounds: {variables: [x]}\n"),
      "drift.yaml", reg);
  EXPECT_EQ(w->out_of_bounds_penalty(), -10.0);
}
