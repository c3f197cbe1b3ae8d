// Perturbed plants (plant_variation.hpp).
#include "mdp/plant_variation.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "mdp/problem.hpp"
#include "mdp/rng.hpp"

namespace mdp {
namespace {

/// A standard normal draw (Box-Muller written out: std::normal_distribution differs between
/// standard libraries, and the plants must not).
double standard_normal(Rng& rng) {
  const double u1 = 1.0 - rng.uniform(), u2 = rng.uniform();  // u1 in (0, 1]
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

/// A standard normal draw truncated to |z| <= 2.
double truncated_normal(Rng& rng) {
  for (;;)
    if (const double z = standard_normal(rng); std::abs(z) <= 2.0) return z;
}

double scaled(const PlantVariation& v, double x) { return v.log_scale ? std::log(x) : x; }
double natural(const PlantVariation& v, double s) { return v.log_scale ? std::exp(s) : s; }

/// A fit's plants are centred on its estimates, so the problem must hold them (the fitted file).
void check_fitted(const PlantVariation& v, double level) {
  if (std::abs(v.nominal - v.estimate) > 1e-12 * std::max(std::abs(v.estimate), 1e-300))
    throw Error(fmt::format(
        "{}: plant_variation.from_fit: transition.{} is {} in this problem but the fit estimates {}: plants are "
        "drawn around the fit's estimates, so run on the fitted problem (`mdp fit --out`)",
        v.where, v.key, v.nominal, v.estimate));
  const double reach = 3.0 * level * v.sd(), s = scaled(v, v.nominal);
  if (s - reach < scaled(v, v.min) || s + reach > scaled(v, v.max))
    throw Error(fmt::format(
        "{}: plant_variation.from_fit: at level {} (standard deviations of the fit) the plants of transition.{} "
        "reach past its declared bounds [{}, {}] (estimate {}, 3 level sd {:.4g} in its {} scale): the fit's "
        "Gaussian does not hold there; use a smaller level or widen the fit: range and fit again",
        v.where, level, v.key, v.min, v.max, v.estimate, reach, v.log_scale ? "log" : "linear"));
}

void check_level(const Problem& nominal, double level) {
  const auto& keys = nominal.plant_variation();
  if (keys.empty())
    throw Error(
        fmt::format("{}: a plant mismatch needs a `plant_variation:` section naming the transition keys "
                    "that vary",
                    nominal.config().file));
  if (!(level >= 0 && level <= max_plant_level(keys)))
    throw Error(fmt::format("a plant mismatch level must be between 0 and {} ({}), got {}", max_plant_level(keys),
                            drawn_from_fit(keys) ? "standard deviations of the fit: 1 draws plants consistent "
                                                   "with the measurements"
                                                 : "a fraction: 0.2 is ±20 %",
                            level));
  for (const auto& v : keys)
    if (v.family == PlantVariation::Family::fitted) check_fitted(v, level);
}

}  // namespace

double PlantVariation::sd() const {
  double ss = 0;
  for (double l : loading) ss += l * l;
  return std::sqrt(ss);
}

bool drawn_from_fit(const std::vector<PlantVariation>& keys) {
  return !keys.empty() && keys.front().family == PlantVariation::Family::fitted;
}

double max_plant_level(const std::vector<PlantVariation>& keys) {
  return drawn_from_fit(keys) ? kMaxFitLevel : kMaxMismatch;
}

std::string plant_level_text(const std::vector<PlantVariation>& keys, double level) {
  return drawn_from_fit(keys) ? fmt::format("{:g} σ of the fit", level) : fmt::format("±{:g} %", 100 * level);
}

std::vector<PlantVariation> read_plant_variation(const ConfigNode& section) {
  if (section.has("from_fit")) {  // the whole distribution from one calibration
    const auto file = section.file("from_fit");
    const auto where = section.where("from_fit");
    for (const auto& k : section.keys())
      if (k != "from_fit")
        section.fail(k, "plant_variation.from_fit draws every varied key from the fit: list no other keys beside it");
    section.finish();
    return fitted_plant_variation(file, where);
  }
  std::vector<PlantVariation> out;
  for (const auto& k : section.keys()) {
    PlantVariation v;
    v.key = k;
    v.where = section.where(k);
    v.family = section.choice(k, {"uniform", "normal"}) == "normal" ? PlantVariation::Family::normal
                                                                    : PlantVariation::Family::uniform;
    out.push_back(std::move(v));
  }
  section.finish();
  return out;
}

std::vector<double> plant_draws(const std::vector<PlantVariation>& keys, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<double> draws;
  for (const auto& k : keys) {
    if (k.family == PlantVariation::Family::fitted)
      draws.push_back(standard_normal(rng));  // (z; correlated below)
    else
      draws.push_back(k.family == PlantVariation::Family::normal ? truncated_normal(rng) / 2.0
                                                                 : rng.uniform(-1.0, 1.0));
  }
  if (drawn_from_fit(keys))  // L z, from the last row up so that z is read before it is replaced
    for (std::size_t k = keys.size(); k-- > 0;) {
      double d = 0;
      for (std::size_t j = 0; j < keys[k].loading.size(); ++j) d += keys[k].loading[j] * draws[j];
      draws[k] = d;
    }
  return draws;
}

std::vector<Override> plant_overrides(const std::vector<PlantVariation>& keys, std::span<const double> draws,
                                      double level) {
  std::vector<Override> out;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const auto& k = keys[i];
    double value = k.nominal * (1.0 + level * draws[i]);  // level 0: the nominal double itself
    if (k.family == PlantVariation::Family::fitted)
      value = level * draws[i] == 0 ? k.nominal
                                    : std::clamp(natural(k, scaled(k, k.nominal) + level * draws[i]), k.min, k.max);
    out.push_back(parse_override(fmt::format("transition.{}={}", k.key, value)));
  }
  return out;
}

std::uint64_t scenario_plant_seed(std::uint64_t scenario_set_seed, std::size_t index) {
  return derive_seed(derive_seed(scenario_set_seed, 0x706c616e74ULL), index);  // ("plant")
}

std::vector<std::shared_ptr<const Problem>> perturbed_test_plants(const Problem& nominal, double level) {
  check_level(nominal, level);
  std::vector<std::shared_ptr<const Problem>> out;
  const auto& keys = nominal.plant_variation();
  for (std::size_t i = 0; i < nominal.test_scenarios().size(); ++i)
    out.push_back(nominal.with_overrides(
        plant_overrides(keys, plant_draws(keys, scenario_plant_seed(nominal.test_seed(), i)), level)));
  return out;
}

std::vector<std::shared_ptr<const Problem>> perturbed_plants(const Problem& nominal, double level, std::size_t count,
                                                             std::uint64_t seed) {
  check_level(nominal, level);
  std::vector<std::shared_ptr<const Problem>> out;
  const auto& keys = nominal.plant_variation();
  for (std::size_t i = 0; i < count; ++i)
    out.push_back(nominal.with_overrides(plant_overrides(keys, plant_draws(keys, derive_seed(seed, i)), level)));
  return out;
}

}  // namespace mdp
