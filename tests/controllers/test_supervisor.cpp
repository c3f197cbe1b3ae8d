// The supervisor: its rules override the wrapped controller's named dimensions from the step the
// sensor passes the on-threshold until it passes the off-threshold, on the paper cabin and on
// Mountain Car; its thresholds are parameters a tuner moves.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "../common/error_of.hpp"
#include "cabin_fixture.hpp"
#include "mdp/evaluate.hpp"
#include "mdp/optim/tune.hpp"

namespace mdp::test {
namespace {

std::string read_text(const std::string& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// paper.yaml with `controllers` added to its named controllers.
std::shared_ptr<const Problem> paper_with(Registry& r, const std::string& controllers) {
  auto text = read_text(paper_yaml());
  text.replace(text.find("\ncontrollers:\n"), 14, "\ncontrollers:\n" + controllers);
  return Problem::load_string(text, "paper-test.yaml", r, {}, std::string(MDP_SOURCE_DIR) + "/examples/cabin");
}

class Supervised : public CabinTest {};

TEST_F(Supervised, FreshAirWhileTheCabinIsHotUntilItHasCooled) {
  Registry r;
  register_all_plugins(r);
  problem = paper_with(r, R"(  fresh-when-hot:
    type: supervisor
    controller: {type: bang-bang, sensor: air}
    rules:
      hot: {sensor: air, above: 30, off: 28, set: {A_r: 0}, range: [0, 50]}
)");
  auto c = problem->make_named_controller("fresh-when-hot");
  auto plain = problem->make_named_controller("bang-bang-air");
  // Hotter outside (40 degC): bang-bang's min-power flap recirculates; the rule takes fresh air.
  const double amb = 40;
  auto expect = [&](double t_c, double flap, const char* why) {
    const auto s = decide(*c, t_c, t_c, amb), p = decide(*plain, t_c, t_c, amb);
    EXPECT_EQ(p.A_r, 1.0) << t_c;
    EXPECT_EQ(s.A_r, flap) << why;
    EXPECT_EQ(s.v_i, p.v_i) << why;  // the dimensions no rule names are the law's
    EXPECT_EQ(s.T_i, p.T_i) << why;
  };
  expect(29, 1.0, "below the on-threshold: off");
  expect(35, 0.0, "above 30: on");
  expect(29, 0.0, "between 28 and 30 after being on: still on (hysteresis)");
  expect(28, 0.0, "at the off-threshold: still on");
  expect(27, 1.0, "passed 28: off");
  expect(29, 1.0, "between the thresholds after being off: off");
  expect(31, 0.0, "on again");
  c->reset();
  expect(29, 1.0, "a new episode starts with every rule off");

  const auto params = c->parameters();
  EXPECT_EQ(params.size(), plain->parameters().size() + 2);
  EXPECT_TRUE(params.find("hot.above"));
  EXPECT_TRUE(params.find("hot.off"));
  // A tuner may propose an off-threshold on the wrong side: it is brought to the on-threshold.
  auto v = params.values();
  v[*params.find("hot.off")] = 45;
  c->set_parameters(v);
  EXPECT_EQ(c->parameters().value(*params.find("hot.off")), 30);
}

TEST_F(Supervised, TuningMovesAThresholdFromItsDefaultAndImprovesTheObjective) {
  Registry r;
  register_all_plugins(r);
  // A harmful rule: full fan at the hottest vent while the cabin is below 40 degC (nearly always).
  problem = paper_with(r, R"(  overheat:
    type: supervisor
    controller: {type: bang-bang, sensor: air}
    rules:
      heat: {sensor: air, below: 40, off: 42, set: {v_i: 100, T_i: 60}, range: [0, 50]}
)");
  const auto c = problem->make_named_controller("overheat");
  optim::TuneOptions o;
  o.max_evals = 40;
  o.train_scenarios = 10;
  o.threads = 2;
  for (const auto& n : c->parameters().names())
    if (n.rfind("heat.", 0) != 0) o.fixed.push_back(n);  // only the thresholds move
  const auto t = optim::tune_controller(*problem, *c, "overheat", o);
  const auto below = *t.best.find("heat.below");
  EXPECT_LT(t.best.value(below), 40 - 5) << "tuned heat.below " << t.best.value(below);
  EXPECT_GT(t.train_after, t.train_before);
  for (const auto& n : o.fixed) EXPECT_EQ(t.best.value(*t.best.find(n)), t.defaults.value(*t.defaults.find(n))) << n;
  // On the test scenarios, which the tuner never saw, too.
  auto tuned = c->clone();
  tuned->set_parameters(t.best.values());
  const auto before = evaluate(*problem, *c, "default", problem->test_scenarios(), 2);
  const auto after = evaluate(*problem, *tuned, "tuned", problem->test_scenarios(), 2);
  EXPECT_GT(after.at("mean_reward").mean, before.at("mean_reward").mean);
}

TEST(SupervisedMountainCar, ThrottleRulesOverACoastingCarPumpItOutOfTheValley) {
  // Mountain Car with a velocity sensor: coasting never leaves the valley; full throttle in the
  // direction of motion (two rules over the coast's throttle 0) is the classic energy-pumping
  // policy, which reaches the goal from every start in [-0.6, -0.4] in well under 200 steps.
  auto text = read_text(std::string(MDP_SOURCE_DIR) + "/examples/mountaincar/mountaincar.yaml");
  text.replace(text.find("\nsensors:\n"), 10, "\nsensors:\n  velocity: {type: state, variable: velocity}\n");
  text.replace(text.find("\ncontrollers:\n"), 14, R"(
controllers:
  pump-rules:
    type: supervisor
    controller: {type: constant, action: {throttle: 0}}
    rules:
      forward: {sensor: velocity, above: 0, set: {throttle: 1}, range: [-0.07, 0.07]}
      back: {sensor: velocity, below: 0, set: {throttle: -1}, range: [-0.07, 0.07]}
)");
  Registry r;
  register_all_plugins(r);
  const auto p = Problem::load_string(text, "mountaincar-test.yaml", r);
  const auto coast = evaluate(*p, *p->make_named_controller("coast"), "coast", p->test_scenarios(), 2);
  const auto pump = evaluate(*p, *p->make_named_controller("pump-rules"), "pump-rules", p->test_scenarios(), 2);
  const auto steps = pump.index("steps");
  for (std::size_t i = 0; i < pump.scenarios.size(); ++i) {
    EXPECT_LT(pump.scenarios[i].values[steps], 200) << "scenario " << i;
    EXPECT_EQ(coast.scenarios[i].values[steps], p->horizon()) << "scenario " << i;
  }
}

TEST(Supervisor, ErrorsNameTheKey) {
  Registry r;
  register_all_plugins(r);
  auto error = [&](const std::string& rule) {
    return error_of([&] {
      paper_with(r,
                 "  s:\n    type: supervisor\n    controller: {type: bang-bang, sensor: air}\n    rules:\n      x: " +
                     rule + "\n");
    });
  };
  auto e = error("{sensor: air, below: 2, above: 3, set: {A_r: 0}, range: [0, 50]}");
  EXPECT_NE(e.find("controllers.s.rules.x"), std::string::npos) << e;
  EXPECT_NE(e.find("exactly one of"), std::string::npos) << e;
  e = error("{sensor: air, below: 20, off: 10, set: {A_r: 0}, range: [0, 50]}");
  EXPECT_NE(e.find("controllers.s.rules.x.off"), std::string::npos) << e;
  e = error("{sensor: air, below: 20, set: {A_r: 0.3}, range: [0, 50]}");
  EXPECT_NE(e.find("controllers.s.rules.x.set.A_r"), std::string::npos) << e;
  EXPECT_NE(e.find("0.3 is not a value of 'A_r'"), std::string::npos) << e;
  e = error("{sensor: fog, below: 20, set: {A_r: 0}, range: [0, 50]}");
  EXPECT_NE(e.find("controllers.s.rules.x.sensor"), std::string::npos) << e;
  e = error("{sensor: air, below: 60, set: {A_r: 0}, range: [0, 50]}");
  EXPECT_NE(e.find("controllers.s.rules.x.below"), std::string::npos) << e;
  e = error("{sensor: air, below: 20, set: {A_r: 0}}");
  EXPECT_NE(e.find("controllers.s.rules.x.range"), std::string::npos) << e;
}

}  // namespace
}  // namespace mdp::test
