#pragma once
#include <memory>

#include "mdp/config.hpp"
#include "mdp/plugin.hpp"
#include "mdp/problem.hpp"

namespace mdp::controllers {

/// The fuzzy controller (paper, "Simple fuzzy logic controller"): a fuzzylite engine from `rules:`.
std::unique_ptr<Controller> make_fuzzy(const Problem& p, const ConfigNode& node);

}  // namespace mdp::controllers
