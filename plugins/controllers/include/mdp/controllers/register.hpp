#pragma once
#include "mdp/registry.hpp"

namespace mdp::controllers {
/// Registers the hand-coded HVAC controllers: "bang-bang", "proportional", "commercial", "fuzzy".
void register_plugins(Registry& registry);
}  // namespace mdp::controllers
