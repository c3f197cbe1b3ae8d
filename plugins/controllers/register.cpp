#include "mdp/plugins/controllers.hpp"

namespace mdp::controllers {

void register_plugins(Registry&) {}

}  // namespace mdp::controllers
