#pragma once
// The bang-bang, proportional and commercial laws (paper, "Bang-bang, proportional and commercial
// controllers"); docs/controllers.md states each one.
#include <memory>

#include "hvac_io.hpp"

namespace mdp::controllers {

/// Shared plumbing: inputs/outputs and the parameter table.
class HvacController : public Controller {
 public:
  ParameterSet parameters() const override { return params_.set(); }
  void set_parameters(std::span<const double> v) override { params_.assign(v); }

 protected:
  HvacController(const Problem& p, const ConfigNode& node, std::vector<StateRole> needs)
      : io_(p, node, std::move(needs)) {}
  HvacIo io_;
  ParamTable params_;
};

std::unique_ptr<Controller> make_bang_bang(const Problem& p, const ConfigNode& node);
std::unique_ptr<Controller> make_proportional(const Problem& p, const ConfigNode& node);
std::unique_ptr<Controller> make_commercial(const Problem& p, const ConfigNode& node);

}  // namespace mdp::controllers
