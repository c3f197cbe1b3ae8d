// The `equivalent-temperature` sensor: T_e of the current state with the air flow currently
// blowing (the last action's; the problem's initial_action before the first step).
#include "mdp/cabin/et_sensor.hpp"

#include <fmt/format.h>

#include "mdp/cabin/et_yaml.hpp"

namespace mdp::cabin {

EquivalentTemperatureSensor::EquivalentTemperatureSensor(const BuildContext& ctx, const ConfigNode& n) {
  auto var = [&](const char* key, const char* def) {
    const auto name = n.string(key, def);
    auto i = ctx.state.find(name);
    if (!i) n.fail(key, fmt::format("'{}' is not a state variable", name));
    return *i;
  };
  air_ = var("air", "T_c");
  radiant_ = var("radiant", "T_m");
  const auto f = n.string("flow", "v_i");
  auto d = ctx.actions.find_dim(f);
  if (!d) n.fail("flow", fmt::format("'{}' is not an action dimension", f));
  flow_ = *d;
  model_ = read_et_model(n);
}

double EquivalentTemperatureSensor::read(std::span<const double> x, std::span<const double> last_action) const {
  return model_(x[air_], x[radiant_], last_action[flow_]);
}

}  // namespace mdp::cabin
