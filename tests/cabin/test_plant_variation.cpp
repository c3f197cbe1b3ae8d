// Perturbed plants (plant_variation.hpp) on the paper's cabin: a zero width is the nominal model
// bit for bit, the factors stay within ±level and scale with it, and the perturbation reaches the
// physics (the steady state moves to the closed form of the perturbed conductance and gains).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <regex>

#include "../common/error_of.hpp"
#include "cabin_fixture.hpp"
#include "mdp/controller_spec.hpp"
#include "mdp/evaluate.hpp"
#include "mdp/plant_variation.hpp"

using namespace mdp;
using cabin_test::example;
using mdp::test::error_of;

namespace {

std::string paper() { return example("cabin/paper.yaml"); }

/// A variant of the paper's file from text (its relative files found beside paper.yaml).
cabin_test::Loaded load_variant(const std::string& text, const std::string& name) {
  cabin_test::Loaded l;
  register_all_plugins(*l.registry);
  l.problem = Problem::load_string(text, name, *l.registry, {}, example("cabin"));
  return l;
}

/// The value plant `q`'s transition read for key k (its own plant_variation record).
double value_of(const Problem& q, std::size_t k) { return q.plant_variation()[k].nominal; }

TEST(PlantVariation, PaperDeclaresTheCabinKeysWithTheirNominalValues) {
  auto l = cabin_test::load(paper());
  const auto& v = l->plant_variation();
  ASSERT_EQ(v.size(), 6u);
  EXPECT_EQ(v[0].key, "nodes.0.capacity_factor");
  EXPECT_EQ(v[0].nominal, 8);
  EXPECT_EQ(v[1].nominal, 70650);
  EXPECT_EQ(v[2].nominal, 22.966507176);
  EXPECT_EQ(v[3].nominal, 81);
  EXPECT_EQ(v[4].nominal, 150);
  EXPECT_EQ(v[5].nominal, 120);
  EXPECT_EQ(v[4].family, PlantVariation::Family::normal);
  // --set on a varied key: the nominal value is the overridden one.
  auto s = cabin_test::load(paper(), {"transition.heat_sources.0.power=200"});
  EXPECT_EQ(s->plant_variation()[4].nominal, 200);
}

TEST(PlantVariation, TheResolvedFileReadsBackWithItsPathKeyedSections) {
  // plant_variation and solver.tune are maps keyed by paths (`nodes.1.capacity`): the resolved
  // file keeps each as one key, so it loads again and resolves to itself.
  auto l = cabin_test::load(paper());
  const auto resolved = l->resolved_yaml();
  EXPECT_NE(resolved.find("nodes.1.capacity: uniform"), std::string::npos) << resolved;
  auto again = load_variant(resolved, "resolved.yaml");
  ASSERT_EQ(again->plant_variation().size(), l->plant_variation().size());
  for (std::size_t k = 0; k < l->plant_variation().size(); ++k)
    EXPECT_EQ(again->plant_variation()[k].key, l->plant_variation()[k].key);
  EXPECT_EQ(again->solver_search_space().size(), l->solver_search_space().size());
  EXPECT_EQ(again->resolved_yaml(), resolved);
}

TEST(PlantVariation, ZeroWidthIsTheNominalModelBitForBit) {
  auto l = cabin_test::load(paper());
  const auto plants = perturbed_test_plants(*l, 0.0);
  ASSERT_EQ(plants.size(), l->test_scenarios().size());
  for (std::size_t k = 0; k < l->plant_variation().size(); ++k) EXPECT_EQ(value_of(*plants[7], k), value_of(*l, k));
  for (const auto* name : {"bang-bang-et", "fuzzy-avg"}) {
    auto c = make_controller(*l, name);
    const auto nominal = evaluate(*l, *c.controller, name, l->test_scenarios(), 2);
    const auto perturbed = evaluate_on_plants(plants, *c.controller, name, l->test_scenarios(), 2);
    for (std::size_t i = 0; i < nominal.scenarios.size(); ++i)
      ASSERT_EQ(nominal.scenarios[i].values, perturbed.scenarios[i].values) << name << ", scenario " << i;
  }
}

TEST(PlantVariation, FactorsStayWithinTheLevelScaleWithItAndDifferPerScenario) {
  auto l = cabin_test::load(paper());
  const auto p10 = perturbed_test_plants(*l, 0.1), p20 = perturbed_test_plants(*l, 0.2);
  const auto again = perturbed_test_plants(*l, 0.2);
  const std::size_t keys = l->plant_variation().size();
  for (std::size_t k = 0; k < keys; ++k) {
    const double nominal = value_of(*l, k);
    double lo = 1, hi = 1, sum = 0, sum2 = 0;
    for (std::size_t i = 0; i < p20.size(); ++i) {
      const double f10 = value_of(*p10[i], k) / nominal - 1, f20 = value_of(*p20[i], k) / nominal - 1;
      ASSERT_LE(std::abs(f20), 0.2 + 1e-12);
      EXPECT_NEAR(f20, 2 * f10, 1e-12) << "common random numbers: the same plant, twice as far";
      EXPECT_EQ(value_of(*again[i], k), value_of(*p20[i], k)) << "drawn from the scenario's seed";
      lo = std::min(lo, f20 / 0.2);
      hi = std::max(hi, f20 / 0.2);
      sum += f20 / 0.2;
      sum2 += f20 * f20 / 0.04;
    }
    const double n = static_cast<double>(p20.size()), mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
    if (l->plant_variation()[k].family == PlantVariation::Family::uniform) {
      EXPECT_LT(lo, -0.9);  // 200 uniform draws on [-1, 1] reach both ends
      EXPECT_GT(hi, 0.9);
      EXPECT_NEAR(sd, 1 / std::sqrt(3.0), 0.08);
    } else {
      EXPECT_NEAR(sd, 0.44, 0.06);  // z/2, z standard normal truncated to |z| <= 2: sd 0.88/2
    }
    EXPECT_NEAR(mean, 0, 0.12);
  }
  EXPECT_NE(value_of(*p20[0], 1), value_of(*p20[1], 1));
}

/// With the mass at the cabin's temperature at equilibrium, the cabin balance is
/// G (T_amb − T_c) + Q_sol + Q_occ + ρ c_p v (T_i − T_c) = 0 for vent flow v at supply temperature T_i.
double steady_cabin(double g, double gains, double t_amb, double flow_w_per_k, double t_i) {
  return (g * t_amb + gains + flow_w_per_k * t_i) / (g + flow_w_per_k);
}

TEST(PlantVariation, ThePerturbationReachesThePhysics) {
  auto l = cabin_test::load(paper());
  const auto plants = perturbed_test_plants(*l, 0.3);
  const double flow = 34 * 1.2 * 1005 / 1000;  // 34 l/s of air, W/K
  const std::vector<double> a{34, 20.25, 1};
  for (std::size_t i : {0u, 1u, 2u}) {
    const auto& q = *plants[i];
    std::vector<double> x{10, 10, 5}, next(3), info(q.info_names().size());
    Rng rng(1);
    for (int s = 0; s < 60000; ++s) {  // ~40 slowest time constants
      q.transition().step(x, a, next, info, rng);
      x = next;
    }
    const double expected = steady_cabin(value_of(q, 2), value_of(q, 4) + value_of(q, 5), 5, flow, 20.25);
    EXPECT_NEAR(x[0], expected, 1e-6) << "plant " << i;
    EXPECT_NEAR(x[1], expected, 1e-6);
    const double nominal = steady_cabin(value_of(*l, 2), value_of(*l, 4) + value_of(*l, 5), 5, flow, 20.25);
    EXPECT_GT(std::abs(x[0] - nominal), 1e-3) << "the plant differs from the model";
  }
}

TEST(PlantVariation, BadDeclarationsAndLevelsAreClearErrors) {
  const auto text = cabin_test::read_text(paper());
  auto with = [&](const std::string& section) {
    return std::regex_replace(text, std::regex("plant_variation:\\n(  .*\\n)+"), section);
  };
  auto e = error_of([&] { load_variant(with("plant_variation:\n  nodes.1.capacty: uniform\n"), "bad.yaml"); });
  EXPECT_NE(e.find("bad.yaml:"), std::string::npos) << e;
  EXPECT_NE(e.find("plant_variation.nodes.1.capacty: the transition has no numeric setting"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'nodes.1.capacity'"), std::string::npos) << e;
  e = error_of([&] { load_variant(with("plant_variation:\n  nodes.1.capacity: gaussian\n"), "bad.yaml"); });
  EXPECT_NE(e.find("bad.yaml:"), std::string::npos) << e;
  EXPECT_NE(e.find("uniform"), std::string::npos) << e;
  e = error_of([&] { load_variant(with("plant_variation:\n  nodes.1:\n    capacity: uniform\n"), "b.yaml"); });
  EXPECT_NE(e.find("b.yaml:"), std::string::npos) << e;
  e = error_of([&] { load_variant(with("plant_variation:\n  nodes.1.state: uniform\n"), "b.yaml"); });
  EXPECT_NE(e.find("no numeric setting"), std::string::npos) << e;
  auto l = cabin_test::load(paper());
  e = error_of([&] { perturbed_test_plants(*l, 0.99); });
  EXPECT_NE(e.find("between 0 and 0.95"), std::string::npos) << e;
  e = error_of([&] { perturbed_test_plants(*l, -0.1); });
  EXPECT_NE(e.find("between 0 and 0.95"), std::string::npos) << e;
  auto none = load_variant(with(""), "none.yaml");
  e = error_of([&] { perturbed_test_plants(*none, 0.1); });
  EXPECT_NE(e.find("none.yaml: a plant mismatch needs a `plant_variation:` section"), std::string::npos) << e;
}

}  // namespace
