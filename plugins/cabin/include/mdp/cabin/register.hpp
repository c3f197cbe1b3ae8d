#pragma once
#include "mdp/registry.hpp"

namespace mdp::cabin {
/// Registers this module's plugins.
void register_plugins(Registry& registry);
}  // namespace mdp::cabin
