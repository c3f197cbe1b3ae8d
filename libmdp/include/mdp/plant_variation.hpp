#pragma once
// Plants that differ from the model (`plant_variation:` in a problem file): numeric keys of the
// transition's section, each with a distribution family of relative factors whose width is chosen
// at run time (`mdp compare --mismatch 0.2` = ±20 %). A perturbed plant is a fresh load of the
// problem with those keys overridden, so nothing is written into the loaded (nominal) problem:
//
//   plant_variation:
//     nodes.1.capacity: uniform            # factor 1 + level u, u uniform on [-1, 1]
//     heat_sources.0.power: normal         # factor 1 + level z / 2, z standard normal truncated to |z| <= 2
//
// Both families stay within [1 - level, 1 + level] (normal: level is two standard deviations).
// The factors of one draw scale with the level (common random numbers), so level 0 gives the
// nominal values exactly and a higher level moves the same plants further.
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "mdp/config.hpp"

namespace mdp {

class Problem;

struct PlantVariation {
  enum class Family { uniform, normal };
  std::string key;    ///< below `transition.`: `nodes.1.capacity`
  std::string where;  ///< FILE:LINE:COL of its declaration
  Family family = Family::uniform;
  double nominal = 0;  ///< the value the loaded problem's transition read
};

/// Reads the section's keys and families (strict); nominal values are filled in by the problem.
std::vector<PlantVariation> read_plant_variation(const ConfigNode& section);

/// The widest relative width a family admits (factors stay positive): uniform and normal < 1.
constexpr double kMaxMismatch = 0.95;

/// The standardised draws (one per key, in [-1, 1]) for the plant with seed `seed`.
std::vector<double> plant_draws(const std::vector<PlantVariation>& keys, std::uint64_t seed);

/// The `--set` overrides that give the plant with draws `draws` at relative width `level`.
std::vector<Override> plant_overrides(const std::vector<PlantVariation>& keys, std::span<const double> draws,
                                      double level);

/// The seed of the plant a scenario runs on: derived from the scenario set's seed and the
/// scenario's index, so every row meets the same plant in the same scenario.
std::uint64_t scenario_plant_seed(std::uint64_t scenario_set_seed, std::size_t index);

/// One perturbed plant per test scenario of `nominal` at `level` (checked: 0 <= level <=
/// kMaxMismatch, and the problem declares plant_variation). Built sequentially: the registry
/// may load plugin libraries while a problem is built.
std::vector<std::shared_ptr<const Problem>> perturbed_test_plants(const Problem& nominal, double level);

/// `count` plants drawn from `seed` at `level` (domain randomisation: a learner trains on them).
std::vector<std::shared_ptr<const Problem>> perturbed_plants(const Problem& nominal, double level, std::size_t count,
                                                             std::uint64_t seed);

}  // namespace mdp
