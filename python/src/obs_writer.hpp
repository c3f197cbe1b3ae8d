#pragma once
// The observation the Python environments and policies see: the problem's declared observation
// (its `observation:` section) or, without one, the state and then the exogenous signals; clipped onto its declared box
// (an absorbed state, or a sensor or feature beyond its declared bounds, lies outside it).
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "mdp/observation.hpp"
#include "mdp/problem.hpp"

namespace mdp::python {

/// The observation's size and box.
std::size_t observation_size(const Problem& p);
std::vector<std::string> observation_names(const Problem& p);
std::vector<double> observation_low(const Problem& p);
std::vector<double> observation_high(const Problem& p);

/// Writes observations (one writer per environment or controller clone: the feature parsers are
/// mutable). Allocation-free.
class ObsWriter {
 public:
  explicit ObsWriter(const Problem& p);
  /// After a reset or a step: reads the sensors (when the observation has any) and writes.
  void write(Episode& ep, std::span<double> out);
  /// From an observation whose sensors are read (what a controller is given).
  void write(const Observation& o, std::span<double> out);

 private:
  const Problem* p_;
  std::vector<double> low_, high_;
  ObservationMap map_;  ///< empty when the observation is the state
};

}  // namespace mdp::python
