#pragma once
// The `thermal-network` transition: an RC network declared in YAML, stepped exactly (ZOH,
// discretisation cached per distinct flow vector) or by RK4 substeps (cross-check).
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "mdp/cabin/hvac_bound.hpp"
#include "mdp/cabin/network_yaml.hpp"
#include "mdp/models/thermal_network.hpp"
#include "mdp/plugin.hpp"
#include "mdp/registry.hpp"

namespace mdp::cabin {

class ThermalNetworkTransition final : public Transition, public InfoBound {
 public:
  /// Hard limits of the allocation-free step (stack buffers).
  static constexpr std::size_t kMaxDynamic = 32, kMaxBoundary = 8, kMaxPorts = 8;
  enum class Integrator { exact, rk4 };

  ThermalNetworkTransition(const BuildContext& ctx, const ConfigNode& node);

  std::vector<std::string> info_names() const override { return info_names_; }
  void step(std::span<const double> x, std::span<const double> action, std::span<double> x_next, std::span<double> info,
            Rng& rng) const override;
  std::optional<double> max_abs_info(std::string_view info, std::size_t action) const override;

  const models::ThermalNetwork& network() const noexcept { return stepper_.network(); }
  const models::ZohStepper& stepper() const noexcept { return stepper_; }
  const BoundNetwork& binding() const noexcept { return bound_; }
  Integrator integrator() const noexcept { return integrator_; }
  /// The zoh flow index and the port flows (l/s) the action values select.
  std::size_t flow_key(std::span<const double> action) const noexcept;
  std::size_t flow_index(std::span<const double> action) const noexcept { return key_flow_[flow_key(action)]; }

 private:
  BoundNetwork bound_;
  models::ZohStepper stepper_;
  Integrator integrator_ = Integrator::exact;
  int substeps_ = 10;
  double dt_ = 1.0;
  double air_c_ = 1.206;  ///< rho c_p / 1000: W/K per l/s
  std::size_t n_ = 0, nb_ = 0, np_ = 0;
  bool identity_state_ = false;
  int kernel_ = 0;  ///< 0: ZohStepper::step, 1: inlined 2/1/1 kernel, 2: inlined 3/1/2 kernel  ///< dynamic node i is
                    ///< state variable i
  // Flow lookup: the distinct flow dimensions, their values, mixed-radix strides.
  std::vector<std::size_t> flow_dims_;
  std::vector<std::vector<double>> flow_values_;
  std::vector<std::size_t> flow_stride_;
  std::vector<std::size_t> port_flow_dim_;  ///< per port: position in flow_dims_
  std::vector<std::size_t> key_flow_;       ///< key -> zoh flow index
  std::vector<double> key_port_flow_;       ///< key x np -> flow of port p (l/s)
  std::vector<std::string> info_names_;
  std::vector<Dimension> state_dims_;
  std::vector<double> action_table_;  ///< copy of the action values (dim_count per action)
  std::size_t action_dims_ = 0;
};

}  // namespace mdp::cabin
