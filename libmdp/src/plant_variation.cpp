// Perturbed plants (plant_variation.hpp).
#include "mdp/plant_variation.hpp"

#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "mdp/problem.hpp"
#include "mdp/rng.hpp"

namespace mdp {
namespace {

/// A standard normal draw truncated to |z| <= 2 (Box-Muller written out: std::normal_distribution
/// differs between standard libraries, and the plants must not).
double truncated_normal(Rng& rng) {
  for (;;) {
    const double u1 = 1.0 - rng.uniform(), u2 = rng.uniform();  // u1 in (0, 1]
    const double z = std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
    if (std::abs(z) <= 2.0) return z;
  }
}

void check_level(const Problem& nominal, double level) {
  if (nominal.plant_variation().empty())
    throw Error(
        fmt::format("{}: a plant mismatch needs a `plant_variation:` section naming the transition keys "
                    "that vary",
                    nominal.config().file));
  if (!(level >= 0 && level <= kMaxMismatch))
    throw Error(fmt::format("a plant mismatch level must be between 0 and {} (a fraction: 0.2 is ±20 %), got {}",
                            kMaxMismatch, level));
}

}  // namespace

std::vector<PlantVariation> read_plant_variation(const ConfigNode& section) {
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
  for (const auto& k : keys)
    draws.push_back(k.family == PlantVariation::Family::normal ? truncated_normal(rng) / 2.0 : rng.uniform(-1.0, 1.0));
  return draws;
}

std::vector<Override> plant_overrides(const std::vector<PlantVariation>& keys, std::span<const double> draws,
                                      double level) {
  std::vector<Override> out;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const double value = keys[i].nominal * (1.0 + level * draws[i]);  // level 0: the nominal double itself
    out.push_back(parse_override(fmt::format("transition.{}={}", keys[i].key, value)));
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
