#pragma once
#include <cstddef>

#include "mdp/models/equivalent_temperature.hpp"
#include "mdp/plugin.hpp"
#include "mdp/registry.hpp"

namespace mdp::cabin {

/// T_e (Madsen) from the state's air and radiant variables and the last action's flow.
class EquivalentTemperatureSensor final : public Sensor {
 public:
  EquivalentTemperatureSensor(const BuildContext& ctx, const ConfigNode& node);
  double read(std::span<const double> x, std::span<const double> last_action) const override;

 private:
  std::size_t air_ = 0, radiant_ = 1, flow_ = 0;
  models::EquivalentTemperatureModel model_;
};

}  // namespace mdp::cabin
