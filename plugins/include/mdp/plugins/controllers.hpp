#pragma once
#include "mdp/registry.hpp"

namespace mdp::controllers {
/// Registers this module's plugins.
void register_plugins(Registry& registry);
}  // namespace mdp::controllers
