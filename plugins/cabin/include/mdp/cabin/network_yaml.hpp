#pragma once
// Reads a thermal network and its binding to an MDP (which state variable is which node's
// temperature, which action dimensions drive which port) from a `thermal-network` YAML node.
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "mdp/config.hpp"
#include "mdp/models/thermal_network.hpp"
#include "mdp/space.hpp"

namespace mdp::cabin {

inline constexpr std::size_t npos = std::numeric_limits<std::size_t>::max();

/// Where a node's temperature comes from: a state variable, or a fixed value (boundary only).
struct TemperatureSource {
  std::size_t state = npos;  ///< state index, or npos for a fixed temperature
  double fixed = 0.0;        ///< degC, when state == npos
  double at(const double* x) const noexcept { return state == npos ? fixed : x[state]; }
};

/// One port's binding to the action set.
struct PortBinding {
  std::string name;
  std::size_t flow_dim = npos;    ///< action dimension giving the flow (l/s)
  std::size_t vent_dim = npos;    ///< action dimension giving the vent temperature (degC)
  std::size_t recirc_dim = npos;  ///< action dimension giving A_r; npos: fixed_recirculation
  double fixed_recirculation = 1.0;
  TemperatureSource return_air;  ///< T_ret: the node recirculated air comes from
  TemperatureSource fresh_air;   ///< T_fresh: the node fresh air comes from
};

/// A network spec plus its binding, in the ThermalNetwork's orders (dynamic nodes, boundary
/// nodes, ports as declared).
struct BoundNetwork {
  models::ThermalNetworkSpec spec;
  std::vector<std::size_t> dynamic_state;   ///< state index of each dynamic node
  std::vector<TemperatureSource> boundary;  ///< one per boundary node
  std::vector<PortBinding> ports;
};

/// Parses nodes, conductances, heat_sources, ports and air from `node`; every error names the
/// file position and key (unknown node, C <= 0, both resistance and conductance, unknown state
/// variable or action dimension, ...). Validates the network (ThermalNetwork's own checks).
BoundNetwork read_network(const ConfigNode& node, const StateSpace& state, const ActionSet& actions);

}  // namespace mdp::cabin
