#pragma once
#include "mdp/registry.hpp"

namespace mdp::mpc {
/// Registers the `mpc` controller (model-predictive control on the problem's own model).
void register_plugins(Registry& registry);
}  // namespace mdp::mpc
