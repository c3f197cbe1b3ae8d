// Issue 7, item 8: NaN or +-inf in a start state, an action, a model constant or a reward weight is
// caught where it appears, naming the variable. The YAML loader rejects non-finite constants;
// Problem::reset/step/observe catch non-finite states, infos, rewards, terms and sensor readings
// (the test-only plugins produce them on purpose at a chosen step).
#include <gtest/gtest.h>

#include <fmt/format.h>

#include "mdp/controller_spec.hpp"
#include "mdp/evaluate.hpp"
#include "mdp/plugins/all.hpp"
#include "mdp/problem.hpp"
#include "test_plugins.hpp"
#include "test_util.hpp"

using namespace mdp;
using mdp::test::drift_problem;
using mdp::test::edit;
using mdp::test::error_of;

namespace {

class NonFinite : public ::testing::Test {
 protected:
  void SetUp() override {
    register_all_plugins(reg);
    mdp::test::register_test_plugins(reg);
  }
  std::shared_ptr<const Problem> load(const std::string& text, std::vector<std::string> sets = {}) {
    std::vector<Override> ov;
    for (const auto& s : sets) ov.push_back(parse_override(s));
    return Problem::load_string(text, "p.yaml", reg, std::move(ov));
  }
  // Runs `steps` steps of action a = 0 from x = 0; returns the error message (empty if none).
  std::string run(const Problem& p, int steps = 10) {
    auto ep = p.make_episode();
    const double x0[2] = {0.0, 0.0};
    try {
      p.reset(ep, x0);
      for (int t = 0; t < steps; ++t) {
        p.observe(ep);
        p.step(ep, 1);
      }
    } catch (const NumericError& e) {
      return e.what();
    }
    return {};
  }
  Registry reg;
};

const char* const kValues[] = {"nan", "inf", "-inf"};

}  // namespace

TEST_F(NonFinite, ModelConstantsInYamlAreRejectedNamingTheKey) {
  const std::string mc = mdp::test::mountaincar_yaml();
  for (const char* v : {".nan", ".inf", "-.inf"}) {
    const std::string bad = edit(mc, "transition: {type: mountain-car}",
                                 std::string("transition: {type: mountain-car, gravity: ") + v + "}");
    const auto e = error_of([&] { load(bad); });
    EXPECT_NE(e.find("transition.gravity: non-finite number"), std::string::npos) << e;
    EXPECT_EQ(e.rfind("p.yaml:", 0), 0u) << e;
    // The same through --set.
    const auto s = error_of([&] { load(mc, {std::string("transition.force=") + v}); });
    EXPECT_EQ(s, std::string("--set transition.force=") + v + ": transition.force: non-finite number '" + v +
                     "' is not allowed");
  }
}

TEST_F(NonFinite, RewardWeightsInYamlAreRejectedNamingTheKey) {
  const std::string mc = mdp::test::mountaincar_yaml();
  const auto e = error_of([&] { load(edit(mc, "per_step: -1", "per_step: -.inf")); });
  EXPECT_NE(e.find("reward.per_step: non-finite number '-.inf' is not allowed"), std::string::npos) << e;
  const auto s = error_of([&] { load(mc, {"reward.per_step=.nan"}); });
  EXPECT_EQ(s, "--set reward.per_step=.nan: reward.per_step: non-finite number '.nan' is not allowed");
}

TEST_F(NonFinite, StateBoundsActionValuesAndStartRangesInYamlAreRejected) {
  const std::string mc = mdp::test::mountaincar_yaml();
  auto e = error_of([&] { load(edit(mc, "{name: position, min: -1.2", "{name: position, min: -.inf")); });
  EXPECT_NE(e.find("state.0.min: non-finite number"), std::string::npos) << e;
  e = error_of([&] { load(edit(mc, "values: [-1, 0, 1]", "values: [-1, .nan, 1]")); });
  EXPECT_NE(e.find("actions.0.values.1: non-finite number '.nan'"), std::string::npos) << e;
  e = error_of([&] { load(edit(mc, "position: [-0.6, -0.4]", "position: [-0.6, .inf]")); });
  EXPECT_NE(e.find("start.ranges.position.1: non-finite number"), std::string::npos) << e;
  e = error_of([&] { load(edit(mc, "fixed: {velocity: 0}", "fixed: {velocity: .nan}")); });
  EXPECT_NE(e.find("start.fixed.velocity: non-finite number"), std::string::npos) << e;
  e = error_of([&] { load(edit(mc, "initial_action: {throttle: 0}", "initial_action: {throttle: .nan}")); });
  EXPECT_NE(e.find("initial_action.throttle: non-finite number"), std::string::npos) << e;
}

TEST_F(NonFinite, StartStatesAreCheckedNamingTheVariable) {
  auto p = load(drift_problem());
  auto ep = p->make_episode();
  for (const char* v : kValues) {
    const double bad = mdp::test::bad_value(v);
    const double x0[2] = {bad, 0.0};
    EXPECT_EQ(error_of([&] { p->reset(ep, x0); }), fmt::format("start state: x is {} (not finite)", bad));
    const double k0[2] = {0.0, bad};
    EXPECT_THROW(p->reset(ep, k0), NumericError);
  }
  // Through the command line.
  const auto r = mdp::test::run_mdp("simulate '" + mdp::test::mountaincar_file().string() +
                                    "' --controller coast --start position=-0.5,velocity=inf");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("start state: velocity is inf (not finite)"), std::string::npos) << r.output;
}

TEST_F(NonFinite, ActionsOutsideTheSetAreRefused) {
  auto p = Problem::load(mdp::test::mountaincar_file(), reg);
  for (const char* v : kValues)
    EXPECT_NE(
        error_of([&] { make_controller(*p, std::string("constant:throttle=") + v); }).find("not in the action set"),
        std::string::npos)
        << v;
  auto ep = p->make_episode();
  const double x0[2] = {-0.5, 0.0};
  p->reset(ep, x0);
  EXPECT_THROW(p->step(ep, static_cast<std::size_t>(-1)), Error);
}

TEST_F(NonFinite, StateCaughtAtTheStepWhereItAppears) {
  for (const char* v : kValues) {
    auto p = load(drift_problem(fmt::format("{{type: test-drift, nan_at: 4, nan_value: {}}}", v)));
    EXPECT_EQ(run(*p), fmt::format("step 3: state 'x' became {} (action a=0) — non-finite values are never used",
                                   mdp::test::bad_value(v)));
  }
}

TEST_F(NonFinite, TransitionInfoCaught) {
  auto p = load(drift_problem("{type: test-drift, nan_at: 2, nan_what: info}"));
  EXPECT_EQ(run(*p), "step 1: info 'noise' became nan (action a=0) — non-finite values are never used");
}

TEST_F(NonFinite, RewardCaught) {
  for (const char* v : kValues) {
    auto p =
        load(drift_problem("{type: test-drift}", fmt::format("{{type: test-reward, nan_at: 5, nan_value: {}}}", v)));
    EXPECT_EQ(run(*p), fmt::format("step 4: reward 'reward' became {} (action a=0) — non-finite values are never used",
                                   mdp::test::bad_value(v)));
  }
}

TEST_F(NonFinite, RewardTermCaughtEvenWhenTheSumIsFinite) {
  auto p = load(drift_problem("{type: test-drift}", "{type: test-reward, nan_at: 3, nan_what: term}"));
  EXPECT_EQ(run(*p), "step 2: reward term 'distance' became nan (action a=0) — non-finite values are never used");
}

TEST_F(NonFinite, RewardInfoCaught) {
  auto p = load(drift_problem("{type: test-drift}", "{type: test-reward, nan_at: 1, nan_what: info, nan_value: inf}"));
  EXPECT_EQ(run(*p), "step 0: reward info 'abs_x' became inf (action a=0) — non-finite values are never used");
}

TEST_F(NonFinite, SensorReadingCaught) {
  auto p = load(drift_problem("{type: test-drift}", "{type: test-reward}",
                              "sensors:\n  probe: {type: test-sensor, nan_at: 6}\n"));
  EXPECT_EQ(run(*p), "step 6: sensor 'probe' read nan — non-finite values are never used");
}

TEST_F(NonFinite, EvaluationStopsWithTheMessageNotANumber) {
  auto p = load(drift_problem("{type: test-drift}", "{type: test-reward, nan_at: 7}"));
  ConstantController c(1);
  const auto e = error_of([&] { evaluate(*p, c, "c", p->test_scenarios(), 2); });
  EXPECT_NE(e.find("step 6: reward 'reward' became nan"), std::string::npos) << e;
}

TEST_F(NonFinite, OutOfBoundsPenaltyMustBeFinite) {
  auto e = error_of([&] {
    load(
        drift_problem("{type: test-drift}", "{type: test-reward}", "out_of_bounds: {variables: [x], penalty: .inf}\n"));
  });
  EXPECT_NE(e.find("out_of_bounds.penalty: non-finite number"), std::string::npos) << e;
}
