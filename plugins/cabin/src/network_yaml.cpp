// YAML -> ThermalNetworkSpec + binding. Strict: every key read with its accessor, every name
// resolved here so errors carry the position of the offending key.
#include "mdp/cabin/network_yaml.hpp"

#include <algorithm>
#include <map>
#include <stdexcept>

#include <fmt/format.h>

namespace mdp::cabin {
namespace {

std::size_t action_dim(const ConfigNode& n, const char* key, const ActionSet& actions) {
  const auto name = n.string(key);
  auto d = actions.find_dim(name);
  if (!d)
    n.fail(key, fmt::format("'{}' is not an action dimension (actions: {})", name, fmt::join(actions.names(), ", ")));
  return *d;
}

std::size_t state_var(const ConfigNode& n, const char* key, const StateSpace& state) {
  const auto name = n.string(key);
  auto i = state.find(name);
  if (!i) n.fail(key, fmt::format("'{}' is not a state variable (state: {})", name, fmt::join(state.names(), ", ")));
  return *i;
}

}  // namespace

BoundNetwork read_network(const ConfigNode& node, const StateSpace& state, const ActionSet& actions) {
  BoundNetwork out;
  auto& spec = out.spec;
  auto air = node.optional_child("air");
  spec.air.density = air.number("density", 1.2, Range::positive());
  spec.air.specific_heat = air.number("specific_heat", 1005.0, Range::positive());
  air.finish();
  const double rho_cp = spec.air.density * spec.air.specific_heat;

  // Nodes: name -> (is boundary, temperature source).
  std::map<std::string, TemperatureSource> temp_of;
  std::map<std::string, bool> is_boundary;
  std::vector<bool> state_used(state.size(), false);
  for (const auto& n : node.list("nodes")) {
    const auto name = n.string("name");
    if (name.empty()) n.fail("name", "a node needs a non-empty name");
    if (temp_of.count(name)) n.fail("name", fmt::format("duplicate node '{}'", name));
    const bool boundary = n.boolean("boundary", false);
    TemperatureSource src;
    if (boundary) {
      const bool from_state = n.has("from_state"), fixed = n.has("temperature");
      if (from_state == fixed)
        n.fail(from_state ? "temperature" : "from_state",
               "a boundary node needs exactly one of 'from_state: VAR' or 'temperature: degC'");
      if (from_state) {
        src.state = state_var(n, "from_state", state);
        if (state_used[src.state])
          n.fail("from_state", fmt::format("state variable '{}' is already bound to a node", state[src.state].name));
        state_used[src.state] = true;
      } else {
        src.fixed = n.number("temperature", Range{-273.15, 1e4});
      }
      spec.add_boundary_node(name);
      out.boundary.push_back(src);
    } else {
      const bool cap = n.has("capacity"), vol = n.has("air_volume");
      if (cap == vol)
        n.fail(cap ? "air_volume" : "capacity",
               "a dynamic node needs exactly one of 'capacity' (J/K) or 'air_volume' (m^3)");
      double c = cap ? n.number("capacity", Range::positive()) : n.number("air_volume", Range::positive()) * rho_cp;
      c *= n.number("capacity_factor", 1.0, Range::positive());
      src.state = state_var(n, "state", state);
      if (state_used[src.state])
        n.fail("state", fmt::format("state variable '{}' is already bound to a node", state[src.state].name));
      state_used[src.state] = true;
      spec.add_dynamic_node(name, c);
      out.dynamic_state.push_back(src.state);
    }
    n.finish();
    temp_of[name] = src;
    is_boundary[name] = boundary;
  }
  auto known = [&](const ConfigNode& n, const char* key, const std::string& name) {
    if (!temp_of.count(name)) {
      std::vector<std::string> names;
      for (const auto& [k, v] : temp_of) names.push_back(k);
      n.fail(key, fmt::format("unknown node '{}' (nodes: {})", name, fmt::join(names, ", ")));
    }
  };

  for (const auto& n : node.list("conductances")) {
    const auto between = n.strings("between");
    if (between.size() != 2) n.fail("between", "expected two node names: [a, b]");
    for (const auto& b : between) known(n, "between", b);
    if (between[0] == between[1]) n.fail("between", "a conductance needs two different nodes");
    if (is_boundary[between[0]] && is_boundary[between[1]])
      n.fail("between", "a conductance between two boundary nodes has no effect");
    const bool g = n.has("conductance"), r = n.has("resistance");
    if (g == r)
      n.fail(g ? "resistance" : "conductance", "give exactly one of 'conductance' (W/K) or 'resistance' (K/W)");
    const double G = g ? n.number("conductance", Range::positive()) : 1.0 / n.number("resistance", Range::positive());
    n.finish();
    spec.add_conductance(between[0], between[1], G);
  }

  if (node.has("heat_sources"))
    for (const auto& n : node.list("heat_sources", true)) {
      const auto at = n.string("node");
      known(n, "node", at);
      if (is_boundary[at])
        n.fail("node", fmt::format("'{}' is a boundary node: a heat source needs a dynamic node", at));
      n.string("name", "");
      const double q = n.number("power", Range{-1e9, 1e9});
      n.finish();
      spec.add_heat_source(at, q);
    }

  std::vector<std::string> boundary_names;
  for (const auto& ns : spec.nodes)
    if (ns.kind == models::NodeKind::Boundary) boundary_names.push_back(ns.name);
  if (node.has("ports"))
    for (const auto& n : node.list("ports", true)) {
      PortBinding pb;
      pb.name = n.string("name");
      for (const auto& q : out.ports)
        if (q.name == pb.name) n.fail("name", fmt::format("duplicate port '{}'", pb.name));
      const auto into = n.string("node");
      known(n, "node", into);
      if (is_boundary[into])
        n.fail("node", fmt::format("'{}' is a boundary node: a port blows into a dynamic node", into));
      const auto ret = n.string("return", into);
      known(n, "return", ret);
      std::string fresh;
      if (n.has("fresh")) {
        fresh = n.string("fresh");
        known(n, "fresh", fresh);
      } else if (boundary_names.size() == 1) {
        fresh = n.string("fresh", boundary_names.front());
      } else {
        n.fail("fresh", "name the fresh-air node (the network has more than one boundary node)");
      }
      pb.return_air = temp_of[ret];
      pb.fresh_air = temp_of[fresh];
      pb.flow_dim = action_dim(n, "flow", actions);
      for (double v : actions.dim(pb.flow_dim).values)
        if (!(v >= 0)) n.fail("flow", fmt::format("flow values must be >= 0 l/s (got {})", v));
      pb.vent_dim = action_dim(n, "vent_temperature", actions);
      if (n.has("recirculation") && n.has("fixed_recirculation"))
        n.fail("fixed_recirculation",
               "give at most one of 'recirculation' (action dimension) or 'fixed_recirculation'");
      if (n.has("recirculation")) {
        pb.recirc_dim = action_dim(n, "recirculation", actions);
        for (double v : actions.dim(pb.recirc_dim).values)
          if (!(v >= 0 && v <= 1))
            n.fail("recirculation", fmt::format("recirculation values must lie in [0, 1] (got {})", v));
      } else {
        pb.fixed_recirculation = n.number("fixed_recirculation", 1.0, Range::unit());
      }
      n.finish();
      spec.add_port(pb.name, into, fresh, ret);
      out.ports.push_back(pb);
    }
  try {
    models::ThermalNetwork check(spec);  // the model's own validation (connectivity, ...)
  } catch (const Error& e) {
    node.fail("nodes", fmt::format("invalid network: {}", e.what()));
  }
  return out;
}

}  // namespace mdp::cabin
