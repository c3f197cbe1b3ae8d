#pragma once
#include "mdp/registry.hpp"

namespace mdp::optim {
/// Registers the NLopt tuner solver ("nlopt-tune").
void register_plugins(Registry& registry);
}  // namespace mdp::optim
