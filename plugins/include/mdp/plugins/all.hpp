#pragma once
#include "mdp/registry.hpp"

namespace mdp {
/// Registers the core's and every bundled module's plugins.
void register_all_plugins(Registry& registry);
}  // namespace mdp
