#pragma once
// What every hand-coded HVAC controller shares: where its inputs come from (a problem sensor and
// named state variables), how its continuous outputs become an action index (nearest allowed value
// per dimension) and how the recirculation flap is chosen. All names come from YAML, so the
// controllers are not tied to one problem file.
#include <cstddef>
#include <string>
#include <vector>

#include "mdp/config.hpp"
#include "mdp/controllers/bound_law.hpp"
#include "mdp/plugin.hpp"
#include "mdp/problem.hpp"

namespace mdp::controllers {

/// How the recirculation flap A_r is set (fresh-air fraction is 1 - A_r).
enum class Recirculation { min_power, fresh, half, full };

/// State variables a controller may read, by role.
enum class StateRole { cabin, ambient, mass };

class HvacIo {
 public:
  /// Reads the bindings `sensor`, `actions: {flow, vent, recirculation}` (defaults v_i, T_i, A_r),
  /// `state: {cabin, ambient, mass}` (defaults T_c, T_amb, T_m) and the flap rule `recirculation`. `needs` lists the
  /// state roles this controller reads (besides those the recirculation rule needs); a role whose variable is missing
  /// is an error on its key.
  HvacIo(const Problem& p, const ConfigNode& node, std::vector<StateRole> needs);

  double sensor(const Observation& o) const { return o.sensors[sensor_]; }
  double state(const Observation& o, StateRole r) const { return o.state[state_[static_cast<int>(r)]]; }

  /// Snaps flow and vent temperature to the nearest allowed values (ties to the lower value), sets
  /// the flap by the recirculation rule and returns the action index. Allocation-free.
  std::size_t action(const Observation& o, double flow, double vent);

  /// Ranges of the flow and vent dimensions (bounds for parameters).
  double flow_min() const { return flow_min_; }
  double flow_max() const { return flow_max_; }
  double vent_min() const { return vent_min_; }
  double vent_max() const { return vent_max_; }
  const std::string& sensor_name() const { return sensor_name_; }
  /// The sensor, the state variables the law and its flap rule read, and the three dimensions it drives.
  const Bindings& bindings() const { return bindings_; }

 private:
  const ActionSet* actions_ = nullptr;
  std::size_t sensor_ = 0;
  std::string sensor_name_;
  std::size_t flow_dim_ = 0, vent_dim_ = 0, flap_dim_ = 0;
  std::size_t state_[3] = {0, 0, 0};
  Recirculation rule_ = Recirculation::min_power;
  std::size_t fixed_flap_ = 0;           ///< component for fresh/half/full
  std::vector<std::size_t> components_;  ///< scratch, one per action dimension
  double flow_min_ = 0, flow_max_ = 0, vent_min_ = 0, vent_max_ = 0;
  Bindings bindings_;
};

}  // namespace mdp::controllers
