// The EV cabin's baselines (examples/cabin/ev.yaml, issue 27): the four laws x three sensors, each
// under the defog supervisor. Step by step the rule does what it declares (on below 2 K of fog
// margin: heater, fresh air, dehumidification; off only above 4 K), and every supervised law fogs
// less than the same law alone.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "cabin_fixture.hpp"
#include "mdp/evaluate.hpp"

namespace {

using cabin_test::example;

const std::vector<std::string> laws = {"bang-bang", "proportional", "commercial", "fuzzy"};
const std::vector<std::string> sensors = {"air", "avg", "et"};

// The twelve laws without the supervisor (the controllers section replaced).
std::string unsupervised_controllers() {
  std::string c = "controllers={";
  for (const auto& l : laws)
    for (const auto& s : sensors)
      c += l + "-" + s + ": {type: " + l + ", sensor: " + s + (l == "fuzzy" ? ", rules: fuzzy.fll" : "") + "}, ";
  return c.substr(0, c.size() - 2) + "}";
}

TEST(EvBaselines, TwelveSupervisedLawsInTheirFamilies) {
  const auto p = cabin_test::load(example("cabin/ev.yaml"));
  for (const auto& l : laws)
    for (const auto& s : sensors) {
      const auto name = l + "-" + s;
      EXPECT_EQ(p->controller_type(name), "supervisor") << name;
      EXPECT_EQ(p->controller_family(name), l) << name;
      // The thresholds are tunable, after the law's own parameters.
      const auto c = p->make_named_controller(name);
      const auto params = c->parameters();
      EXPECT_TRUE(params.find("defog.below").has_value()) << name;
      EXPECT_EQ(params.value(*params.find("defog.below")), 2.0);
      EXPECT_EQ(params.value(*params.find("defog.off")), 4.0);
    }
}

TEST(EvBaselines, TheDefogRuleHoldsFromBelowTwoUntilAboveFourKelvin) {
  const auto p = cabin_test::load(example("cabin/ev.yaml"));
  const auto& A = p->actions();
  const std::size_t u_def = *A.find_dim("u_def"), dehum = *A.find_dim("dehum"), A_r = *A.find_dim("A_r");
  const std::size_t margin = *p->find_sensor("fog_margin");
  int on_steps = 0, off_steps = 0;
  for (const auto* name : {"bang-bang-et", "fuzzy-avg"}) {
    auto c = p->make_named_controller(name);
    mdp::Episode ep = p->make_episode(1);
    for (std::size_t i = 0; i < 30; ++i) {
      p->reset(ep, p->test_scenarios()[i]);
      c->reset();
      bool on = false;
      for (int t = 0; t < p->horizon() && !ep.terminated; ++t) {
        const auto& obs = p->observe(ep);
        const double m = obs.sensors[margin];
        on = m < 2.0 || (on && m <= 4.0);  // the rule as declared: on below 2, off once above 4
        const auto a = c->act(obs);
        const auto v = A.values(a);
        if (on) {
          ASSERT_EQ(v[u_def], 1.0) << name << " scenario " << i << " step " << t << " margin " << m;
          ASSERT_EQ(v[dehum], 1.0);
          ASSERT_EQ(v[A_r], 0.0);
          ++on_steps;
        } else {
          ASSERT_EQ(v[u_def], 0.0) << name << " scenario " << i << " step " << t << " margin " << m;
          ASSERT_EQ(v[dehum], 0.0);
          ++off_steps;
        }
        p->step(ep, a);
      }
    }
  }
  EXPECT_GT(on_steps, 100);  // both states happen on these scenarios
  EXPECT_GT(off_steps, 1000);
}

TEST(EvBaselines, EverySupervisedLawFogsLessThanTheLawAlone) {
  const auto sup = cabin_test::load(example("cabin/ev.yaml"));
  const auto raw = cabin_test::load(example("cabin/ev.yaml"), {unsupervised_controllers()});
  const std::vector<std::vector<double>> scenarios(sup->test_scenarios().begin(), sup->test_scenarios().begin() + 40);
  for (const auto& l : laws)
    for (const auto& s : sensors) {
      const auto name = l + "-" + s;
      const double with =
          mdp::evaluate(*sup, *sup->make_named_controller(name), name, scenarios, 2).at("fog_time").mean;
      const double without =
          mdp::evaluate(*raw, *raw->make_named_controller(name), name, scenarios, 2).at("fog_time").mean;
      EXPECT_LT(with, without) << name;
      EXPECT_GT(without, 0.1) << name;  // the laws alone do fog on these scenarios
    }
}

}  // namespace
