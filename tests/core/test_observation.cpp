// The declared observation (the `observation:` section, mdp/observation.hpp) on the paper cabin:
// components in their order with their bounds, each equal to what it names along a trajectory,
// strict errors, and no trace of it in a file without the section.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "mdp/observation.hpp"
#include "mdp/plugins/all.hpp"
#include "mdp/problem.hpp"
#include "test_util.hpp"

using namespace mdp;
using mdp::test::error_of;

namespace {

const auto paper_file = mdp::test::source_dir() / "examples/cabin/paper.yaml";

const std::string section = R"(
observation:
  state: [T_c, T_amb]
  sensors:
    et: {min: -10, max: 70}
  features:
    dT: {expr: "T_c - T_m", min: -40, max: 40}
  last_action: true
  time_left: true
)";

class ObservationSection : public ::testing::Test {
 protected:
  void SetUp() override { register_all_plugins(registry); }
  std::shared_ptr<const Problem> load(const std::string& extra) {
    return Problem::load_string(read_file(paper_file) + extra, "paper.yaml", registry, {}, paper_file.parent_path());
  }
  Registry registry;
};

TEST_F(ObservationSection, WithoutTheSectionTheObservationIsTheStateAndNothingIsRecorded) {
  const auto p = Problem::load(paper_file, registry);
  EXPECT_FALSE(p->observation().declared);
  EXPECT_EQ(p->resolved_yaml().find("observation"), std::string::npos);
}

TEST_F(ObservationSection, ComponentsInOrderWithTheirBounds) {
  const auto p = load(section);
  const auto& o = p->observation();
  ASSERT_TRUE(o.declared);
  const std::vector<std::string> want = {"T_c", "T_amb", "et", "dT", "last_v_i", "last_T_i", "last_A_r", "time_left"};
  EXPECT_EQ(o.names(), want);
  const auto& s = p->state_space();
  EXPECT_EQ(o.components[0].min, s[s.index("T_c")].min);
  EXPECT_EQ(o.components[1].max, s[s.index("T_amb")].max);
  EXPECT_EQ(o.components[2].min, -10);
  EXPECT_EQ(o.components[3].max, 40);
  const auto& vi = p->actions().dim(p->actions().dim_index("v_i")).values;
  EXPECT_EQ(o.components[4].min, *std::min_element(vi.begin(), vi.end()));
  EXPECT_EQ(o.components[4].max, *std::max_element(vi.begin(), vi.end()));
  EXPECT_EQ(o.components[7].max, p->horizon() * p->dt());
}

TEST_F(ObservationSection, EachComponentEqualsWhatItNamesAlongATrajectory) {
  const auto p = load(section);
  ObservationMap map(p->observation());
  auto ep = p->make_episode(1);
  p->reset(ep, p->test_scenarios()[3]);
  const auto et = *p->find_sensor("et");
  const auto tc = p->state_space().index("T_c"), tm = p->state_space().index("T_m");
  std::vector<double> out(map.size());
  for (int t = 0; t < 40; ++t) {
    const Observation obs = p->observe(ep);
    map.compute(obs, out);
    EXPECT_EQ(out[0], ep.x[tc]);
    EXPECT_EQ(out[2], ep.sensors[et]);  // the sensor's own reading
    EXPECT_DOUBLE_EQ(out[3], ep.x[tc] - ep.x[tm]);
    for (std::size_t d = 0; d < 3; ++d) EXPECT_EQ(out[4 + d], ep.action[d]);
    EXPECT_EQ(out[7], (p->horizon() - t) * p->dt());
    p->step(ep, static_cast<std::size_t>(t * 7) % p->actions().size());
  }
}

TEST_F(ObservationSection, BadSectionsArePositionedErrors) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"observation:\n  state: [T_q]\n", "unknown state variable 'T_q'"},
      {"observation:\n  sensors: {ett: {min: 0, max: 1}}\n", "unknown sensor 'ett'"},
      {"observation:\n  sensors: {et: {min: 1, max: 1}}\n", "must exceed min"},
      {"observation:\n  sensors: {et: {min: 0}}\n", "max"},
      {"observation:\n  features: {d: {expr: \"T_c - T_x\", min: 0, max: 1}}\n", "unknown name 'T_x'"},
      {"observation:\n  features: {d: {expr: \"T_c = 1\", min: 0, max: 1}}\n", "assignments are not allowed"},
      {"observation:\n  features: {et: {expr: \"T_c\", min: 0, max: 1}}\n", "would shadow"},
      {"observation:\n  state: [T_c, T_c]\n", "appears twice"},
      {"observation:\n  state: []\n", "the observation is empty"},
      {"observation:\n  colour: red\n", "colour"},
  };
  for (const auto& [text, words] : cases) {
    const auto e = error_of([&] { load("\n" + text); });
    EXPECT_NE(e.find("paper.yaml:"), std::string::npos) << text << " -> " << e;
    EXPECT_NE(e.find("observation"), std::string::npos) << text << " -> " << e;
    EXPECT_NE(e.find(words), std::string::npos) << text << " -> " << e;
  }
}

TEST_F(ObservationSection, ANonFiniteFeatureIsAnErrorNamingIt) {
  const auto p = load("\nobservation:\n  features: {bad: {expr: \"1 / (T_c - T_c)\", min: 0, max: 1}}\n");
  ObservationMap map(p->observation());
  auto ep = p->make_episode(1);
  p->reset(ep, p->test_scenarios()[0]);
  std::vector<double> out(map.size());
  const auto e = error_of([&] { map.compute(p->observe(ep), out); });
  EXPECT_NE(e.find("observation feature 'bad'"), std::string::npos) << e;
}

}  // namespace

namespace {

// The EV cabin (issue 26) has an exogenous signal, v_car: by default it follows the state; a
// declared observation may list it and compute with it.
TEST_F(ObservationSection, SignalsAreComponentsAndInFeatures) {
  const auto ev_file = mdp::test::source_dir() / "examples/cabin/ev.yaml";
  const auto p = Problem::load_string(read_file(ev_file) + R"(
observation:
  state: [T_c]
  features: {fast: {expr: "v_car > 10", min: 0, max: 1}}
)",
                                      "ev.yaml", registry, {}, ev_file.parent_path());
  const std::vector<std::string> want = {"T_c", "v_car", "fast"};
  EXPECT_EQ(p->observation().names(), want);
  EXPECT_EQ(p->observation().components[1].min, p->signals().min(0));
  EXPECT_EQ(p->observation().components[1].max, p->signals().max(0));
  ObservationMap map(p->observation());
  auto ep = p->make_episode(1);
  p->reset(ep, p->test_scenarios()[2]);
  std::vector<double> out(map.size());
  int fast = 0;
  for (int t = 0; t < p->horizon(); ++t) {  // 30 min of a drive cycle: above 10 m/s at times
    map.compute(p->observe(ep), out);
    EXPECT_EQ(out[1], ep.signals[0]);
    EXPECT_EQ(out[2], ep.signals[0] > 10 ? 1.0 : 0.0);
    fast += out[2] > 0.5;
    p->step(ep, 0);
  }
  EXPECT_GT(fast, 0);
  const auto e = error_of([&] {
    Problem::load_string(read_file(ev_file) + "\nobservation:\n  signals: [v_bus]\n", "ev.yaml", registry, {},
                         ev_file.parent_path());
  });
  EXPECT_NE(e.find("unknown signal 'v_bus'"), std::string::npos) << e;
}

}  // namespace
