#pragma once
// A problem's declared observation (its `observation:` section): what a controller or an agent sees,
// in a fixed order and with declared bounds.
//
//   observation:
//     state: [T_c, T_m, T_amb]    # state variables (default: all of them), bounded by their ranges
//     signals: [v_car]            # exogenous signals now (default: all), bounded by their declared ranges
//     sensors:                    # sensor outputs, with declared bounds
//       et: {min: 0, max: 60}
//     features:                   # derived features: muparser expressions over the state variables,
//       dT: {expr: "T_c - T_m", min: -40, max: 40}   # sensor outputs, last action's dimensions, signals
//     last_action: true           # every action dimension's last value (bounds: its values)
//     time_left: true             # seconds to the horizon, (horizon - t) dt, in [0, horizon dt]
//
// Components come in that order. Without the section the observation is the state, then the
// signals (as before).
// Nothing here evaluates the model's transition or the reward: an observation is a function of
// what Problem::observe returns.
#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "mdp/config.hpp"
#include "mdp/plugin.hpp"
#include "mdp/space.hpp"

namespace mu {
class Parser;
}

namespace mdp {

struct ObservationComponent {
  enum class Kind { state, signal, sensor, feature, last_action, time_left };
  std::string name;
  Kind kind = Kind::state;
  std::size_t index = 0;  ///< the state variable, signal, sensor or action dimension
  std::string expr;       ///< a feature's expression
  double min = 0.0, max = 0.0;
};

/// The names an observation's expressions may use (state variables first, then sensors, then
/// action dimensions, then signals, where a name is several), the signals' bounds and the time
/// scale of time_left.
struct ObservationScope {
  std::vector<std::string> state, sensors, actions, signals;
  std::vector<double> signal_min, signal_max;
  int horizon = 1;
  double dt = 1.0;
};

struct ObservationSpec {
  bool declared = false;  ///< false: no section, the observation is the state, then the signals
  std::vector<ObservationComponent> components;
  ObservationScope scope;
  std::size_t size() const { return components.size(); }
  std::vector<std::string> names() const;
  bool needs_sensors() const;  ///< some component reads a sensor (Problem::observe first)
  std::span<const ObservationComponent> view() const { return components; }
};

/// Reads a present `observation` section `n`. Strict: unknown names (with
/// "did you mean"), expressions that do not compile, bounds with min >= max, duplicate names are
/// FILE:LINE:COL errors. `state` and `actions` give the default bounds.
ObservationSpec read_observation(const ConfigNode& n, const StateSpace& state, const ActionSet& actions,
                                 ObservationScope scope);

/// Computes observations. Owns its parsers and their variables (not shareable between threads:
/// one per thread or environment). compute() allocates nothing.
class ObservationMap {
 public:
  ObservationMap();
  explicit ObservationMap(const ObservationSpec& spec);
  ObservationMap(ObservationMap&&) noexcept;
  ObservationMap& operator=(ObservationMap&&) noexcept;
  ObservationMap(const ObservationMap&) = delete;
  ObservationMap& operator=(const ObservationMap&) = delete;
  ~ObservationMap();

  std::size_t size() const { return components_.size(); }
  /// out[k] = component k of `obs` (sensors filled by Problem::observe when needed), unclipped.
  /// Throws NumericError naming a feature that is not finite.
  void compute(const Observation& obs, std::span<double> out);

 private:
  std::vector<ObservationComponent> components_;
  ObservationScope scope_;
  std::vector<double> vars_;                          // state | sensors | last action (stable address)
  std::vector<std::unique_ptr<mu::Parser>> parsers_;  // per component; null unless a feature
};

}  // namespace mdp
