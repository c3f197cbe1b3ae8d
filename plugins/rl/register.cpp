#include "mdp/plugins/rl.hpp"

namespace mdp::rl {

void register_plugins(Registry&) {}

}  // namespace mdp::rl
