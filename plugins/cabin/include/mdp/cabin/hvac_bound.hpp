#pragma once
// A model that can bound its own info values (e.g. heat-pump power) over the state box, so a
// reward can state its worst per-step value without knowing the model.
#include <cstddef>
#include <optional>
#include <string_view>

namespace mdp::cabin {

class InfoBound {
 public:
  virtual ~InfoBound() = default;
  /// max |info| over every state in the state space's box, for action index `action`;
  /// nullopt when `info` is not a value this model bounds.
  virtual std::optional<double> max_abs_info(std::string_view info, std::size_t action) const = 0;
};

}  // namespace mdp::cabin
