// The thermal-network transition. Everything that depends on the action set is resolved at
// build time; step() is a few loads, one cached ZOH matvec and the mixing balance.
#include "mdp/cabin/thermal_transition.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace mdp::cabin {
namespace {

models::ZohStepper make_stepper(const BoundNetwork& b, const ActionSet& actions, double dt) {
  std::vector<std::vector<double>> flows;
  for (std::size_t a = 0; a < actions.size(); ++a) {
    std::vector<double> f;
    for (const auto& p : b.ports) f.push_back(actions.value(a, p.flow_dim));
    flows.push_back(std::move(f));
  }
  if (b.ports.empty()) flows.push_back({});
  return models::ZohStepper(models::ThermalNetwork(b.spec), dt, flows);
}

}  // namespace

ThermalNetworkTransition::ThermalNetworkTransition(const BuildContext& ctx, const ConfigNode& node)
    : bound_(read_network(node, ctx.state, ctx.actions)), stepper_(make_stepper(bound_, ctx.actions, ctx.dt)) {
  integrator_ = node.choice("integrator", {"exact", "rk4"}, "exact") == "rk4" ? Integrator::rk4 : Integrator::exact;
  substeps_ = static_cast<int>(node.integer("rk4_substeps", 10, Range{1, 100000}));
  dt_ = ctx.dt;
  air_c_ = bound_.spec.air.fan_conductance(1.0);
  n_ = bound_.dynamic_state.size();
  nb_ = bound_.boundary.size();
  np_ = bound_.ports.size();
  if (n_ > kMaxDynamic || nb_ > kMaxBoundary || np_ > kMaxPorts)
    node.fail("nodes", fmt::format("at most {} dynamic nodes, {} boundary nodes and {} ports are supported",
                                   kMaxDynamic, kMaxBoundary, kMaxPorts));
  // Inlined fixed-size ZOH kernels for the two bundled cabins; the stepper's own step otherwise.
  if (n_ == 2 && nb_ == 1 && np_ == 1) kernel_ = 1;
  if (n_ == 3 && nb_ == 1 && np_ == 2) kernel_ = 2;
  identity_state_ = true;
  for (std::size_t i = 0; i < n_; ++i) identity_state_ = identity_state_ && bound_.dynamic_state[i] == i;

  // Flow lookup: mixed radix over the distinct flow dimensions (ports may share one).
  for (const auto& p : bound_.ports) {
    auto it = std::find(flow_dims_.begin(), flow_dims_.end(), p.flow_dim);
    if (it == flow_dims_.end()) {
      flow_dims_.push_back(p.flow_dim);
      flow_values_.push_back(ctx.actions.dim(p.flow_dim).values);
      it = flow_dims_.end() - 1;
    }
    port_flow_dim_.push_back(static_cast<std::size_t>(it - flow_dims_.begin()));
  }
  std::size_t keys = 1;
  for (const auto& v : flow_values_) {
    flow_stride_.push_back(keys);
    keys *= v.size();
  }
  key_flow_.assign(keys, 0);
  key_port_flow_.assign(keys * np_, 0.0);
  std::vector<double> f(np_);
  for (std::size_t key = 0; key < keys; ++key) {
    for (std::size_t p = 0; p < np_; ++p) {
      const std::size_t d = port_flow_dim_[p];
      f[p] = flow_values_[d][(key / flow_stride_[d]) % flow_values_[d].size()];
      key_port_flow_[key * np_ + p] = f[p];
    }
    // Every key is reachable: each flow dimension's values all occur in the product set.
    key_flow_[key] = stepper_.flow_index(f);
  }

  info_names_.push_back("Q_h");
  if (np_ > 1)
    for (const auto& p : bound_.ports) info_names_.push_back("Q_h_" + p.name);
  state_dims_ = ctx.state.dims();
  action_dims_ = ctx.actions.dim_count();
  for (std::size_t a = 0; a < ctx.actions.size(); ++a) {
    auto v = ctx.actions.values(a);
    action_table_.insert(action_table_.end(), v.begin(), v.end());
  }
  prepare_boxes(ctx.actions);
}

void ThermalNetworkTransition::prepare_boxes(const ActionSet& actions) {
  // The next state depends on the action through the flows and vent temperatures only.
  for (std::size_t a = 0; a < actions.size(); ++a) {
    const Drive d = drive(actions.values(a));
    const bool seen = std::any_of(box_drives_.begin(), box_drives_.end(), [&](const Drive& o) {
      return o.key == d.key && std::equal(o.vent, o.vent + np_, d.vent);
    });
    if (!seen) box_drives_.push_back(d);
  }
  // The step is affine in the state for a given action; probing it column by column tells
  // whether it is monotone (an RC network's is: expm of a Metzler matrix is nonnegative, and so is
  // RK4's polynomial at small substeps). Rounding of the probe is far below the tolerance.
  std::vector<double> base(state_dims_.size()), probe(state_dims_.size()), y0(state_dims_.size()),
      y1(state_dims_.size()), info(info_names_.size());
  for (std::size_t i = 0; i < base.size(); ++i) base[i] = 0.5 * (state_dims_[i].min + state_dims_[i].max);
  box_monotone_ = state_dims_.size() <= kMaxStates;  // successor_box's stack buffers
  for (const auto& d : box_drives_) {
    advance(d, base, y0, info);
    for (std::size_t j = 0; j < base.size() && box_monotone_; ++j) {
      probe = base;
      probe[j] += 1.0;
      advance(d, probe, y1, info);
      for (std::size_t i = 0; i < n_; ++i) {
        const std::size_t out = bound_.dynamic_state[i];
        if (y1[out] - y0[out] < -1e-9) box_monotone_ = false;
      }
    }
  }
}

void ThermalNetworkTransition::successor_box(std::span<const double> lo, std::span<const double> hi,
                                             std::span<double> next_lo, std::span<double> next_hi) const {
  double info[kMaxPorts + 1];
  const std::span<double> info_span(info, info_names_.size());
  // Monotone: the successors of the box under one action lie between those of its two corners.
  advance(box_drives_[0], lo, next_lo, info_span);
  advance(box_drives_[0], hi, next_hi, info_span);
  double l[kMaxStates], h[kMaxStates];
  const std::span<double> ls(l, lo.size()), hs(h, hi.size());
  for (std::size_t k = 1; k < box_drives_.size(); ++k) {
    advance(box_drives_[k], lo, ls, info_span);
    advance(box_drives_[k], hi, hs, info_span);
    for (std::size_t i = 0; i < n_; ++i) {
      const std::size_t out = bound_.dynamic_state[i];
      next_lo[out] = std::min(next_lo[out], l[out]);
      next_hi[out] = std::max(next_hi[out], h[out]);
    }
  }
}

std::size_t ThermalNetworkTransition::flow_key(std::span<const double> action) const noexcept {
  std::size_t key = 0;
  for (std::size_t d = 0; d < flow_dims_.size(); ++d) {
    const double v = action[flow_dims_[d]];
    const auto& vals = flow_values_[d];
    std::size_t c = 0;
    // Values come from the action table, so they compare equal; an unknown value maps to the last.
    while (c + 1 < vals.size() && vals[c] != v) ++c;
    key += c * flow_stride_[d];
  }
  return key;
}

ThermalNetworkTransition::Drive ThermalNetworkTransition::drive(std::span<const double> action) const noexcept {
  Drive d;
  d.key = flow_key(action);
  for (std::size_t p = 0; p < np_; ++p) {
    const PortBinding& pb = bound_.ports[p];
    d.vent[p] = action[pb.vent_dim];
    d.recirculation[p] = pb.recirc_dim == npos ? pb.fixed_recirculation : action[pb.recirc_dim];
  }
  return d;
}

void ThermalNetworkTransition::step(std::span<const double> x, std::span<const double> action, std::span<double> x_next,
                                    std::span<double> info, Rng&) const {
  advance(drive(action), x, x_next, info);
}

void ThermalNetworkTransition::integrate_rk4(const double* flow, const double* vent, const double* ar, const double* tb,
                                             const double* x0, double* xn) const noexcept {
  // RK4 on the graph-evaluated derivative: independent of the ZOH assembly.
  models::PortInput pin[kMaxPorts];
  for (std::size_t p = 0; p < np_; ++p) pin[p] = {flow[p], vent[p], ar[p]};
  const models::Inputs u{std::span<const double>(tb, nb_), std::span<const models::PortInput>(pin, np_)};
  const auto& net = stepper_.network();
  double k1[kMaxDynamic], k2[kMaxDynamic], k3[kMaxDynamic], k4[kMaxDynamic], tmp[kMaxDynamic];
  std::copy(x0, x0 + n_, xn);
  const double h = dt_ / substeps_;
  for (int s = 0; s < substeps_; ++s) {
    net.derivative(xn, u, k1);
    for (std::size_t i = 0; i < n_; ++i) tmp[i] = xn[i] + 0.5 * h * k1[i];
    net.derivative(tmp, u, k2);
    for (std::size_t i = 0; i < n_; ++i) tmp[i] = xn[i] + 0.5 * h * k2[i];
    net.derivative(tmp, u, k3);
    for (std::size_t i = 0; i < n_; ++i) tmp[i] = xn[i] + h * k3[i];
    net.derivative(tmp, u, k4);
    for (std::size_t i = 0; i < n_; ++i) xn[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  }
}

std::optional<double> ThermalNetworkTransition::max_abs_info(std::string_view info, std::size_t action) const {
  std::size_t only = npos;  // npos: the total over ports
  if (info != "Q_h") {
    bool found = false;
    for (std::size_t p = 0; p < np_ && np_ > 1; ++p)
      if (info == "Q_h_" + bound_.ports[p].name) only = p, found = true;
    if (!found) return std::nullopt;
  }
  // Q_h is affine in the state: c0 + sum_i c_i x_i; its extremes over the box are at corners.
  const double* a = action_table_.data() + action * action_dims_;
  std::vector<double> c(state_dims_.size(), 0.0);
  double c0 = 0.0;
  std::size_t key = flow_key(std::span<const double>(a, action_dims_));
  for (std::size_t p = 0; p < np_; ++p) {
    if (only != npos && p != only) continue;
    const PortBinding& pb = bound_.ports[p];
    const double I = air_c_ * key_port_flow_[key * np_ + p];
    const double ar = pb.recirc_dim == npos ? pb.fixed_recirculation : a[pb.recirc_dim];
    c0 += I * a[pb.vent_dim];
    auto add = [&](const TemperatureSource& s, double w) {
      if (s.state == npos)
        c0 += w * s.fixed;
      else
        c[s.state] += w;
    };
    add(pb.return_air, -I * ar);
    add(pb.fresh_air, -I * (1.0 - ar));
  }
  double hi = c0, lo = c0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    hi += std::max(c[i] * state_dims_[i].min, c[i] * state_dims_[i].max);
    lo += std::min(c[i] * state_dims_[i].min, c[i] * state_dims_[i].max);
  }
  return std::max(std::fabs(hi), std::fabs(lo));
}

}  // namespace mdp::cabin
