#include "mdp/plugins/rl.hpp"

#include "mdp/plugins/rl/sarsa.hpp"
#include "mdp/plugins/rl/td_learner.hpp"

namespace mdp::rl {

void register_plugins(Registry& registry) {
  register_sarsa(registry);
  register_td_solvers(registry);
}

}  // namespace mdp::rl
