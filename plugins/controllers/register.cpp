#include "mdp/controllers/register.hpp"

#include "mdp/controllers/fuzzy.hpp"
#include "mdp/controllers/laws.hpp"

namespace mdp::controllers {

void register_plugins(Registry& r) {
  r.add_controller("bang-bang",
                   "full fan and extreme vent until the sensor is within `band` of `target`, then low fan and hold",
                   make_bang_bang);
  r.add_controller("proportional", "bang-bang vent rule with fan 100 - 99 exp(-|T_s - target| / 10)",
                   make_proportional);
  r.add_controller("commercial",
                   "our stand-in automatic climate control: dead-band fan curve, proportional outlet temperature",
                   make_commercial);
  r.add_controller("fuzzy", "fuzzylite Mamdani engine from an FLL file (rules:), inputs sensor and interior mass",
                   make_fuzzy);
}

}  // namespace mdp::controllers
