#include "mdp/mpc/register.hpp"

#include "mdp/mpc/controller.hpp"

namespace mdp::mpc {

void register_plugins(Registry& r) {
  r.add_controller("mpc",
                   "model-predictive control: each step, the best held-action sequence over `horizon` steps "
                   "(blocks of `block`) on the problem's own model; applies the first action",
                   make_mpc, ControllerTraits{.model_predictive = true});
}

}  // namespace mdp::mpc
