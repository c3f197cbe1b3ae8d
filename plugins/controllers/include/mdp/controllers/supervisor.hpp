#pragma once
// `supervisor`: wraps any controller and overrides named action dimensions while a rule is on. A
// rule turns on when its sensor falls below (or rises above) an on-threshold and stays on until the
// sensor passes its off-threshold (hysteresis); the thresholds are tunable parameters.
#include <memory>

#include "mdp/config.hpp"
#include "mdp/plugin.hpp"
#include "mdp/problem.hpp"

namespace mdp::controllers {

std::unique_ptr<Controller> make_supervisor(const Problem& p, const ConfigNode& node);

}  // namespace mdp::controllers
