#include "mdp/plugins/rl.hpp"

#include "mdp/plugins/rl/sarsa.hpp"

namespace mdp::rl {

void register_plugins(Registry& registry) { register_sarsa(registry); }

}  // namespace mdp::rl
