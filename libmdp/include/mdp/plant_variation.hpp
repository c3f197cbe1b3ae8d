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
//
// Or the plants are drawn from a calibration (`mdp fit`'s fit.json):
//
//   plant_variation: {from_fit: fitted/fit.json}
//
// a multivariate normal over the fitted keys, centred on the estimates (which the problem must
// hold: the fitted problem), with the fit's covariance in each key's scale (log: of the
// logarithm); `level` multiplies its standard deviations (1: plants consistent with the
// measurements). Draws past a key's declared `fit:` bounds are clipped to them; a level at which
// 3 standard deviations reach past a bound is refused (the fit's Gaussian does not hold there).
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "mdp/config.hpp"

namespace mdp {

class Problem;

struct PlantVariation {
  enum class Family { uniform, normal, fitted };
  std::string key;    ///< below `transition.`: `nodes.1.capacity`
  std::string where;  ///< FILE:LINE:COL of its declaration
  Family family = Family::uniform;
  double nominal = 0;  ///< the value the loaded problem's transition read
  /// Family::fitted only: the fit's estimate, scale and declared bounds, and row k of the lower
  /// Cholesky factor of its covariance (entries 0..k, over the fitted keys in order, in the keys'
  /// scales), so that the draws are L z for z standard normal.
  double estimate = 0, min = 0, max = 0;
  bool log_scale = false;
  std::vector<double> loading;
  double sd() const;  ///< the fit's standard deviation (in its scale)
};

/// Reads the section's keys and families, or its `from_fit` file (strict); nominal values are
/// filled in by the problem.
std::vector<PlantVariation> read_plant_variation(const ConfigNode& section);

/// The entries of a fit.json (`mdp fit`): its model parameters, each a transition key, with the
/// covariance's Cholesky rows. Errors name the file, line and field. `where`: the declaration.
std::vector<PlantVariation> fitted_plant_variation(const std::filesystem::path& fit_json, const std::string& where);

/// The widest relative width a family admits (factors stay positive): uniform and normal < 1.
constexpr double kMaxMismatch = 0.95;
/// The largest multiple of a fit's standard deviations plants are drawn at.
constexpr double kMaxFitLevel = 3.0;

/// True when the plants are drawn from a fit (the level is then in standard deviations).
bool drawn_from_fit(const std::vector<PlantVariation>& keys);
/// The largest level `keys` admit: kMaxMismatch, or kMaxFitLevel for a fit's.
double max_plant_level(const std::vector<PlantVariation>& keys);
/// A level as reports write it: "±20 %", or "1 σ of the fit".
std::string plant_level_text(const std::vector<PlantVariation>& keys, double level);

/// The standardised draws (one per key) for the plant with seed `seed`: in [-1, 1] for the
/// relative families; for a fit's, L z (the deviation in each key's scale at level 1).
std::vector<double> plant_draws(const std::vector<PlantVariation>& keys, std::uint64_t seed);

/// The `--set` overrides that give the plant with draws `draws` at relative width `level`.
std::vector<Override> plant_overrides(const std::vector<PlantVariation>& keys, std::span<const double> draws,
                                      double level);

/// The seed of the plant a scenario runs on: derived from the scenario set's seed and the
/// scenario's index, so every row meets the same plant in the same scenario.
std::uint64_t scenario_plant_seed(std::uint64_t scenario_set_seed, std::size_t index);

/// One perturbed plant per test scenario of `nominal` at `level` (checked: 0 <= level <=
/// max_plant_level, the problem declares plant_variation, and a fit's estimates are the
/// problem's values, 3 standard deviations at `level` within their bounds). Built sequentially: the registry
/// may load plugin libraries while a problem is built.
std::vector<std::shared_ptr<const Problem>> perturbed_test_plants(const Problem& nominal, double level);

/// `count` plants drawn from `seed` at `level` (domain randomisation: a learner trains on them).
std::vector<std::shared_ptr<const Problem>> perturbed_plants(const Problem& nominal, double level, std::size_t count,
                                                             std::uint64_t seed);

}  // namespace mdp
