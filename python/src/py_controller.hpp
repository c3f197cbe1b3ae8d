#pragma once
// A Python callable (observation -> action) as a controller of the toolkit's evaluator.
#include <memory>

#include <pybind11/pybind11.h>

#include "mdp/plugin.hpp"
#include "mdp/problem.hpp"
#include "obs_writer.hpp"

namespace mdp::python {

/// Reads an action index from what a policy returned: an int, a numpy integer, or a one-element
/// integer array. Booleans and floats are TypeErrors, NaN and values outside [0, n) ValueErrors.
std::size_t to_action(pybind11::handle r, std::size_t n, const char* who);

class PyController final : public Controller {
 public:
  /// Called with the GIL held.
  PyController(const Problem& p, pybind11::object fn);
  /// Takes the GIL for each call: the evaluator runs its workers without it.
  std::size_t act(const Observation& obs) override;
  void reset() override;
  std::unique_ptr<Controller> clone() const override;

 private:
  PyController(const Problem& p, std::shared_ptr<pybind11::object> fn, std::shared_ptr<pybind11::object> reset);
  const Problem* p_;
  ObsWriter writer_;  ///< the problem's declared observation (or the state), one per clone
  std::vector<double> buf_;
  std::shared_ptr<pybind11::object> fn_;     ///< shared by clones; released under the GIL
  std::shared_ptr<pybind11::object> reset_;  ///< the callable's reset(), when it has one
};

}  // namespace mdp::python
