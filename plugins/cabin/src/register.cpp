// Registers the cabin module's plugins.
#include "mdp/cabin/register.hpp"

#include "mdp/cabin/comfort_reward.hpp"
#include "mdp/cabin/et_sensor.hpp"
#include "mdp/cabin/ev.hpp"
#include "mdp/cabin/thermal_transition.hpp"

namespace mdp::cabin {

void register_plugins(Registry& r) {
  r.add_transition(
      "thermal-network", "lumped RC thermal network with HVAC ports (exact ZOH or RK4)",
      [](const BuildContext& c, const ConfigNode& n) { return std::make_unique<ThermalNetworkTransition>(c, n); });
  r.add_reward("comfort-energy", "R = R_C - E/w: equivalent-temperature comfort band and HVAC + fan energy",
               [](const BuildContext& c, const ConfigNode& n) { return std::make_unique<ComfortEnergyReward>(c, n); });
  r.add_sensor(
      "equivalent-temperature", "Madsen equivalent temperature with the last action's flow",
      [](const BuildContext& c, const ConfigNode& n) { return std::make_unique<EquivalentTemperatureSensor>(c, n); });
  register_ev_plugins(r);
}

}  // namespace mdp::cabin
