#include "mdp/plugins/all.hpp"

#include "mdp/plugins/classic.hpp"

namespace mdp {

void register_all_plugins(Registry& registry) {
  register_core_plugins(registry);
  classic::register_plugins(registry);
}

}  // namespace mdp
