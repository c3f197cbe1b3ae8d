#pragma once
// The bang-bang, proportional and commercial laws (paper, "Bang-bang, proportional and commercial
// controllers"); docs/controllers.md states each one.
#include <memory>

#include "mdp/controllers/hvac_io.hpp"
#include "mdp/param_config.hpp"

namespace mdp::controllers {

/// Shared plumbing: inputs/outputs and the parameter set (read by index on the hot path).
class HvacController : public Controller, public BoundLaw {
 public:
  Bindings bindings() const override { return io_.bindings(); }
  ParameterSet parameters() const override { return params_; }
  void set_parameters(std::span<const double> v) override { params_.assign(v); }

 protected:
  HvacController(const Problem& p, const ConfigNode& node, std::vector<StateRole> needs)
      : io_(p, node, std::move(needs)) {}
  /// A parameter the YAML key `name` may set (default `fallback`); returns its index.
  std::size_t declare(const ConfigNode& node, std::string name, double fallback, double min, double max,
                      std::string description) {
    return declare_param(params_, node, {std::move(name), fallback, min, max, false, std::move(description)});
  }
  HvacIo io_;
  ParameterSet params_;
};

std::unique_ptr<Controller> make_bang_bang(const Problem& p, const ConfigNode& node);
std::unique_ptr<Controller> make_proportional(const Problem& p, const ConfigNode& node);
std::unique_ptr<Controller> make_commercial(const Problem& p, const ConfigNode& node);

}  // namespace mdp::controllers
