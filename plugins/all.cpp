#include "mdp/plugins/all.hpp"

#include "mdp/optim/register.hpp"
#include "mdp/plugins/cabin.hpp"
#include "mdp/plugins/classic.hpp"
#include "mdp/plugins/controllers.hpp"
#include "mdp/plugins/dp.hpp"
#include "mdp/plugins/rl.hpp"

namespace mdp {

void register_all_plugins(Registry& registry) {
  register_core_plugins(registry);
  classic::register_plugins(registry);
  cabin::register_plugins(registry);
  rl::register_plugins(registry);
  controllers::register_plugins(registry);
  dp::register_plugins(registry);
  optim::register_plugins(registry);
}

}  // namespace mdp
