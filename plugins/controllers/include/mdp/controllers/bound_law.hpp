#pragma once
// What a law reads and what it drives, by name: the contract the `zoned` controller composes zones
// from (each zone's law sets the action dimensions it drives; a dimension two zones drive is
// shared and set by a declared rule) and that `mdp validate` can show.
#include <string>
#include <vector>

namespace mdp::controllers {

struct Bindings {
  std::vector<std::string> sensors;  ///< problem sensors the law reads
  std::vector<std::string> state;    ///< state variables the law reads
  std::vector<std::string> drives;   ///< action dimensions the law sets (the others it leaves at the initial action)
};

/// A controller that declares its bindings (every law of this module, and supervisors and zoned
/// controllers over them).
class BoundLaw {
 public:
  virtual ~BoundLaw() = default;
  virtual Bindings bindings() const = 0;
};

}  // namespace mdp::controllers
