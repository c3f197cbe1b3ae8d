// The zoned controller: each zone's law decides as the single-zone law does with that zone's
// bindings, the shared flap follows its declared rule, one zone is the plain law bit for bit, and
// parameters are the union of the zones' (or one per tied name).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "../common/error_of.hpp"
#include "cabin_fixture.hpp"
#include "mdp/evaluate.hpp"

namespace mdp::test {
namespace {

std::string read_text(const std::string& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string two_zone_yaml() { return std::string(MDP_SOURCE_DIR) + "/examples/cabin/two-zone.yaml"; }

/// two-zone.yaml with its `controllers:` section replaced by `controllers`.
std::shared_ptr<const Problem> two_zone_with(Registry& r, const std::string& controllers) {
  auto text = read_text(two_zone_yaml());
  const auto from = text.find("\ncontrollers:\n"), to = text.find("\n# The learner");
  text = text.substr(0, from) + "\ncontrollers:\n" + controllers + text.substr(to);
  return Problem::load_string(text, "two-zone-test.yaml", r, {}, std::string(MDP_SOURCE_DIR) + "/examples/cabin");
}

struct TwoZoneDecision {
  double v_f, T_f_vent, v_r, T_r_vent, A_r;
};

class TwoZone : public ::testing::Test {
 protected:
  void SetUp() override {
    register_all_plugins(registry);
    problem = Problem::load(two_zone_yaml(), registry);
  }
  TwoZoneDecision decide(Controller& c, double t_f, double t_r, double t_m, double t_amb) const {
    auto ep = problem->make_episode();
    problem->reset(ep, std::vector<double>{t_f, t_r, t_m, t_amb});
    const auto a = c.act(problem->observe(ep));
    const auto& A = problem->actions();
    auto v = [&](const char* d) { return A.value(a, A.dim_index(d)); };
    return {v("v_f"), v("T_f_vent"), v("v_r"), v("T_r_vent"), v("A_r")};
  }
  Registry registry;
  std::shared_ptr<const Problem> problem;
};

/// The min-power flap of one zone (values {0, 1}; ties: less recirculation).
double zone_flap(double t_vent, double t_zone, double t_amb) {
  const double q0 = std::fabs((t_vent - t_zone) - (t_amb - t_zone)), q1 = std::fabs(t_vent - t_zone);
  return q1 < q0 ? 1.0 : 0.0;
}

TEST_F(TwoZone, TwelveZonedControllersDriveBothZones) {
  for (const char* law : {"bang-bang", "proportional", "commercial", "fuzzy"})
    for (const char* s : {"air", "avg", "et"}) {
      const std::string name = std::string(law) + "-" + s;
      EXPECT_EQ(problem->controller_type(name), "zoned") << name;
      // A cold front and a hot rear, then the mirror image: the zones decide differently, and each
      // zone's decision follows its own air (a law that drove one zone only would leave the other
      // zone's flow and vent at the initial action in both).
      auto c = problem->make_named_controller(name);
      const auto d = decide(*c, 5, 45, 25, 20), m = decide(*c, 45, 5, 25, 20);
      EXPECT_NE(d.T_f_vent, d.T_r_vent) << name;
      EXPECT_EQ(d.T_f_vent, m.T_r_vent) << name;
      EXPECT_EQ(d.T_r_vent, m.T_f_vent) << name;
      EXPECT_EQ(d.v_f, m.v_r) << name;
      EXPECT_EQ(d.v_r, m.v_f) << name;
    }
}

TEST_F(TwoZone, EachZoneFollowsItsOwnSensorAndTheFlapTakesTheSmallerChoice) {
  auto c = problem->make_named_controller("bang-bang-air");
  // Front cold, rear hot: front heats at full fan, rear cools at full fan.
  auto d = decide(*c, 10, 35, 25, 20);
  EXPECT_EQ(d.v_f, 50);
  EXPECT_EQ(d.T_f_vent, 60);
  EXPECT_EQ(d.v_r, 50);
  EXPECT_EQ(d.T_r_vent, 7);
  EXPECT_EQ(d.A_r, std::min(zone_flap(60, 10, 20), zone_flap(7, 35, 20)));
  // Both in the band (24 +- 1): low fan, the vent value nearest 24 (33.5 of 7, 33.5, 60).
  d = decide(*c, 24, 23.5, 24, 20);
  EXPECT_EQ(d.v_f, 1);
  EXPECT_EQ(d.v_r, 1);
  EXPECT_EQ(d.T_f_vent, 33.5);
  EXPECT_EQ(d.T_r_vent, 33.5);
  // Each zone alone would recirculate (vent nearer its air than the outside); the flap too.
  d = decide(*c, 10, 10, 10, 0);
  EXPECT_EQ(zone_flap(60, 10, 0), 1.0);
  EXPECT_EQ(d.A_r, 1.0);
  // Front wants fresh air (hot cabin, cool outside air helps the cooling), rear recirculation: fresh.
  d = decide(*c, 35, 10, 25, 5);
  EXPECT_EQ(zone_flap(7, 35, 5), 0.0);
  EXPECT_EQ(zone_flap(60, 10, 5), 1.0);
  EXPECT_EQ(d.A_r, 0.0);
}

TEST_F(TwoZone, ParametersAreTheUnionOrOnePerTiedName) {
  const auto params = problem->make_named_controller("bang-bang-et")->parameters();
  ASSERT_EQ(params.size(), 16u);  // 8 per zone
  EXPECT_TRUE(params.find("front.target"));
  EXPECT_TRUE(params.find("rear.hold_gain"));
  // Moving the front target to 30 makes a 27 degC front air too cold; the rear (target 24) still cools.
  auto c = problem->make_named_controller("bang-bang-air");
  auto v = c->parameters().values();
  v[*c->parameters().find("front.target")] = 28;
  c->set_parameters(v);
  const auto d = decide(*c, 26.5, 26.5, 25, 20);
  EXPECT_EQ(d.T_f_vent, 60);
  EXPECT_EQ(d.T_r_vent, 7);

  Registry r;
  register_all_plugins(r);
  const auto p = two_zone_with(r, R"(  tied:
    type: zoned
    zones:
      front: {type: bang-bang, sensor: air_front, actions: {flow: v_f, vent: T_f_vent}, state: {cabin: T_f}}
      rear: {type: bang-bang, sensor: air_rear, actions: {flow: v_r, vent: T_r_vent}, state: {cabin: T_r}}
    shared: {A_r: rear}
    tie: [target, band]
)");
  auto t = p->make_named_controller("tied");
  const auto tp = t->parameters();
  ASSERT_EQ(tp.size(), 14u);  // target and band once, 6 more per zone
  EXPECT_EQ(tp[0].name, "target");
  EXPECT_EQ(tp[1].name, "band");
  EXPECT_FALSE(tp.find("front.target"));
  auto tv = tp.values();
  tv[0] = 28;  // both zones' target
  t->set_parameters(tv);
  auto ep = p->make_episode();
  p->reset(ep, std::vector<double>{26.5, 26.5, 25, 20});
  const auto a = t->act(p->observe(ep));
  EXPECT_EQ(p->actions().value(a, p->actions().dim_index("T_f_vent")), 60);
  EXPECT_EQ(p->actions().value(a, p->actions().dim_index("T_r_vent")), 60);
}

TEST_F(TwoZone, FamiliesAndTraitsComeFromDeclarations) {
  EXPECT_EQ(problem->controller_family("fuzzy-et"), "fuzzy");  // its `family:` key
  EXPECT_EQ(problem->controller_family("bang-bang-air"), "bang-bang");
  Registry r;
  register_all_plugins(r);
  const auto paper = Problem::load(paper_yaml(), r);
  EXPECT_EQ(paper->controller_family("commercial-avg"), "commercial");  // a law naming a sensor: its type
  EXPECT_EQ(paper->controller_family("mpc"), "mpc");                    // else its name
  EXPECT_TRUE(paper->controller_traits("mpc").model_predictive);        // declared by the mpc plugin
  EXPECT_FALSE(paper->controller_traits("fuzzy-et").model_predictive);
}

TEST(Zoned, OneZoneIsTheLawItself) {
  Registry r;
  register_all_plugins(r);
  auto text = read_text(paper_yaml());
  text.replace(text.find("\ncontrollers:\n"), 14,
               "\ncontrollers:\n  one-zone:\n    type: zoned\n    zones: {cabin: {type: commercial, sensor: et}}\n");
  const auto p = Problem::load_string(text, "paper-test.yaml", r, {}, std::string(MDP_SOURCE_DIR) + "/examples/cabin");
  const auto plain = evaluate(*p, *p->make_named_controller("commercial-et"), "plain", p->test_scenarios(), 2);
  const auto zoned = evaluate(*p, *p->make_named_controller("one-zone"), "zoned", p->test_scenarios(), 2);
  ASSERT_EQ(plain.scenarios.size(), zoned.scenarios.size());
  for (std::size_t i = 0; i < plain.scenarios.size(); ++i)
    EXPECT_EQ(plain.scenarios[i].values, zoned.scenarios[i].values) << "scenario " << i;
}

TEST(Zoned, ErrorsNameTheKey) {
  Registry r;
  register_all_plugins(r);
  const std::string front =
      "front: {type: bang-bang, sensor: air_front, actions: {flow: v_f, vent: T_f_vent}, "
      "state: {cabin: T_f}}";
  const std::string rear =
      "rear: {type: bang-bang, sensor: air_rear, actions: {flow: v_r, vent: T_r_vent}, "
      "state: {cabin: T_r}}";
  auto error = [&](const std::string& body) {
    return error_of([&] { two_zone_with(r, "  z:\n    type: zoned\n" + body); });
  };
  auto e = error("    zones: {" + front + ", " + rear + "}\n");
  EXPECT_NE(e.find("controllers.z.shared.A_r"), std::string::npos) << e;
  EXPECT_NE(e.find("zones front, rear all drive 'A_r'"), std::string::npos) << e;
  e = error("    zones: {" + front + ", " + rear + "}\n    shared: {A_r: back}\n");
  EXPECT_NE(e.find("controllers.z.shared.A_r"), std::string::npos) << e;
  e = error("    zones: {" + front + ", " + rear + "}\n    shared: {A_r: min, v_f: max}\n");
  EXPECT_NE(e.find("'v_f' is not an action dimension two or more zones drive"), std::string::npos) << e;
  e = error("    zones: {" + front + ", " + rear + "}\n    shared: {A_r: min}\n    tie: [fan_scale]\n");
  EXPECT_NE(e.find("zone 'front' has no parameter 'fan_scale'"), std::string::npos) << e;
  e = error("    zones: {" + front +
            ", c: {type: constant, action: {v_f: 1, T_f_vent: 33.5, v_r: 1, T_r_vent: 33.5, A_r: 1}}}\n");
  EXPECT_NE(e.find("controllers.z.zones.c"), std::string::npos) << e;
  EXPECT_NE(e.find("declares no bindings"), std::string::npos) << e;
  e = error("    zones: {front: {type: bang-bang, sensor: air_front}}\n");  // the single-zone default v_i
  EXPECT_NE(e.find("'v_i' is not an action dimension"), std::string::npos) << e;
}

}  // namespace
}  // namespace mdp::test
