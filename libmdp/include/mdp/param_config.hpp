#pragma once
// Declaring a parameter whose value a YAML key may set: how controllers (and any plugin with a
// parameter set) read tunable values, so that the file, `--set` and the tuner all see one range.
#include <cmath>
#include <cstddef>
#include <utility>

#include "mdp/config.hpp"
#include "mdp/params.hpp"

namespace mdp {

/// Appends `p` to `set`, its value read from `node`'s key `p.name` (default `p.value`, an error
/// naming the key when outside [p.min, p.max], a whole number when `p.integer`). Returns its index.
inline std::size_t declare_param(ParameterSet& set, const ConfigNode& node, Parameter p) {
  const Range range{p.min, p.max};
  p.value = p.integer ? static_cast<double>(node.integer(p.name, std::llround(p.value), range))
                      : node.number(p.name, p.value, range);
  return set.add_admitted(std::move(p));  // a default outside the bounds is brought inside, as a value would be
}

}  // namespace mdp
