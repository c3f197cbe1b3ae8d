#include "mdp/optim/register.hpp"

namespace mdp::optim {

void register_plugins(Registry&) {}

}  // namespace mdp::optim
