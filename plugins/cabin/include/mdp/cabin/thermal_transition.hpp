#pragma once
// The `thermal-network` transition: an RC network declared in YAML, stepped exactly (ZOH,
// discretisation cached per distinct flow vector) or by RK4 substeps (cross-check).
#include <algorithm>
#include <cstddef>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "mdp/box_bounds.hpp"
#include "mdp/cabin/hvac_bound.hpp"
#include "mdp/cabin/network_yaml.hpp"
#include "mdp/models/thermal_network.hpp"
#include "mdp/planning_step.hpp"
#include "mdp/plugin.hpp"
#include "mdp/registry.hpp"

namespace mdp::cabin {

class ThermalNetworkTransition final : public Transition,
                                       public InfoBound,
                                       public BoxTransition,
                                       public PlanningStepSource {
 public:
  /// Hard limits of the allocation-free step (stack buffers).
  static constexpr std::size_t kMaxDynamic = 32, kMaxBoundary = 8, kMaxPorts = 8, kMaxStates = 64;
  enum class Integrator { exact, rk4 };

  ThermalNetworkTransition(const BuildContext& ctx, const ConfigNode& node);

  std::vector<std::string> info_names() const override { return info_names_; }
  void step(std::span<const double> x, std::span<const double> action, std::span<double> x_next, std::span<double> info,
            Rng& rng) const override;
  /// step() in two halves, so a planner resolves an action once (CabinPlanningStep): what the
  /// step takes from the action values, and the step itself (x_next may be x).
  struct Drive {      // no initialisers: step() builds one per call; only the ports' entries are set
    std::size_t key;  ///< flow key (flow_key)
    double vent[kMaxPorts];
    double recirculation[kMaxPorts];
  };
  Drive drive(std::span<const double> action) const noexcept;
  void advance(const Drive& drive, std::span<const double> x, std::span<double> x_next,
               std::span<double> info) const noexcept;
  /// The RK4 branch of advance(), out of line so the exact step stays small enough to inline.
  void integrate_rk4(const double* flow, const double* vent, const double* ar, const double* tb, const double* x0,
                     double* xn) const noexcept;
  /// The fused step with a comfort-energy reward (exact integrator only); nullptr otherwise.
  std::unique_ptr<PlanningStep> planning_step(const Reward& reward, const ActionSet& actions,
                                              const OutOfBoundsRule& rule) const override;
  std::optional<double> max_abs_info(std::string_view info, std::size_t action) const override;
  /// Boxes: the step is monotone in the state (checked at build, for either integrator), so a
  /// box's two corners bound its successors under each action.
  bool bounds_boxes() const override { return box_monotone_; }
  void successor_box(std::span<const double> lo, std::span<const double> hi, std::span<double> next_lo,
                     std::span<double> next_hi) const override;
  bool may_terminate_in(std::span<const double>, std::span<const double>) const override { return false; }
  /// Logged runs: the exact (ZOH) step for any held flows and interval, whichever integrator the
  /// problem steps with (thermal_replay.cpp).
  std::unique_ptr<Replay> make_replay() const override;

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
  /// The distinct flows and vent temperatures of the action set: what successor_box tries.
  std::vector<Drive> box_drives_;
  bool box_monotone_ = false;
  void prepare_boxes(const ActionSet& actions);
};

namespace detail {
/// out = M [x; tb; vent; 1] for compile-time sizes (the paper's and the two-zone cabin).
template <std::size_t N, std::size_t NB, std::size_t NP>
inline void zoh_kernel(const double* M, const double* x, const double* tb, const double* vent, double* out) noexcept {
  constexpr std::size_t S = N + NB + NP + 1;
  double r[N];
  for (std::size_t i = 0; i < N; ++i) {
    const double* row = M + i * S;
    double acc = row[S - 1];
    for (std::size_t j = 0; j < NB; ++j) acc += row[N + j] * tb[j];
    for (std::size_t p = 0; p < NP; ++p) acc += row[N + NB + p] * vent[p];
    for (std::size_t j = 0; j < N; ++j) acc += row[j] * x[j];
    r[i] = acc;
  }
  for (std::size_t i = 0; i < N; ++i) out[i] = r[i];
}

}  // namespace detail

// Inline, so a planner's fused step (CabinPlanningStep) compiles it into its own loop.
inline void ThermalNetworkTransition::advance(const Drive& d, std::span<const double> x, std::span<double> x_next,
                                              std::span<double> info) const noexcept {
  const double* xs = x.data();
  const std::size_t key = d.key;
  const double* flow = key_port_flow_.data() + key * np_;
  const double* vent = d.vent;
  const double* ar = d.recirculation;
  double tb[kMaxBoundary];
  for (std::size_t j = 0; j < nb_; ++j) tb[j] = bound_.boundary[j].at(xs);
  // Heat-pump power at the start of the step (mixing-chamber balance, paper eq. hb_x).
  double q_total = 0.0;
  for (std::size_t p = 0; p < np_; ++p) {
    const PortBinding& pb = bound_.ports[p];
    const double I = air_c_ * flow[p];
    const double t_ret = pb.return_air.at(xs);
    const double q = I * (vent[p] - t_ret) - (1.0 - ar[p]) * I * (pb.fresh_air.at(xs) - t_ret);
    q_total += q;
    if (np_ > 1) info[1 + p] = q;
  }
  info[0] = q_total;

  if (x_next.data() != xs) std::copy(x.begin(), x.end(), x_next.begin());
  double xd[kMaxDynamic], xn[kMaxDynamic];
  const double* x0 = xs;
  if (!identity_state_) {
    for (std::size_t i = 0; i < n_; ++i) xd[i] = xs[bound_.dynamic_state[i]];
    x0 = xd;
  }
  if (integrator_ == Integrator::exact) {
    const std::size_t k = key_flow_[key];
    if (kernel_ == 1)
      detail::zoh_kernel<2, 1, 1>(stepper_.step_coefficients(k), x0, tb, vent, xn);
    else if (kernel_ == 2)
      detail::zoh_kernel<3, 1, 2>(stepper_.step_coefficients(k), x0, tb, vent, xn);
    else
      stepper_.step(k, x0, tb, vent, xn);
  } else {
    integrate_rk4(flow, vent, ar, tb, x0, xn);
  }
  for (std::size_t i = 0; i < n_; ++i) x_next[bound_.dynamic_state[i]] = xn[i];
}

}  // namespace mdp::cabin
