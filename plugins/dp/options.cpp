// Reading and writing the solver's options (strict ConfigNode accessors).
#include <algorithm>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "mdp/dp/oracle.hpp"

namespace mdp::dp {
namespace {

// A map keyed by state variables. Keys come from the file and from `--set PATH.VAR=...` overrides
// (which keys() cannot see), so every state variable is asked for; the result is in state order.
std::vector<DpOptions::Axis> read_axes(const Problem& p, const ConfigNode& node, Range range) {
  const auto& S = p.state_space();
  for (const auto& k : node.keys())
    if (!S.find(k))
      node.fail(k, fmt::format("'{}' is not a state variable (state: {})", k, fmt::join(S.names(), ", ")));
  std::vector<DpOptions::Axis> out;
  for (const auto& d : S.dims())
    if (node.has(d.name)) out.push_back({d.name, static_cast<int>(node.integer(d.name, range))});
  return out;
}

}  // namespace

DpOptions read_options(const Problem& p, const ConfigNode& node) {
  DpOptions o;
  const auto grid = node.optional_child("grid");
  o.grid = read_axes(p, grid, Range{2, 1e6});
  grid.finish();
  if (o.grid.empty())
    node.fail("grid", "name the state variables to grid and their point counts, e.g. {T_c: 101, T_m: 101}");
  // Default 2 steps: on the cabin at 101 x 101 within 0.0004 of hold 1 at half the time, and
  // better than longer holds (docs/dp.md); shortened to a shorter horizon; a given value must fit.
  o.hold = static_cast<int>(node.integer("hold", std::min(2, p.horizon()), Range{1, 1e8}));
  if (o.hold > p.horizon())
    node.fail("hold", fmt::format("{} steps is longer than the horizon ({} steps)", o.hold, p.horizon()));
  o.discounted = node.boolean("discounted", false);
  o.replan = node.boolean("replan", false);
  o.max_memory_gib = node.number("max_memory_gib", 12.0, Range::positive());
  const auto mode = node.choice("constants", {"episode", "grid"}, std::string("episode"));
  o.constants = mode == "grid" ? DpOptions::Constants::grid : DpOptions::Constants::episode;
  const auto cg = node.optional_child("constant_grid");
  o.constant_grid = read_axes(p, cg, Range{2, 1e6});
  cg.finish();
  for (const auto& a : o.constant_grid)
    for (const auto& g : o.grid)
      if (a.variable == g.variable)
        node.fail("constant_grid", fmt::format("'{}' is gridded already (solver.grid)", a.variable));
  if (o.constants == DpOptions::Constants::grid) {
    for (const auto& d : p.state_space().dims()) {
      const bool gridded =
          std::any_of(o.grid.begin(), o.grid.end(), [&](const auto& a) { return a.variable == d.name; });
      const bool listed = std::any_of(o.constant_grid.begin(), o.constant_grid.end(),
                                      [&](const auto& a) { return a.variable == d.name; });
      if (!gridded && !listed)
        node.fail("constant_grid",
                  fmt::format("constants: grid needs a point count for '{}' (not in solver.grid)", d.name));
    }
  } else if (!o.constant_grid.empty()) {
    node.fail("constant_grid", "is only used with constants: grid");
  }
  return o;
}

std::string options_yaml(const DpOptions& o) {
  YAML::Emitter e;
  e << YAML::BeginMap;
  e << YAML::Key << "grid" << YAML::Value << YAML::Flow << YAML::BeginMap;
  for (const auto& a : o.grid) e << YAML::Key << a.variable << YAML::Value << a.points;
  e << YAML::EndMap;
  e << YAML::Key << "hold" << YAML::Value << o.hold;
  e << YAML::Key << "discounted" << YAML::Value << o.discounted;
  e << YAML::Key << "replan" << YAML::Value << o.replan;
  if (o.max_memory_gib != 12.0) e << YAML::Key << "max_memory_gib" << YAML::Value << o.max_memory_gib;
  e << YAML::Key << "constants" << YAML::Value << (o.constants == DpOptions::Constants::grid ? "grid" : "episode");
  if (!o.constant_grid.empty()) {
    e << YAML::Key << "constant_grid" << YAML::Value << YAML::Flow << YAML::BeginMap;
    for (const auto& a : o.constant_grid) e << YAML::Key << a.variable << YAML::Value << a.points;
    e << YAML::EndMap;
  }
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

}  // namespace mdp::dp
