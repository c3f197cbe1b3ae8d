#pragma once
// A search space over a section's settings, declared in the problem file (e.g. `solver.tune`):
//   KEY: [min, max]                       linear
//   KEY: {range: [min, max], scale: log}  log-uniform (min > 0)
//   KEY: {range: [min, max], integer: true}
//   KEY: {choices: [a, b, c]}             one of the values, as written
// KEY is a path below the section (`alpha`, `epsilon.start`). Each point of the space is a list of
// `--set`-style assignments, so a tuner applies it to a fresh load of the problem and never
// writes into a loaded one.
#include <cstdint>
#include <string>
#include <vector>

#include "mdp/config.hpp"
#include "mdp/rng.hpp"

namespace mdp {

struct SearchDim {
  enum class Scale { linear, log, choice };
  std::string key;    ///< below the section: `alpha`
  std::string where;  ///< FILE:LINE:COL of its declaration, for errors found later
  Scale scale = Scale::linear;
  double min = 0, max = 1;
  bool integer = false;
  std::vector<std::string> choices;  ///< Scale::choice: the values as written
};

/// One point: KEY -> value text, in the space's order.
using SearchPoint = std::vector<std::pair<std::string, std::string>>;

/// Reads the map `node` (strict: FILE:LINE:COL errors for min >= max, a log range through or
/// below 0, an empty choice list, unknown keys of an entry).
std::vector<SearchDim> read_search_space(const ConfigNode& node);
/// One entry `key` of such a map.
SearchDim read_search_dim(const ConfigNode& node, const std::string& key);

/// A point drawn uniformly (log-uniformly for log dimensions) from `dims`.
SearchPoint sample_point(const std::vector<SearchDim>& dims, Rng& rng);

/// The point as `--set` overrides of `section` (`solver.alpha=0.01`).
std::vector<Override> point_overrides(const std::string& section, const SearchPoint& point);

}  // namespace mdp
