#pragma once
#include "mdp/registry.hpp"

namespace mdp::rl {
/// Registers this module's plugins.
void register_plugins(Registry& registry);
}  // namespace mdp::rl
