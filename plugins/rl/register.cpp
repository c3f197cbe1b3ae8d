#include "mdp/rl/register.hpp"

#include "mdp/rl/td_solver.hpp"

namespace mdp::rl {

void register_plugins(Registry& registry) { register_td_solvers(registry); }

}  // namespace mdp::rl
