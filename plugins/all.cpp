#include "mdp/plugins/all.hpp"

#include "mdp/cabin/register.hpp"
#include "mdp/classic/register.hpp"
#include "mdp/controllers/register.hpp"
#include "mdp/dp/oracle.hpp"
#include "mdp/mpc/register.hpp"
#include "mdp/optim/register.hpp"
#include "mdp/rl/register.hpp"

namespace mdp {

void register_all_plugins(Registry& registry) {
  register_core_plugins(registry);
  classic::register_plugins(registry);
  cabin::register_plugins(registry);
  rl::register_plugins(registry);
  controllers::register_plugins(registry);
  dp::register_plugins(registry);
  mpc::register_plugins(registry);
  optim::register_plugins(registry);
}

}  // namespace mdp
