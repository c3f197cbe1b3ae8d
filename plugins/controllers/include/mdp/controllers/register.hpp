#pragma once
#include "mdp/registry.hpp"

namespace mdp::controllers {
/// Registers the hand-coded HVAC controllers: "bang-bang", "proportional", "commercial", "fuzzy", and
/// the composites "zoned" and "supervisor".
void register_plugins(Registry& registry);
}  // namespace mdp::controllers
