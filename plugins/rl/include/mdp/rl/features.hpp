#pragma once
// Derived features for tile coding (the `features:` map of a tile-coded solver's section): a named
// quantity computed from what a controller could see, and tiled like a state variable.
//
//   features:
//     dT: {expr: "T_c - T_m"}   # arithmetic (muparser syntax) over state variables, sensor outputs
//                               # (by sensor name) and the last action's dimensions (by name)
//     et: {sensor: et}          # a sensor's output
//
// Nothing here calls the model's transition, the reward or a solver: a feature is a function of the
// state, the sensors (themselves functions of the state and the last action) and the last action.
// The tile coder sees the augmented vector (state variables, then the features in declaration order).
// An evaluator owns its parsers and their variable buffer (each learner and policy instance its own):
// compute() writes them, so it is not const and an evaluator is never shared between threads.
#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "mdp/config.hpp"
#include "mdp/problem.hpp"

namespace mu {
class Parser;
}

namespace mdp::rl {

struct FeatureSpec {
  std::string name;
  bool sensor = false;  ///< a sensor's output (text: the sensor name); else an expression (text)
  std::string text;
  friend bool operator==(const FeatureSpec&, const FeatureSpec&) = default;
};

/// The names an expression may use: state variables, sensors, action dimensions (in that precedence).
struct FeatureScope {
  std::vector<std::string> state, sensors, actions;
  static FeatureScope of(const Problem& p);
};

/// Reads the present `features` map of `n` (strict; FILE:LINE:COL errors for unknown names in an
/// expression, syntax errors, unknown sensors and names that shadow a state variable or an action dimension).
std::vector<FeatureSpec> read_features(const ConfigNode& n, const Problem& p);
/// The names of `specs`, in order.
std::vector<std::string> feature_names(const std::vector<FeatureSpec>& specs);

class FeatureEvaluator {
 public:
  FeatureEvaluator();
  /// Compiles every feature against `scope`; throws Error naming the feature on anything wrong.
  FeatureEvaluator(std::vector<FeatureSpec> specs, const FeatureScope& scope);
  FeatureEvaluator(FeatureEvaluator&&) noexcept;
  FeatureEvaluator& operator=(FeatureEvaluator&&) noexcept;
  FeatureEvaluator(const FeatureEvaluator&) = delete;
  FeatureEvaluator& operator=(const FeatureEvaluator&) = delete;
  ~FeatureEvaluator();

  bool empty() const noexcept { return specs_.empty(); }
  std::size_t size() const noexcept { return specs_.size(); }
  bool needs_sensors() const noexcept { return needs_sensors_; }
  const std::vector<FeatureSpec>& specs() const noexcept { return specs_; }
  /// out[0, |state|) = x, then one value per feature. Allocation-free; throws NumericError when a
  /// feature is not finite.
  void compute(std::span<const double> x, std::span<const double> sensors, std::span<const double> last_action,
               std::span<double> out);

 private:
  std::vector<FeatureSpec> specs_;
  std::size_t n_state_ = 0, n_sensors_ = 0, n_actions_ = 0;
  bool needs_sensors_ = false;
  std::vector<double> vars_;  // state | sensors | last action: the parsers' variables (stable address)
  std::vector<std::unique_ptr<mu::Parser>> parsers_;  // null for sensor features
  std::vector<std::size_t> sensor_;                   // sensor features: the sensor's index
};

}  // namespace mdp::rl
