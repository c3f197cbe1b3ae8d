// Plants drawn from a calibration (`plant_variation: {from_fit: fit.json}`, plant_variation.hpp) on
// the paper's cabin: the sampled plants' mean and covariance, in each key's scale, are fit.json's
// within the sampling error of their count; level 0 is the nominal plant bit for bit and level 2
// the level-1 plants moved twice as far; draws past a declared bound are clipped to it; and every
// way a fit cannot give plants is a clear error.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <regex>

#include <fmt/format.h>

#include "../common/error_of.hpp"
#include "../common/temp_dir.hpp"
#include "cabin_fixture.hpp"
#include "mdp/plant_variation.hpp"
#include "mdp/rng.hpp"

using namespace mdp;
using cabin_test::example;
using mdp::test::error_of;

namespace {

/// A fit of three of the paper's constants, at the paper's values: the capacity factor and the
/// shell conductance on a log scale, the solar gain on a linear one, correlated.
struct FitCase {
  std::vector<std::string> keys{"transition.nodes.0.capacity_factor", "transition.conductances.0.conductance",
                                "transition.heat_sources.0.power"};
  std::vector<double> estimate{8, 22.966507176, 150};
  std::vector<bool> log{true, true, false};
  std::vector<double> sd{0.05, 0.02, 5};
  double rho[3][3] = {{1, 0.6, -0.3}, {0.6, 1, 0.4}, {-0.3, 0.4, 1}};
  std::vector<std::array<double, 2>> bounds{{{2, 40}}, {{5, 150}}, {{0, 600}}};
  std::vector<std::string> determined{"true", "true", "true"};
  double cov(std::size_t a, std::size_t b) const { return rho[a][b] * sd[a] * sd[b]; }

  std::string json() const {
    std::string params, cov_rows;
    for (std::size_t a = 0; a < keys.size(); ++a) {
      params += fmt::format(
          "{}    {{\"key\": \"{}\", \"estimate\": {}, \"ci95\": null, \"determined\": {}, \"scale\": \"{}\", "
          "\"sd\": {}, \"bounds\": [{}, {}], \"at_bound\": false}}",
          a ? ",\n" : "", keys[a], estimate[a], determined[a], log[a] ? "log" : "linear", sd[a], bounds[a][0],
          bounds[a][1]);
      std::string row;
      for (std::size_t b = 0; b < keys.size(); ++b) row += fmt::format("{}{}", b ? ", " : "", cov(a, b));
      cov_rows += fmt::format("{}    [{}]", a ? ",\n" : "", row);
    }
    return fmt::format("{{\n  \"parameters\": [\n{}\n  ],\n  \"covariance\": [\n{}\n  ],\n  \"cost\": 1\n}}\n", params,
                       cov_rows);
  }
};

class FittedPlants : public ::testing::Test {
 protected:
  /// paper.yaml with its plant_variation drawn from `fit` (written to fit.json).
  cabin_test::Loaded load(const FitCase& fit, const std::string& section = "") {
    std::ofstream(dir_ / "fit.json") << fit.json();
    const auto text = std::regex_replace(
        cabin_test::read_text(example("cabin/paper.yaml")), std::regex("plant_variation:\\n(  .*\\n)+"),
        section.empty() ? fmt::format("plant_variation: {{from_fit: {}}}\n", (dir_ / "fit.json").string()) : section);
    cabin_test::Loaded l;
    register_all_plugins(*l.registry);
    l.problem = Problem::load_string(text, "fitted.yaml", *l.registry, {}, example("cabin"));
    return l;
  }
  mdp::test::TempDir dir_{"fitted-plants"};
};

/// The values plant `draws` gets at `level`, in each key's scale.
std::vector<double> scaled_values(const std::vector<PlantVariation>& keys, const std::vector<double>& draws,
                                  double level) {
  std::vector<double> out;
  const auto overrides = plant_overrides(keys, draws, level);
  for (std::size_t k = 0; k < keys.size(); ++k) {
    const double v = overrides[k].value.as<double>();
    out.push_back(keys[k].log_scale ? std::log(v) : v);
  }
  return out;
}

TEST_F(FittedPlants, SampledPlantsHaveTheFitsMeanAndCovariance) {
  const FitCase fit;
  auto l = load(fit);
  const auto& keys = l->plant_variation();
  ASSERT_EQ(keys.size(), 3u);
  EXPECT_TRUE(drawn_from_fit(keys));
  EXPECT_EQ(keys[0].key, "nodes.0.capacity_factor");
  for (std::size_t k = 0; k < 3; ++k) EXPECT_NEAR(keys[k].sd(), fit.sd[k], 1e-12 * fit.sd[k]);
  const std::size_t n = 20000;
  std::vector<double> sum(3, 0.0);
  std::vector<std::vector<double>> cross(3, std::vector<double>(3, 0.0));
  std::vector<double> centre;
  for (std::size_t k = 0; k < 3; ++k) centre.push_back(fit.log[k] ? std::log(fit.estimate[k]) : fit.estimate[k]);
  for (std::size_t i = 0; i < n; ++i) {
    const auto x = scaled_values(keys, plant_draws(keys, derive_seed(7, i)), 1.0);
    for (std::size_t a = 0; a < 3; ++a) {
      sum[a] += x[a] - centre[a];
      for (std::size_t b = 0; b < 3; ++b) cross[a][b] += (x[a] - centre[a]) * (x[b] - centre[b]);
    }
  }
  const double N = static_cast<double>(n);
  // Tolerances: 5 standard errors of each estimate from n independent draws (the sample mean's
  // sd/sqrt(n); a sample covariance's sqrt((s_aa s_bb + s_ab^2) / n)).
  for (std::size_t a = 0; a < 3; ++a) {
    EXPECT_NEAR(sum[a] / N, 0.0, 5 * fit.sd[a] / std::sqrt(N)) << fit.keys[a];
    for (std::size_t b = 0; b < 3; ++b) {
      const double c = cross[a][b] / N - (sum[a] / N) * (sum[b] / N);
      const double se = std::sqrt((fit.cov(a, a) * fit.cov(b, b) + fit.cov(a, b) * fit.cov(a, b)) / N);
      EXPECT_NEAR(c, fit.cov(a, b), 5 * se) << fit.keys[a] << " x " << fit.keys[b];
    }
  }
}

TEST_F(FittedPlants, LevelsScaleTheSamePlantsAndTheTransitionReadsThem) {
  auto l = load(FitCase{});
  const auto& keys = l->plant_variation();
  const auto at0 = perturbed_plants(*l, 0.0, 3, 11), at1 = perturbed_plants(*l, 1.0, 3, 11);
  for (std::size_t i = 0; i < 3; ++i) {
    const auto draws = plant_draws(keys, derive_seed(11, i));
    const auto x1 = scaled_values(keys, draws, 1.0), x2 = scaled_values(keys, draws, 2.0);
    for (std::size_t k = 0; k < keys.size(); ++k) {
      EXPECT_EQ(at0[i]->plant_variation()[k].nominal, keys[k].nominal) << "level 0: the nominal double itself";
      const double s0 = keys[k].log_scale ? std::log(keys[k].nominal) : keys[k].nominal;
      EXPECT_NEAR(x2[k] - s0, 2 * (x1[k] - s0), 1e-9 * std::max(1.0, std::abs(s0))) << "twice as far";
      // The plant's transition read the drawn value.
      const double v = at1[i]->plant_variation()[k].nominal;
      EXPECT_NEAR(keys[k].log_scale ? std::log(v) : v, x1[k], 1e-12 * std::max(1.0, std::abs(x1[k])));
      EXPECT_NE(v, keys[k].nominal);
    }
  }
}

TEST_F(FittedPlants, DrawsPastADeclaredBoundAreClipped) {
  FitCase fit;
  fit.bounds[2] = {{150 - 3.05 * 5, 150 + 3.05 * 5}};  // just past 3 sd: allowed at level 1, rare draws clip
  auto l = load(fit);
  const auto& keys = l->plant_variation();
  int clipped = 0;
  for (std::size_t i = 0; i < 4000; ++i) {
    const double v = plant_overrides(keys, plant_draws(keys, derive_seed(3, i)), 1.0)[2].value.as<double>();
    ASSERT_GE(v, fit.bounds[2][0]);
    ASSERT_LE(v, fit.bounds[2][1]);
    clipped += v == fit.bounds[2][0] || v == fit.bounds[2][1];
  }
  EXPECT_GT(clipped, 0);  // P(|z| > 3.05) = 0.23 %: about 9 of 4000
  EXPECT_LT(clipped, 30);
  const auto e = error_of([&] { perturbed_plants(*l, 1.5, 1, 1); });
  EXPECT_NE(e.find("at level 1.5"), std::string::npos) << e;
  EXPECT_NE(e.find("reach past its declared bounds"), std::string::npos) << e;
}

TEST_F(FittedPlants, FitsThatCannotGivePlantsAreClearErrors) {
  FitCase off;
  off.estimate[0] = 9;  // the problem holds 8: not the fitted problem
  auto l = load(off);
  auto e = error_of([&] { perturbed_plants(*l, 1.0, 1, 1); });
  EXPECT_NE(e.find("transition.nodes.0.capacity_factor is 8 in this problem but the fit estimates 9"),
            std::string::npos)
      << e;
  EXPECT_NO_THROW(perturbed_plants(*load(FitCase{}), 3.0, 1, 1));
  e = error_of([&] { perturbed_plants(*load(FitCase{}), 3.5, 1, 1); });
  EXPECT_NE(e.find("between 0 and 3 (standard deviations of the fit"), std::string::npos) << e;

  FitCase undetermined;
  undetermined.determined[1] = "false";
  e = error_of([&] { load(undetermined); });
  EXPECT_NE(e.find("fit.json:4:"), std::string::npos) << e;
  EXPECT_NE(e.find("parameters.1.determined: 'transition.conductances.0.conductance' is not determined"),
            std::string::npos)
      << e;
  FitCase other;
  other.keys[2] = "reward.energy_weight";
  e = error_of([&] { load(other); });
  EXPECT_NE(e.find("parameters.2.key: 'reward.energy_weight' is not a key of the transition"), std::string::npos) << e;
  FitCase singular;
  singular.rho[0][1] = singular.rho[1][0] = 1.0;  // (with the other correlations: not positive definite)
  e = error_of([&] { load(singular); });
  EXPECT_NE(e.find("covariance: is not positive definite"), std::string::npos) << e;

  e = error_of([&] {
    load(FitCase{},
         fmt::format("plant_variation: {{from_fit: {}, nodes.1.capacity: uniform}}\n", (dir_ / "fit.json").string()));
  });
  EXPECT_NE(e.find("fitted.yaml:"), std::string::npos) << e;
  EXPECT_NE(e.find("list no other keys beside it"), std::string::npos) << e;
  e = error_of([&] { load(FitCase{}, "plant_variation: {from_fit: /nonexistent/fit.json}\n"); });
  EXPECT_NE(e.find("not found"), std::string::npos) << e;
  std::ofstream(dir_ / "broken.json") << "{\"parameters\": [\n  {\"key\": \"transition.dt\", \"estimate\": }\n]}\n";
  e = error_of(
      [&] { load(FitCase{}, fmt::format("plant_variation: {{from_fit: {}}}\n", (dir_ / "broken.json").string())); });
  EXPECT_NE(e.find("broken.json:2:"), std::string::npos) << e;
}

}  // namespace
