#pragma once
// `zoned`: one law per zone of a multi-zone cabin, each with its own bindings; an action dimension
// several zones drive (a common recirculation flap) is set by a declared rule. Its parameters are
// the union of the zones' ("ZONE.NAME"), or one parameter for the zones together where tied.
#include <memory>

#include "mdp/config.hpp"
#include "mdp/plugin.hpp"
#include "mdp/problem.hpp"

namespace mdp::controllers {

std::unique_ptr<Controller> make_zoned(const Problem& p, const ConfigNode& node);

}  // namespace mdp::controllers
