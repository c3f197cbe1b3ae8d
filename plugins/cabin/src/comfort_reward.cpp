// The comfort/energy reward. T_e is read on the END-of-step state with this step's flow;
// the HVAC power comes from the transition's info (start-of-step mixing balance).
#include "mdp/cabin/comfort_reward.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "mdp/cabin/et_yaml.hpp"
#include "mdp/cabin/hvac_bound.hpp"

namespace mdp::cabin {
namespace {

std::size_t state_var(const ConfigNode& n, const char* key, const char* def, const StateSpace& s) {
  const auto name = n.string(key, def);
  auto i = s.find(name);
  if (!i) n.fail(key, fmt::format("'{}' is not a state variable (state: {})", name, fmt::join(s.names(), ", ")));
  return *i;
}

std::size_t action_dim(const ConfigNode& n, const char* key, const char* def, const ActionSet& a) {
  const auto name = n.string(key, def);
  auto i = a.find_dim(name);
  if (!i) n.fail(key, fmt::format("'{}' is not an action dimension (actions: {})", name, fmt::join(a.names(), ", ")));
  return *i;
}

}  // namespace

ComfortEnergyReward::ComfortEnergyReward(const BuildContext& ctx, const ConfigNode& n) {
  const auto band = n.numbers("comfort_band", Range{-100, 200});
  if (band.size() != 2 || !(band[0] <= band[1]))
    n.fail("comfort_band", "expected [low, high] in degC with low <= high");
  lo_ = band[0];
  hi_ = band[1];
  penalty_ = n.number("discomfort_penalty", 1.0, Range::at_least(0));
  weight_ = n.number("energy_weight", 30000.0, Range::positive());
  fan_w_ = n.number("fan_power_per_lps", 2.0, Range::at_least(0));
  const auto et_node = n.optional_child("equivalent_temperature");
  et_ = read_et_model(et_node);
  et_node.finish();

  if (n.has("zones")) {
    for (const auto& z : n.list("zones")) {
      Zone zone;
      zone.name = z.string("name");
      for (const auto& o : zones_)
        if (o.name == zone.name) z.fail("name", fmt::format("duplicate zone '{}'", zone.name));
      zone.air = state_var(z, "air", "T_c", ctx.state);
      zone.radiant = state_var(z, "radiant", "T_m", ctx.state);
      zone.flow = action_dim(z, "flow", "v_i", ctx.actions);
      z.finish();
      zones_.push_back(zone);
    }
  } else {
    Zone zone;
    zone.air = state_var(n, "air", "T_c", ctx.state);
    zone.radiant = state_var(n, "radiant", "T_m", ctx.state);
    zone.flow = action_dim(n, "flow", "v_i", ctx.actions);
    zones_.push_back(zone);
  }

  if (zones_.size() > kMaxZones) n.fail("zones", fmt::format("at most {} zones are supported", kMaxZones));
  std::vector<std::string> fan_default;
  for (const auto& z : zones_) {
    const auto& nm = ctx.actions.dim(z.flow).name;
    if (std::find(fan_default.begin(), fan_default.end(), nm) == fan_default.end()) fan_default.push_back(nm);
  }
  for (const auto& f : n.strings("fan_flows", fan_default)) {
    auto d = ctx.actions.find_dim(f);
    if (!d) n.fail("fan_flows", fmt::format("'{}' is not an action dimension", f));
    fan_dims_.push_back(*d);
  }
  const auto hvac_names = n.strings("hvac_power", {"Q_h"});
  for (const auto& h : hvac_names) {
    auto it = std::find(ctx.transition_info.begin(), ctx.transition_info.end(), h);
    if (it == ctx.transition_info.end())
      n.fail("hvac_power", fmt::format("'{}' is not a value of the transition (it gives: {})", h,
                                       fmt::join(ctx.transition_info, ", ")));
    hvac_info_.push_back(static_cast<std::size_t>(it - ctx.transition_info.begin()));
  }

  // E_max = max over actions of [sum of max |Q_h| over the state box + fan power].
  const auto* bound = dynamic_cast<const InfoBound*>(ctx.transition);
  const bool given = n.has("max_hvac_power");
  const double given_max = given ? n.number("max_hvac_power", Range::at_least(0)) : 0.0;
  if (!given && !bound)
    n.fail("max_hvac_power", "the transition cannot bound its heat-pump power: give max_hvac_power (W)");
  e_max_ = 0.0;
  for (std::size_t a = 0; a < ctx.actions.size(); ++a) {
    double e = 0.0;
    for (auto d : fan_dims_) e += fan_w_ * ctx.actions.value(a, d);
    if (given) {
      e += given_max;
    } else {
      for (const auto& h : hvac_names) {
        auto m = bound->max_abs_info(h, a);
        if (!m) n.fail("hvac_power", fmt::format("the transition cannot bound '{}': give max_hvac_power (W)", h));
        e += *m;
      }
    }
    e_max_ = std::max(e_max_, e);
  }
  worst_ = -penalty_ - e_max_ / weight_;

  if (zones_.size() == 1) {
    info_names_.push_back("T_e");
  } else {
    for (const auto& z : zones_) info_names_.push_back("T_e_" + z.name);
  }
  for (const char* s : {"energy", "hvac_power", "comfort", "discomfort_K"}) info_names_.push_back(s);
  for (auto& z : zones_) {
    z.flows = ctx.actions.dim(z.flow).values;
    for (double f : z.flows) z.terms.push_back(et_.flow_term(f));
  }
  prepare_boxes(ctx.actions);
}

models::EquivalentTemperatureModel::FlowTerm ComfortEnergyReward::zone_term(const Zone& zone,
                                                                            double flow) const noexcept {
  for (std::size_t i = 0; i < zone.flows.size(); ++i)
    if (zone.flows[i] == flow) return zone.terms[i];
  return et_.flow_term(flow);  // a value between the listed ones (the MPC's relaxation)
}

void ComfortEnergyReward::prepare_boxes(const ActionSet& actions) {
  const std::size_t width = zones_.size() + 1;
  for (std::size_t a = 0; a < actions.size(); ++a) {
    const auto v = actions.values(a);
    std::vector<double> row;
    for (const auto& z : zones_) row.push_back(v[z.flow]);
    row.push_back(fan_flow(v));
    bool seen = false;
    for (std::size_t c = 0; c + width <= box_actions_.size() && !seen; c += width)
      seen = std::equal(row.begin(), row.end(), box_actions_.begin() + static_cast<std::ptrdiff_t>(c));
    if (!seen) box_actions_.insert(box_actions_.end(), row.begin(), row.end());
  }
}

bool ComfortEnergyReward::comfort_possible(const Zone& zone, double flow, std::span<const double> lo,
                                           std::span<const double> hi) const {
  const double corners[4] = {et_(lo[zone.air], lo[zone.radiant], flow), et_(lo[zone.air], hi[zone.radiant], flow),
                             et_(hi[zone.air], lo[zone.radiant], flow), et_(hi[zone.air], hi[zone.radiant], flow)};
  const auto [low, high] = std::minmax_element(corners, corners + 4);
  const double margin = 1e-9;  // far above the rounding of T_e itself
  return *high >= lo_ - margin && *low <= hi_ + margin;
}

double ComfortEnergyReward::max_over_box(std::span<const double> lo, std::span<const double> hi) const {
  const std::size_t nz = zones_.size(), width = nz + 1;
  double best = -std::numeric_limits<double>::infinity();
  for (std::size_t c = 0; c < box_actions_.size(); c += width) {
    double comfort = 0.0;
    for (std::size_t z = 0; z < nz; ++z)
      comfort += comfort_possible(zones_[z], box_actions_[c + z], lo, hi) ? 1.0 : 0.0;
    comfort *= 1.0 / static_cast<double>(nz);
    // |Q_h| >= 0, so the energy is at least the fan's.
    best = std::max(best, -penalty_ * (1.0 - comfort) - fan_w_ * box_actions_[c + nz] / weight_);
  }
  return best;
}

double ComfortEnergyReward::evaluate(std::span<const double>, std::span<const double> action,
                                     std::span<const double> x_next, std::span<const double> step_info,
                                     std::span<double> terms, std::span<double> info) const {
  models::EquivalentTemperatureModel::FlowTerm flow_terms[kMaxZones];
  for (std::size_t z = 0; z < zones_.size(); ++z) flow_terms[z] = zone_term(zones_[z], action[zones_[z].flow]);
  return score(flow_terms, fan_flow(action), x_next, step_info, terms, info);
}

double ComfortEnergyReward::fan_flow(std::span<const double> action) const noexcept {
  double fan = 0.0;
  for (auto d : fan_dims_) fan += action[d];
  return fan;
}

}  // namespace mdp::cabin
