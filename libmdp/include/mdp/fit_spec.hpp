#pragma once
// The `fit:` section of a problem file: what `mdp fit` estimates from logged runs (docs/calibration.md).
//
//   fit:
//     parameters:                          # full key paths of numbers the problem reads
//       transition.nodes.0.capacity_factor: {range: [2, 20], scale: log}
//       transition.conductances.0.conductance: [5, 80]
//     outputs:                             # measured state variables or sensors, and their noise
//       T_c: {sigma: 0.2}                  # (or {weight: W}: W = 1 / sigma^2)
//     initial:                             # start-state rules for variables a log may not give
//       T_m: [0, 50]                       # estimated per log, within these bounds ({range, scale} too)
//       # T_m: {from: T_c}                 # the first measured value of another column
//       # T_m: {value: 20}                 # a fixed value
//
// A state variable without a rule starts at the first row of its own column. Parameters are
// searched in their scale (log: the logarithm), which is also where their intervals are linear.
#include <cstddef>
#include <string>
#include <vector>

#include "mdp/config.hpp"
#include "mdp/search_space.hpp"

namespace mdp {

class StateSpace;

struct FitOutput {
  enum class Source { state, sensor };
  std::string name;
  Source source = Source::state;
  std::size_t index = 0;  ///< state index or sensor index
  double weight = 1.0;    ///< 1 / sigma^2
  std::string where;
};

struct FitInitial {
  enum class Rule { estimate, from_column, fixed };
  std::string variable;
  std::size_t index = 0;  ///< state index
  Rule rule = Rule::estimate;
  SearchDim range;     ///< Rule::estimate: bounds and scale (key: the variable's name)
  std::string column;  ///< Rule::from_column
  double value = 0.0;  ///< Rule::fixed
  std::string where;
};

struct FitSpec {
  std::vector<SearchDim> parameters;  ///< key: a full path (`transition.nodes.1.capacity`)
  std::vector<FitOutput> outputs;
  std::vector<FitInitial> initial;
  std::string where;  ///< the section's position
  /// The per-log start-state parameters (Rule::estimate), in `initial`'s order.
  std::vector<const FitInitial*> estimated_initial() const;
};

/// Reads the section (strict). Output names resolve against `state` and `sensor_names`;
/// parameter keys are checked later by the problem (they must be numbers it read).
FitSpec read_fit_spec(const ConfigNode& section, const StateSpace& state, const std::vector<std::string>& sensor_names);

}  // namespace mdp
