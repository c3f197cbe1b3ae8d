#include "mdp/plugins/cabin.hpp"

namespace mdp::cabin {

void register_plugins(Registry&) {}

}  // namespace mdp::cabin
