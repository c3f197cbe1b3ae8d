#pragma once
#include "mdp/registry.hpp"

namespace mdp::classic {
/// Registers Mountain Car ("mountain-car"), the constant per-step reward ("step-cost") and the
/// energy-pumping controller ("energy-pumping").
void register_plugins(Registry& registry);
}  // namespace mdp::classic
