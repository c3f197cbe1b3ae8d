#pragma once
#include "mdp/registry.hpp"

namespace mdp::classic {
/// Registers Mountain Car ("mountain-car") and the constant per-step reward ("step-cost").
void register_plugins(Registry& registry);
}  // namespace mdp::classic
