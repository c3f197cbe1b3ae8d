#pragma once
// The number a loaded problem recorded at a full key path (`transition.nodes.1.capacity`).
#include <optional>
#include <string>

#include "mdp/config.hpp"

namespace mdp {

/// The scalar at `path` of the document's resolved tree as a number; nullopt when the path names
/// nothing or something that is not a number.
std::optional<double> resolved_number(const ConfigDocument& doc, const std::string& path);

}  // namespace mdp
