#include "mdp/controllers/register.hpp"

#include "mdp/controllers/fuzzy.hpp"
#include "mdp/controllers/laws.hpp"
#include "mdp/controllers/supervisor.hpp"
#include "mdp/controllers/zoned.hpp"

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
  r.add_controller("zoned",
                   "one law per zone (zones:), each driving its bound dimensions; a dimension several zones drive "
                   "set by a declared rule (shared:); parameters ZONE.NAME, or one per name where tied (tie:)",
                   make_zoned);
  r.add_controller("supervisor",
                   "any controller (controller:) whose action dimensions rules override while a sensor is below or "
                   "above an on-threshold, until it passes an off-threshold; thresholds tunable",
                   make_supervisor);
}

}  // namespace mdp::controllers
