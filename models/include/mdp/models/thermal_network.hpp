#pragma once
/// @file
/// Lumped-parameter (RC) thermal network with HVAC supply ports, and an exact
/// zero-order-hold discretisation of it.
///
/// This header deliberately includes neither Eigen nor Boost; both are used only
/// inside models/src/thermal_network.cpp.

#include <cstddef>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace mdp::models {

/// Thermophysical constants of the supply air.
struct AirProperties {
  double density = 1.2;           ///< rho, kg/m^3
  double specific_heat = 1005.0;  ///< c_p, J/(kg K)

  /// Fan "current" I_fan = rho c_p v / 1000 in W/K for a volumetric flow v in l/s.
  [[nodiscard]] double fan_conductance(double flow_lps) const noexcept {
    return density * specific_heat * flow_lps / 1000.0;
  }
};

enum class NodeKind {
  Dynamic,   ///< has a heat capacity; its temperature is a state variable
  Boundary,  ///< temperature imposed per step as an input (e.g. ambient air)
};

struct NodeSpec {
  std::string name;
  NodeKind kind = NodeKind::Dynamic;
  double capacity = 0.0;  ///< C in J/K; must be > 0 for dynamic nodes, ignored for boundary nodes
};

/// Thermal conductance G = 1/R (W/K) between two nodes. Parallel edges add up.
struct ConductanceSpec {
  std::string node_a;
  std::string node_b;
  double conductance = 0.0;
};

/// Constant heat input (W, may be negative) into a dynamic node. Several add up.
struct HeatSourceSpec {
  std::string node;
  double power = 0.0;
};

/// An HVAC supply port: a mixing chamber plus heat pump that blows air at the
/// commanded vent temperature T_i into a dynamic node.
///
/// The chamber mixes recirculated air taken from `return_node` (default: `node`)
/// with fresh air from `fresh_node` (default: the only boundary node, if there is
/// exactly one); the fresh-air fraction is (1 - A_r).
struct SupplyPortSpec {
  std::string name;
  std::string node;         ///< dynamic node the air is blown into
  std::string fresh_node;   ///< source of fresh air (any node, typically a boundary node)
  std::string return_node;  ///< source of recirculated air (any node); empty = `node`
};

/// Value-type description of a network; validated by the ThermalNetwork constructor.
/// State ordering: dynamic nodes in the order they appear in `nodes`; boundary
/// inputs likewise; ports in the order of `ports`.
struct ThermalNetworkSpec {
  std::vector<NodeSpec> nodes;
  std::vector<ConductanceSpec> conductances;
  std::vector<HeatSourceSpec> heat_sources;
  std::vector<SupplyPortSpec> ports;
  AirProperties air;

  ThermalNetworkSpec& add_dynamic_node(std::string name, double capacity);
  ThermalNetworkSpec& add_boundary_node(std::string name);
  ThermalNetworkSpec& add_conductance(std::string node_a, std::string node_b, double conductance);
  ThermalNetworkSpec& add_heat_source(std::string node, double power);
  ThermalNetworkSpec& add_port(std::string name, std::string node, std::string fresh_node,
                               std::string return_node = {});
};

/// Per-step command of one supply port.
struct PortInput {
  double flow = 0.0;              ///< v, volumetric flow in l/s (>= 0)
  double vent_temperature = 0.0;  ///< T_i, supply (vent) temperature in degC
  double recirculation = 0.0;     ///< A_r in [0,1]; fresh-air fraction is 1 - A_r
};

/// Non-owning view of the exogenous inputs u held over a step.
struct Inputs {
  std::span<const double> boundary_temperatures;  ///< one per boundary node, degC
  std::span<const PortInput> ports;               ///< one per port
};

/// Small dense row-major matrix returned by the analysis functions.
struct Matrix {
  std::size_t rows = 0;
  std::size_t cols = 0;
  std::vector<double> data;  ///< row-major, rows*cols

  Matrix() = default;
  Matrix(std::size_t r, std::size_t c) : rows(r), cols(c), data(r * c, 0.0) {}
  [[nodiscard]] double operator()(std::size_t r, std::size_t c) const { return data[r * cols + c]; }
  double& operator()(std::size_t r, std::size_t c) { return data[r * cols + c]; }
};

/// Lumped RC thermal network (immutable after construction; cheap to copy, the
/// data are shared).
///
/// With x the dynamic node temperatures it implements, for every dynamic node i,
///
///   C_i dx_i/dt = sum_j G_ij (T_j - x_i) + Q_i + sum_{p into i} I_p (T_i,p - x_i),
///
/// where T_j is a dynamic or boundary temperature, Q_i the fixed sources and
/// I_p = rho c_p v_p / 1000 the fan conductance of port p (paper eq. hb_c). In matrix
/// form dx/dt = A(v) x + b(u): A depends on the port flows only, b on boundary
/// temperatures, flows and vent temperatures. The heat pump of port p delivers
/// (mixing-chamber balance, paper eq. hb_x with T_x = T_i)
///
///   Q_h,p = I_p (T_i,p - T_ret) - (1 - A_r,p) I_p (T_fresh - T_ret).
///
/// Construction validates the spec and throws mdp::Error naming the
/// offending node/edge/port: empty or duplicate names, unknown nodes, C <= 0,
/// negative or non-finite conductances, self loops, edges between two boundary
/// nodes, sources or ports on boundary nodes, no boundary node, and any dynamic
/// node without a conductance path (G > 0) to a boundary node.
class ThermalNetwork {
 public:
  explicit ThermalNetwork(ThermalNetworkSpec spec);

  [[nodiscard]] const ThermalNetworkSpec& spec() const noexcept;
  [[nodiscard]] const AirProperties& air() const noexcept;

  [[nodiscard]] std::size_t dynamic_node_count() const noexcept;
  [[nodiscard]] std::size_t boundary_node_count() const noexcept;
  [[nodiscard]] std::size_t port_count() const noexcept;

  /// Index lookups; the throwing versions throw mdp::Error.
  [[nodiscard]] std::optional<std::size_t> find_dynamic_index(std::string_view name) const;
  [[nodiscard]] std::optional<std::size_t> find_boundary_index(std::string_view name) const;
  [[nodiscard]] std::optional<std::size_t> find_port_index(std::string_view name) const;
  [[nodiscard]] std::size_t dynamic_index(std::string_view name) const;
  [[nodiscard]] std::size_t boundary_index(std::string_view name) const;
  [[nodiscard]] std::size_t port_index(std::string_view name) const;

  [[nodiscard]] const std::string& dynamic_node_name(std::size_t i) const;
  [[nodiscard]] const std::string& boundary_node_name(std::size_t j) const;
  [[nodiscard]] const std::string& port_name(std::size_t p) const;
  [[nodiscard]] double capacity(std::size_t i) const;  ///< C of dynamic node i, J/K

  /// A(v), n x n, for the port flows v (l/s, one per port, >= 0).
  [[nodiscard]] Matrix A(std::span<const double> flows) const;
  /// b(u), n, (uses the flows and vent temperatures in `u.ports`).
  [[nodiscard]] std::vector<double> b(const Inputs& u) const;
  /// Solution of A x = -b for held inputs.
  [[nodiscard]] std::vector<double> steady_state(const Inputs& u) const;
  /// Time constants -1/lambda of A(v), ascending (A is similar to a symmetric matrix,
  /// so all eigenvalues are real and negative for a validated network).
  [[nodiscard]] std::vector<double> time_constants(std::span<const double> flows) const;

  /// dx/dt evaluated edge by edge from the graph (independent of A/b assembly).
  /// Does not allocate. No size checks.
  void derivative(const double* x, const Inputs& u, double* dxdt) const noexcept;
  [[nodiscard]] std::vector<double> derivative(std::span<const double> x, const Inputs& u) const;
  /// Net heat inflow C_i dx_i/dt of each dynamic node (W). Does not allocate. No size checks.
  void net_heat_inflow(const double* x, const Inputs& u, double* q) const noexcept;

  /// Heat-pump power Q_h of port p (W, signed: > 0 heating, < 0 cooling) at state x.
  [[nodiscard]] double heat_pump_power(std::size_t port, std::span<const double> x, const Inputs& u) const;
  /// Unchecked, allocation-free variant of heat_pump_power.
  [[nodiscard]] double heat_pump_power_unchecked(std::size_t port, const double* x, const Inputs& u) const noexcept;

  /// Throws mdp::Error if sizes/values of x or u do not fit this network.
  void check_inputs(const Inputs& u) const;
  void check_state(std::span<const double> x) const;

  struct Impl;

 private:
  std::shared_ptr<const Impl> impl_;
  friend class ZohStepper;
};

/// Exact zero-order-hold discretisation of a ThermalNetwork for a fixed step dt.
///
/// For each precomputed flow vector v_k (index k) and inputs held over the step,
///
///   x(t+dt) = Ad x(t) + Gd b(u),   Ad = expm(A dt),   Gd = int_0^dt expm(A s) ds,
///
/// obtained from one exponential of the augmented matrix [[A, I, 0],[0, 0, I],[0, 0, 0]] dt
/// whose top block row is [Ad, Gd, Hd], Hd = int_0^dt int_0^s expm(A r) dr ds. Hd gives
/// the exact time integral of the state over the step, int x dt = Gd x + Hd b, from
/// which exact per-step energies follow (all heat flows are affine in x).
///
/// b(u) is affine in (boundary temperatures, vent temperatures) for fixed flows, so
/// each flow index stores one row-major block [Ad | Gd Bb | Gd Bv | Gd q] and a step is
/// a single small matvec. step() allocates nothing; x and x_next may alias.
class ZohStepper {
 public:
  /// `flow_vectors`: flow vectors (one flow per port, l/s) to precompute;
  /// duplicates are merged (use flow_index() to map a vector to its index).
  ZohStepper(ThermalNetwork network, double dt, const std::vector<std::vector<double>>& flow_vectors);

  [[nodiscard]] const ThermalNetwork& network() const noexcept { return network_; }
  [[nodiscard]] double dt() const noexcept { return dt_; }
  [[nodiscard]] std::size_t flow_count() const noexcept { return flow_count_; }
  /// The step block of flow index k: n rows of [Ad | Gd Bb | Gd Bv | Gd q], row-major with
  /// coefficient_stride() columns, for callers that inline a fixed-size matvec.
  [[nodiscard]] const double* step_coefficients(std::size_t k) const noexcept {
    return step_coef_.data() + k * n_ * stride_;
  }
  [[nodiscard]] std::size_t coefficient_stride() const noexcept { return stride_; }
  [[nodiscard]] std::span<const double> flows(std::size_t k) const;
  [[nodiscard]] std::optional<std::size_t> find_flow_index(std::span<const double> flows) const;
  [[nodiscard]] std::size_t flow_index(std::span<const double> flows) const;  ///< throws

  /// One exact step with the flows of index k. `boundary_temperatures` has one entry per
  /// boundary node, `vent_temperatures` one per port. No checks, no allocation.
  void step(std::size_t k, const double* x, const double* boundary_temperatures, const double* vent_temperatures,
            double* x_next) const noexcept;
  /// Same, taking vent temperatures from u.ports[p].vent_temperature (the flows in u
  /// are ignored: the flows of index k are used).
  void step(std::size_t k, const double* x, const Inputs& u, double* x_next) const noexcept;

  /// Exact mean state over the step, (1/dt) int_0^dt x(t) dt. No checks, no allocation.
  void mean_state(std::size_t k, const double* x, const double* boundary_temperatures, const double* vent_temperatures,
                  double* x_mean) const noexcept;
  void mean_state(std::size_t k, const double* x, const Inputs& u, double* x_mean) const noexcept;

  /// Exact heat (J) received by each dynamic node over the step (sum of the integrated
  /// conduction, source and port flows), = dt * net_heat_inflow(mean state). Equals
  /// C_i (x_next_i - x_i). The flows of index k are used. Checks u; allocates (not for
  /// the hot loop).
  void node_heat_over_step(std::size_t k, const double* x, const Inputs& u, double* heat) const;
  /// Exact heat-pump energy (J, signed) of port p over the step, = dt * Q_h(mean state)
  /// (Q_h is affine in the state). Checks u; allocates.
  [[nodiscard]] double heat_pump_energy_over_step(std::size_t k, std::size_t port, const double* x,
                                                  const Inputs& u) const;

  [[nodiscard]] Matrix Ad(std::size_t k) const;
  [[nodiscard]] Matrix Gd(std::size_t k) const;
  [[nodiscard]] Matrix Hd(std::size_t k) const;

 private:
  ThermalNetwork network_;
  double dt_ = 0.0;
  std::size_t n_ = 0, nb_ = 0, np_ = 0, flow_count_ = 0;
  std::size_t stride_ = 0;            ///< columns of a coefficient block: n + nb + np + 1
  std::vector<double> flows_;         ///< flow_count x np
  std::vector<double> step_coef_;     ///< flow_count x n x stride
  std::vector<double> mean_coef_;     ///< flow_count x n x stride
  std::vector<double> ad_, gd_, hd_;  ///< flow_count x n x n each
};

/// Classical RK4 on ThermalNetwork::derivative with `substeps` equal substeps over dt,
/// inputs held. Independent cross-check for ZohStepper.
[[nodiscard]] std::vector<double> rk4_integrate(const ThermalNetwork& network, std::span<const double> x,
                                                const Inputs& u, double dt, int substeps);

}  // namespace mdp::models
