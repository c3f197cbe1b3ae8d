#include "mdp/models/thermal_network.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <sstream>
#include <utility>

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/connected_components.hpp>
#include <boost/graph/filtered_graph.hpp>

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>

#include "mdp/error.hpp"

namespace mdp::models {

namespace {

template <class... Args>
[[noreturn]] void fail(const Args&... args) {
  std::ostringstream os;
  os << "ThermalNetwork: ";
  (os << ... << args);
  throw Error(os.str());
}

struct VertexProp {
  std::string name;
  NodeKind kind = NodeKind::Dynamic;
  double capacity = 0.0;
  std::size_t index = 0;  // index among dynamic or among boundary nodes
};

struct EdgeProp {
  double conductance = 0.0;
};

using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::undirectedS, VertexProp, EdgeProp>;
using Vertex = boost::graph_traits<Graph>::vertex_descriptor;

/// A temperature source: a dynamic state or a boundary input.
struct NodeRef {
  bool boundary = false;
  std::size_t index = 0;
  [[nodiscard]] double temperature(const double* x, const Inputs& u) const noexcept {
    return boundary ? u.boundary_temperatures[index] : x[index];
  }
};

struct PortData {
  std::size_t node = 0;  // dynamic index
  NodeRef ret;
  NodeRef fresh;
};

struct PositiveConductance {
  const Graph* g = nullptr;
  bool operator()(const boost::graph_traits<Graph>::edge_descriptor& e) const { return (*g)[e].conductance > 0.0; }
};

using NameMap = std::map<std::string, std::size_t, std::less<>>;

std::optional<std::size_t> lookup(const NameMap& m, std::string_view name) {
  const auto it = m.find(name);
  if (it == m.end()) return std::nullopt;
  return it->second;
}

bool finite(double v) { return std::isfinite(v); }

}  // namespace

// ---------------------------------------------------------------------------------------------
// Spec builders

ThermalNetworkSpec& ThermalNetworkSpec::add_dynamic_node(std::string name, double capacity) {
  nodes.push_back(NodeSpec{std::move(name), NodeKind::Dynamic, capacity});
  return *this;
}
ThermalNetworkSpec& ThermalNetworkSpec::add_boundary_node(std::string name) {
  nodes.push_back(NodeSpec{std::move(name), NodeKind::Boundary, 0.0});
  return *this;
}
ThermalNetworkSpec& ThermalNetworkSpec::add_conductance(std::string node_a, std::string node_b, double conductance) {
  conductances.push_back(ConductanceSpec{std::move(node_a), std::move(node_b), conductance});
  return *this;
}
ThermalNetworkSpec& ThermalNetworkSpec::add_heat_source(std::string node, double power) {
  heat_sources.push_back(HeatSourceSpec{std::move(node), power});
  return *this;
}
ThermalNetworkSpec& ThermalNetworkSpec::add_port(std::string name, std::string node, std::string fresh_node,
                                                 std::string return_node) {
  ports.push_back(SupplyPortSpec{std::move(name), std::move(node), std::move(fresh_node), std::move(return_node)});
  return *this;
}

// ---------------------------------------------------------------------------------------------
// Impl

struct ThermalNetwork::Impl {
  ThermalNetworkSpec spec;
  Graph graph;
  NameMap vertex_by_name, dyn_by_name, bnd_by_name, port_by_name;
  std::vector<std::string> dyn_names, bnd_names, port_names;
  std::vector<double> capacity, inv_capacity, source;  // per dynamic node
  std::vector<PortData> ports;
  Eigen::MatrixXd K;   // n x n: K_ii = sum of conductances at i, K_ij = -G_ij (dynamic j)
  Eigen::MatrixXd Bb;  // n x nb: conductance from dynamic i to boundary j

  [[nodiscard]] std::size_t n() const { return dyn_names.size(); }
  [[nodiscard]] std::size_t nb() const { return bnd_names.size(); }
  [[nodiscard]] std::size_t np() const { return port_names.size(); }

  [[nodiscard]] NodeRef ref(Vertex v) const {
    const auto& p = graph[v];
    return NodeRef{p.kind == NodeKind::Boundary, p.index};
  }

  /// K + diag(sum of fan conductances per node), in W/K.
  [[nodiscard]] Eigen::MatrixXd loss_matrix(std::span<const double> flows) const {
    Eigen::MatrixXd L = K;
    for (std::size_t p = 0; p < np(); ++p) {
      const auto i = static_cast<Eigen::Index>(ports[p].node);
      L(i, i) += spec.air.fan_conductance(flows[p]);
    }
    return L;
  }

  void check_flows(std::span<const double> flows) const {
    if (flows.size() != np()) fail("expected ", np(), " port flows, got ", flows.size());
    for (std::size_t p = 0; p < np(); ++p)
      if (!finite(flows[p]) || flows[p] < 0.0)
        fail("port '", port_names[p], "': flow must be finite and >= 0 (got ", flows[p], ")");
  }

  double heat_pump_power(std::size_t p, double flow, double vent, double recirculation, const double* x,
                         const Inputs& u) const noexcept {
    const PortData& pd = ports[p];
    const double I = spec.air.fan_conductance(flow);
    const double t_ret = pd.ret.temperature(x, u);
    const double t_fresh = pd.fresh.temperature(x, u);
    const double I_in = (1.0 - recirculation) * I;
    return I * (vent - t_ret) - I_in * (t_fresh - t_ret);
  }
};

ThermalNetwork::ThermalNetwork(ThermalNetworkSpec spec_in) {
  auto impl = std::make_shared<Impl>();
  impl->spec = std::move(spec_in);
  const ThermalNetworkSpec& spec = impl->spec;
  Graph& g = impl->graph;

  if (!finite(spec.air.density) || spec.air.density <= 0.0)
    fail("air density must be > 0 (got ", spec.air.density, ")");
  if (!finite(spec.air.specific_heat) || spec.air.specific_heat <= 0.0)
    fail("air specific heat must be > 0 (got ", spec.air.specific_heat, ")");

  // Nodes -> vertices.
  for (const NodeSpec& ns : spec.nodes) {
    if (ns.name.empty()) fail("node with empty name");
    if (impl->vertex_by_name.count(ns.name) != 0) fail("duplicate node name '", ns.name, "'");
    VertexProp vp{ns.name, ns.kind, ns.capacity, 0};
    if (ns.kind == NodeKind::Dynamic) {
      if (!finite(ns.capacity) || ns.capacity <= 0.0)
        fail("node '", ns.name, "': heat capacity must be finite and > 0 (got ", ns.capacity, ")");
      vp.index = impl->dyn_names.size();
      impl->dyn_by_name.emplace(ns.name, vp.index);
      impl->dyn_names.push_back(ns.name);
      impl->capacity.push_back(ns.capacity);
      impl->inv_capacity.push_back(1.0 / ns.capacity);
    } else {
      vp.index = impl->bnd_names.size();
      impl->bnd_by_name.emplace(ns.name, vp.index);
      impl->bnd_names.push_back(ns.name);
    }
    const Vertex v = boost::add_vertex(vp, g);
    impl->vertex_by_name.emplace(ns.name, v);
  }
  const std::size_t n = impl->n();
  const std::size_t nb = impl->nb();
  if (n == 0) fail("network has no dynamic node");
  if (nb == 0) fail("network has no boundary node (steady state would be singular)");

  auto vertex_of = [&](const std::string& name, const std::string& what) -> Vertex {
    const auto v = lookup(impl->vertex_by_name, name);
    if (!v) fail(what, ": unknown node '", name, "'");
    return *v;
  };

  // Conductances -> edges.
  impl->K = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  impl->Bb = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(nb));
  for (const ConductanceSpec& cs : spec.conductances) {
    const std::string what = "conductance '" + cs.node_a + "' -- '" + cs.node_b + "'";
    const Vertex a = vertex_of(cs.node_a, what);
    const Vertex b = vertex_of(cs.node_b, what);
    if (a == b) fail(what, ": self loop");
    if (!finite(cs.conductance) || cs.conductance < 0.0)
      fail(what, ": conductance must be finite and >= 0 (got ", cs.conductance, ")");
    if (g[a].kind == NodeKind::Boundary && g[b].kind == NodeKind::Boundary)
      fail(what, ": connects two boundary nodes (has no effect on the state)");
    boost::add_edge(a, b, EdgeProp{cs.conductance}, g);
  }

  // Assemble K and Bb from the graph.
  for (auto [it, end] = boost::edges(g); it != end; ++it) {
    const double G = g[*it].conductance;
    const NodeRef ra = impl->ref(boost::source(*it, g));
    const NodeRef rb = impl->ref(boost::target(*it, g));
    auto couple = [&](const NodeRef& self, const NodeRef& other) {
      if (self.boundary) return;
      const auto i = static_cast<Eigen::Index>(self.index);
      const auto j = static_cast<Eigen::Index>(other.index);
      impl->K(i, i) += G;
      if (other.boundary)
        impl->Bb(i, j) += G;
      else
        impl->K(i, j) -= G;
    };
    couple(ra, rb);
    couple(rb, ra);
  }

  // Sources.
  impl->source.assign(n, 0.0);
  for (const HeatSourceSpec& hs : spec.heat_sources) {
    const std::string what = "heat source on '" + hs.node + "'";
    const Vertex v = vertex_of(hs.node, what);
    if (g[v].kind != NodeKind::Dynamic) fail(what, ": node is a boundary node");
    if (!finite(hs.power)) fail(what, ": power must be finite");
    impl->source[g[v].index] += hs.power;
  }

  // Ports.
  for (const SupplyPortSpec& ps : spec.ports) {
    if (ps.name.empty()) fail("supply port with empty name");
    const std::string what = "port '" + ps.name + "'";
    if (impl->port_by_name.count(ps.name) != 0) fail("duplicate port name '", ps.name, "'");
    const Vertex v = vertex_of(ps.node, what);
    if (g[v].kind != NodeKind::Dynamic) fail(what, ": supply node '", ps.node, "' is a boundary node");
    PortData pd;
    pd.node = g[v].index;
    pd.ret = impl->ref(ps.return_node.empty() ? v : vertex_of(ps.return_node, what));
    if (ps.fresh_node.empty()) {
      if (nb != 1) fail(what, ": fresh_node must be given when there is not exactly one boundary node");
      pd.fresh = NodeRef{true, 0};
    } else {
      pd.fresh = impl->ref(vertex_of(ps.fresh_node, what));
    }
    impl->port_by_name.emplace(ps.name, impl->port_names.size());
    impl->port_names.push_back(ps.name);
    impl->ports.push_back(pd);
  }

  // Every dynamic node needs a path of positive conductances to a boundary node.
  {
    const boost::filtered_graph<Graph, PositiveConductance> fg(g, PositiveConductance{&g});
    std::vector<std::size_t> comp(boost::num_vertices(g));
    const std::size_t ncomp = boost::connected_components(fg, comp.data());
    std::vector<bool> grounded(ncomp, false);
    for (auto [it, end] = boost::vertices(g); it != end; ++it)
      if (g[*it].kind == NodeKind::Boundary) grounded[comp[*it]] = true;
    for (auto [it, end] = boost::vertices(g); it != end; ++it)
      if (g[*it].kind == NodeKind::Dynamic && !grounded[comp[*it]])
        fail("dynamic node '", g[*it].name,
             "' has no path of positive conductances to a boundary node (singular steady state)");
  }

  impl_ = std::move(impl);
}

const ThermalNetworkSpec& ThermalNetwork::spec() const noexcept { return impl_->spec; }
const AirProperties& ThermalNetwork::air() const noexcept { return impl_->spec.air; }
std::size_t ThermalNetwork::dynamic_node_count() const noexcept { return impl_->n(); }
std::size_t ThermalNetwork::boundary_node_count() const noexcept { return impl_->nb(); }
std::size_t ThermalNetwork::port_count() const noexcept { return impl_->np(); }

std::optional<std::size_t> ThermalNetwork::find_dynamic_index(std::string_view name) const {
  return lookup(impl_->dyn_by_name, name);
}
std::optional<std::size_t> ThermalNetwork::find_boundary_index(std::string_view name) const {
  return lookup(impl_->bnd_by_name, name);
}
std::optional<std::size_t> ThermalNetwork::find_port_index(std::string_view name) const {
  return lookup(impl_->port_by_name, name);
}
std::size_t ThermalNetwork::dynamic_index(std::string_view name) const {
  if (auto i = find_dynamic_index(name)) return *i;
  fail("no dynamic node named '", name, "'");
}
std::size_t ThermalNetwork::boundary_index(std::string_view name) const {
  if (auto i = find_boundary_index(name)) return *i;
  fail("no boundary node named '", name, "'");
}
std::size_t ThermalNetwork::port_index(std::string_view name) const {
  if (auto i = find_port_index(name)) return *i;
  fail("no port named '", name, "'");
}
namespace {
/// v[i], or an Error naming what was asked for (instead of std::vector::at's std::out_of_range).
template <class V>
const auto& checked(const V& v, std::size_t i, const char* what) {
  if (i >= v.size()) fail("no ", what, " ", i, " (there are ", v.size(), ")");
  return v[i];
}
}  // namespace
const std::string& ThermalNetwork::dynamic_node_name(std::size_t i) const {
  return checked(impl_->dyn_names, i, "dynamic node");
}
const std::string& ThermalNetwork::boundary_node_name(std::size_t j) const {
  return checked(impl_->bnd_names, j, "boundary node");
}
const std::string& ThermalNetwork::port_name(std::size_t p) const { return checked(impl_->port_names, p, "port"); }
double ThermalNetwork::capacity(std::size_t i) const { return checked(impl_->capacity, i, "dynamic node"); }

void ThermalNetwork::check_inputs(const Inputs& u) const {
  const Impl& m = *impl_;
  if (u.boundary_temperatures.size() != m.nb())
    fail("expected ", m.nb(), " boundary temperatures, got ", u.boundary_temperatures.size());
  for (std::size_t j = 0; j < m.nb(); ++j)
    if (!finite(u.boundary_temperatures[j])) fail("boundary temperature of '", m.bnd_names[j], "' is not finite");
  if (u.ports.size() != m.np()) fail("expected ", m.np(), " port inputs, got ", u.ports.size());
  for (std::size_t p = 0; p < m.np(); ++p) {
    const PortInput& pi = u.ports[p];
    if (!finite(pi.flow) || pi.flow < 0.0)
      fail("port '", m.port_names[p], "': flow must be finite and >= 0 (got ", pi.flow, ")");
    if (!finite(pi.vent_temperature)) fail("port '", m.port_names[p], "': vent temperature is not finite");
    if (!(pi.recirculation >= 0.0 && pi.recirculation <= 1.0))
      fail("port '", m.port_names[p], "': recirculation must be in [0,1] (got ", pi.recirculation, ")");
  }
}

void ThermalNetwork::check_state(std::span<const double> x) const {
  if (x.size() != impl_->n()) fail("expected state of size ", impl_->n(), ", got ", x.size());
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!finite(x[i])) fail("temperature of node '", impl_->dyn_names[i], "' is not finite");
}

Matrix ThermalNetwork::A(std::span<const double> flows) const {
  const Impl& m = *impl_;
  m.check_flows(flows);
  const Eigen::VectorXd cinv =
      Eigen::Map<const Eigen::VectorXd>(m.inv_capacity.data(), static_cast<Eigen::Index>(m.n()));
  const Eigen::MatrixXd a = -(cinv.asDiagonal() * m.loss_matrix(flows));
  Matrix out(m.n(), m.n());
  Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(out.data.data(), a.rows(),
                                                                                     a.cols()) = a;
  return out;
}

namespace {
Eigen::VectorXd assemble_b(const ThermalNetwork::Impl& m, const Inputs& u) {
  const auto n = static_cast<Eigen::Index>(m.n());
  Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(m.source.data(), n);
  q += m.Bb * Eigen::Map<const Eigen::VectorXd>(u.boundary_temperatures.data(), static_cast<Eigen::Index>(m.nb()));
  for (std::size_t p = 0; p < m.np(); ++p)
    q(static_cast<Eigen::Index>(m.ports[p].node)) +=
        m.spec.air.fan_conductance(u.ports[p].flow) * u.ports[p].vent_temperature;
  return q.cwiseProduct(Eigen::Map<const Eigen::VectorXd>(m.inv_capacity.data(), n));
}
}  // namespace

std::vector<double> ThermalNetwork::b(const Inputs& u) const {
  check_inputs(u);
  const Eigen::VectorXd bv = assemble_b(*impl_, u);
  return {bv.data(), bv.data() + bv.size()};
}

std::vector<double> ThermalNetwork::steady_state(const Inputs& u) const {
  check_inputs(u);
  const Impl& m = *impl_;
  std::vector<double> flows(m.np());
  for (std::size_t p = 0; p < m.np(); ++p) flows[p] = u.ports[p].flow;
  // A x = -b  <=>  L x = C b  with L = -C A symmetric positive definite.
  const Eigen::MatrixXd L = m.loss_matrix(flows);
  const auto n = static_cast<Eigen::Index>(m.n());
  const Eigen::VectorXd rhs = assemble_b(m, u).cwiseProduct(Eigen::Map<const Eigen::VectorXd>(m.capacity.data(), n));
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(L);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) fail("steady state: singular system");
  const Eigen::VectorXd x = ldlt.solve(rhs);
  return {x.data(), x.data() + x.size()};
}

std::vector<double> ThermalNetwork::time_constants(std::span<const double> flows) const {
  const Impl& m = *impl_;
  m.check_flows(flows);
  const auto n = static_cast<Eigen::Index>(m.n());
  const Eigen::VectorXd s = Eigen::Map<const Eigen::VectorXd>(m.inv_capacity.data(), n).cwiseSqrt();
  // A = -C^-1 L is similar to -C^-1/2 L C^-1/2 (symmetric).
  const Eigen::MatrixXd S = s.asDiagonal() * m.loss_matrix(flows) * s.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(S, Eigen::EigenvaluesOnly);
  std::vector<double> tau(m.n());
  for (Eigen::Index i = 0; i < n; ++i) tau[static_cast<std::size_t>(i)] = 1.0 / es.eigenvalues()(i);
  std::sort(tau.begin(), tau.end());
  return tau;
}

void ThermalNetwork::net_heat_inflow(const double* x, const Inputs& u, double* q) const noexcept {
  const Impl& m = *impl_;
  const Graph& g = m.graph;
  for (std::size_t i = 0; i < m.n(); ++i) q[i] = m.source[i];
  for (auto [it, end] = boost::edges(g); it != end; ++it) {
    const NodeRef a = m.ref(boost::source(*it, g));
    const NodeRef b = m.ref(boost::target(*it, g));
    const double flow_ab = g[*it].conductance * (a.temperature(x, u) - b.temperature(x, u));
    if (!a.boundary) q[a.index] -= flow_ab;
    if (!b.boundary) q[b.index] += flow_ab;
  }
  for (std::size_t p = 0; p < m.np(); ++p) {
    const std::size_t i = m.ports[p].node;
    q[i] += m.spec.air.fan_conductance(u.ports[p].flow) * (u.ports[p].vent_temperature - x[i]);
  }
}

void ThermalNetwork::derivative(const double* x, const Inputs& u, double* dxdt) const noexcept {
  net_heat_inflow(x, u, dxdt);
  for (std::size_t i = 0; i < impl_->n(); ++i) dxdt[i] *= impl_->inv_capacity[i];
}

std::vector<double> ThermalNetwork::derivative(std::span<const double> x, const Inputs& u) const {
  check_state(x);
  check_inputs(u);
  std::vector<double> d(impl_->n());
  derivative(x.data(), u, d.data());
  return d;
}

double ThermalNetwork::heat_pump_power(std::size_t port, std::span<const double> x, const Inputs& u) const {
  if (port >= impl_->np()) fail("port index ", port, " out of range (", impl_->np(), " ports)");
  check_state(x);
  check_inputs(u);
  return heat_pump_power_unchecked(port, x.data(), u);
}

double ThermalNetwork::heat_pump_power_unchecked(std::size_t port, const double* x, const Inputs& u) const noexcept {
  const PortInput& pi = u.ports[port];
  return impl_->heat_pump_power(port, pi.flow, pi.vent_temperature, pi.recirculation, x, u);
}

// ---------------------------------------------------------------------------------------------
// ZohStepper

ZohStepper::ZohStepper(ThermalNetwork network, double dt, const std::vector<std::vector<double>>& flow_vectors)
    : network_(std::move(network)), dt_(dt) {
  const ThermalNetwork::Impl& m = *network_.impl_;
  if (!finite(dt) || dt <= 0.0) fail("ZohStepper: dt must be finite and > 0 (got ", dt, ")");
  if (flow_vectors.empty()) fail("ZohStepper: at least one flow vector is required");
  n_ = m.n();
  nb_ = m.nb();
  np_ = m.np();
  stride_ = n_ + nb_ + np_ + 1;

  std::vector<std::vector<double>> distinct;
  for (const auto& f : flow_vectors) {
    m.check_flows(f);
    if (std::find(distinct.begin(), distinct.end(), f) == distinct.end()) distinct.push_back(f);
  }
  flow_count_ = distinct.size();

  const auto n = static_cast<Eigen::Index>(n_);
  const Eigen::VectorXd cinv = Eigen::Map<const Eigen::VectorXd>(m.inv_capacity.data(), n);
  const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(m.source.data(), n).cwiseProduct(cinv);
  const Eigen::MatrixXd Bb = cinv.asDiagonal() * m.Bb;

  using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  flows_.reserve(flow_count_ * np_);
  step_coef_.resize(flow_count_ * n_ * stride_);
  mean_coef_.resize(flow_count_ * n_ * stride_);
  ad_.resize(flow_count_ * n_ * n_);
  gd_.resize(flow_count_ * n_ * n_);
  hd_.resize(flow_count_ * n_ * n_);

  for (std::size_t k = 0; k < flow_count_; ++k) {
    const auto& f = distinct[k];
    flows_.insert(flows_.end(), f.begin(), f.end());
    const Eigen::MatrixXd A = -(cinv.asDiagonal() * m.loss_matrix(f));
    Eigen::MatrixXd Bv = Eigen::MatrixXd::Zero(n, static_cast<Eigen::Index>(np_));
    for (std::size_t p = 0; p < np_; ++p)
      Bv(static_cast<Eigen::Index>(m.ports[p].node), static_cast<Eigen::Index>(p)) =
          m.spec.air.fan_conductance(f[p]) * cinv(static_cast<Eigen::Index>(m.ports[p].node));

    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(3 * n, 3 * n);
    M.block(0, 0, n, n) = A * dt;
    M.block(0, n, n, n) = Eigen::MatrixXd::Identity(n, n) * dt;
    M.block(n, 2 * n, n, n) = Eigen::MatrixXd::Identity(n, n) * dt;
    const Eigen::MatrixXd E = M.exp();
    const Eigen::MatrixXd Ad = E.block(0, 0, n, n);
    const Eigen::MatrixXd Gd = E.block(0, n, n, n);
    const Eigen::MatrixXd Hd = E.block(0, 2 * n, n, n);

    const auto cols = static_cast<Eigen::Index>(stride_);
    RowMat S(n, cols), Mn(n, cols);
    S << Ad, Gd * Bb, Gd * Bv, Gd * q;
    Mn << Gd, Hd * Bb, Hd * Bv, Hd * q;
    Mn /= dt;
    std::copy(S.data(), S.data() + S.size(), step_coef_.begin() + static_cast<std::ptrdiff_t>(k * n_ * stride_));
    std::copy(Mn.data(), Mn.data() + Mn.size(), mean_coef_.begin() + static_cast<std::ptrdiff_t>(k * n_ * stride_));
    const RowMat ad = Ad, gd = Gd, hd = Hd;
    const auto off = static_cast<std::ptrdiff_t>(k * n_ * n_);
    std::copy(ad.data(), ad.data() + ad.size(), ad_.begin() + off);
    std::copy(gd.data(), gd.data() + gd.size(), gd_.begin() + off);
    std::copy(hd.data(), hd.data() + hd.size(), hd_.begin() + off);
  }
}

std::span<const double> ZohStepper::flows(std::size_t k) const {
  if (k >= flow_count_) fail("ZohStepper: flow index ", k, " out of range (", flow_count_, ")");
  return {flows_.data() + k * np_, np_};
}

std::optional<std::size_t> ZohStepper::find_flow_index(std::span<const double> f) const {
  if (f.size() != np_) return std::nullopt;
  for (std::size_t k = 0; k < flow_count_; ++k)
    if (std::equal(f.begin(), f.end(), flows_.begin() + static_cast<std::ptrdiff_t>(k * np_))) return k;
  return std::nullopt;
}

std::size_t ZohStepper::flow_index(std::span<const double> f) const {
  if (auto k = find_flow_index(f)) return *k;
  fail("ZohStepper: flow vector was not precomputed");
}

namespace {

constexpr std::size_t kRuntime = ~std::size_t{0};

/// out = M [x; tb; vent; 1] for an N x (N + nb + np + 1) row-major block. NB / NP are the
/// boundary and port counts when known at compile time, kRuntime otherwise.
template <std::size_t N, std::size_t NB, std::size_t NP, class Vent>
inline void apply_fixed(const double* M, std::size_t nb_rt, std::size_t np_rt, const double* x, const double* tb,
                        const Vent& vent, double* out) noexcept {
  const std::size_t nb = NB == kRuntime ? nb_rt : NB;
  const std::size_t np = NP == kRuntime ? np_rt : NP;
  const std::size_t stride = N + nb + np + 1;
  // The exogenous part is summed first and the state part as a separate (pairwise) sum,
  // keeping the x -> x_next dependency chain short for closed-loop stepping.
  double r[N];
  for (std::size_t i = 0; i < N; ++i) {
    const double* row = M + i * stride;
    double ex = row[stride - 1];
    const double* rb = row + N;
    for (std::size_t j = 0; j < nb; ++j) ex += rb[j] * tb[j];
    const double* rv = rb + nb;
    for (std::size_t p = 0; p < np; ++p) ex += rv[p] * vent(p);
    double sx;
    if constexpr (N == 1) {
      sx = row[0] * x[0];
    } else if constexpr (N == 2) {
      sx = row[0] * x[0] + row[1] * x[1];
    } else if constexpr (N == 3) {
      sx = (row[0] * x[0] + row[1] * x[1]) + row[2] * x[2];
    } else {
      sx = (row[0] * x[0] + row[1] * x[1]) + (row[2] * x[2] + row[3] * x[3]);
      for (std::size_t j = 4; j < N; ++j) sx += row[j] * x[j];
    }
    r[i] = ex + sx;
  }
  for (std::size_t i = 0; i < N; ++i) out[i] = r[i];
}

template <class Vent>
inline void apply_generic(const double* M, std::size_t n, std::size_t stride, std::size_t nb, std::size_t np,
                          const double* x, const double* tb, const Vent& vent, double* out) noexcept {
  constexpr std::size_t kStack = 64;
  double stack[kStack];
  thread_local std::vector<double> heap;  // only for n > 64
  double* r = stack;
  if (n > kStack) {
    if (heap.size() < n) heap.resize(n);
    r = heap.data();
  }
  for (std::size_t i = 0; i < n; ++i) {
    const double* row = M + i * stride;
    double acc = row[stride - 1];
    for (std::size_t j = 0; j < n; ++j) acc += row[j] * x[j];
    const double* rb = row + n;
    for (std::size_t j = 0; j < nb; ++j) acc += rb[j] * tb[j];
    const double* rv = rb + nb;
    for (std::size_t p = 0; p < np; ++p) acc += rv[p] * vent(p);
    r[i] = acc;
  }
  std::copy(r, r + n, out);
}

template <class Vent>
inline void apply(const double* M, std::size_t n, std::size_t stride, std::size_t nb, std::size_t np, const double* x,
                  const double* tb, const Vent& vent, double* out) noexcept {
  // Fully unrolled fast paths for the paper cabin (2 states, 1 boundary, 1 port) and the
  // two-zone cabin (3 states, 1 boundary, 2 ports).
  if (n == 2 && nb == 1 && np == 1) return apply_fixed<2, 1, 1>(M, nb, np, x, tb, vent, out);
  if (n == 3 && nb == 1 && np == 2) return apply_fixed<3, 1, 2>(M, nb, np, x, tb, vent, out);
  switch (n) {
    case 1:
      return apply_fixed<1, kRuntime, kRuntime>(M, nb, np, x, tb, vent, out);
    case 2:
      return apply_fixed<2, kRuntime, kRuntime>(M, nb, np, x, tb, vent, out);
    case 3:
      return apply_fixed<3, kRuntime, kRuntime>(M, nb, np, x, tb, vent, out);
    case 4:
      return apply_fixed<4, kRuntime, kRuntime>(M, nb, np, x, tb, vent, out);
    default:
      return apply_generic(M, n, stride, nb, np, x, tb, vent, out);
  }
}

}  // namespace

void ZohStepper::step(std::size_t k, const double* x, const double* tb, const double* vent,
                      double* x_next) const noexcept {
  apply(
      step_coef_.data() + k * n_ * stride_, n_, stride_, nb_, np_, x, tb, [vent](std::size_t p) { return vent[p]; },
      x_next);
}

void ZohStepper::step(std::size_t k, const double* x, const Inputs& u, double* x_next) const noexcept {
  const PortInput* ports = u.ports.data();
  apply(
      step_coef_.data() + k * n_ * stride_, n_, stride_, nb_, np_, x, u.boundary_temperatures.data(),
      [ports](std::size_t p) { return ports[p].vent_temperature; }, x_next);
}

void ZohStepper::mean_state(std::size_t k, const double* x, const double* tb, const double* vent,
                            double* x_mean) const noexcept {
  apply(
      mean_coef_.data() + k * n_ * stride_, n_, stride_, nb_, np_, x, tb, [vent](std::size_t p) { return vent[p]; },
      x_mean);
}

void ZohStepper::mean_state(std::size_t k, const double* x, const Inputs& u, double* x_mean) const noexcept {
  const PortInput* ports = u.ports.data();
  apply(
      mean_coef_.data() + k * n_ * stride_, n_, stride_, nb_, np_, x, u.boundary_temperatures.data(),
      [ports](std::size_t p) { return ports[p].vent_temperature; }, x_mean);
}

void ZohStepper::node_heat_over_step(std::size_t k, const double* x, const Inputs& u, double* heat) const {
  if (k >= flow_count_) fail("ZohStepper: flow index ", k, " out of range (", flow_count_, ")");
  network_.check_inputs(u);
  std::vector<double> xm(n_);
  mean_state(k, x, u, xm.data());
  std::vector<PortInput> ports(u.ports.begin(), u.ports.end());
  for (std::size_t p = 0; p < np_; ++p) ports[p].flow = flows_[k * np_ + p];
  const Inputs uk{u.boundary_temperatures, ports};
  network_.net_heat_inflow(xm.data(), uk, heat);
  for (std::size_t i = 0; i < n_; ++i) heat[i] *= dt_;
}

double ZohStepper::heat_pump_energy_over_step(std::size_t k, std::size_t port, const double* x, const Inputs& u) const {
  if (k >= flow_count_) fail("ZohStepper: flow index ", k, " out of range (", flow_count_, ")");
  if (port >= np_) fail("port index ", port, " out of range (", np_, " ports)");
  network_.check_inputs(u);
  std::vector<double> xm(n_);
  mean_state(k, x, u, xm.data());
  const PortInput& pi = u.ports[port];
  return dt_ * network_.impl_->heat_pump_power(port, flows_[k * np_ + port], pi.vent_temperature, pi.recirculation,
                                               xm.data(), u);
}

namespace {
Matrix block_of(const std::vector<double>& v, std::size_t k, std::size_t n) {
  Matrix out(n, n);
  std::copy(v.begin() + static_cast<std::ptrdiff_t>(k * n * n),
            v.begin() + static_cast<std::ptrdiff_t>((k + 1) * n * n), out.data.begin());
  return out;
}
}  // namespace

Matrix ZohStepper::Ad(std::size_t k) const {
  (void)flows(k);
  return block_of(ad_, k, n_);
}
Matrix ZohStepper::Gd(std::size_t k) const {
  (void)flows(k);
  return block_of(gd_, k, n_);
}
Matrix ZohStepper::Hd(std::size_t k) const {
  (void)flows(k);
  return block_of(hd_, k, n_);
}

// ---------------------------------------------------------------------------------------------

std::vector<double> rk4_integrate(const ThermalNetwork& network, std::span<const double> x0, const Inputs& u, double dt,
                                  int substeps) {
  network.check_state(x0);
  network.check_inputs(u);
  if (substeps < 1) fail("rk4_integrate: substeps must be >= 1");
  const std::size_t n = x0.size();
  std::vector<double> x(x0.begin(), x0.end()), k1(n), k2(n), k3(n), k4(n), tmp(n);
  const double h = dt / substeps;
  for (int s = 0; s < substeps; ++s) {
    network.derivative(x.data(), u, k1.data());
    for (std::size_t i = 0; i < n; ++i) tmp[i] = x[i] + 0.5 * h * k1[i];
    network.derivative(tmp.data(), u, k2.data());
    for (std::size_t i = 0; i < n; ++i) tmp[i] = x[i] + 0.5 * h * k2[i];
    network.derivative(tmp.data(), u, k3.data());
    for (std::size_t i = 0; i < n; ++i) tmp[i] = x[i] + h * k3[i];
    network.derivative(tmp.data(), u, k4.data());
    for (std::size_t i = 0; i < n; ++i) x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  }
  return x;
}

}  // namespace mdp::models
