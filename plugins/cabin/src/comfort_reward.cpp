// The comfort/energy reward. T_e is read on the END-of-step state with this step's flow;
// the HVAC power comes from the transition's info (start-of-step mixing balance).
#include "mdp/cabin/comfort_reward.hpp"

#include <algorithm>
#include <cmath>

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
}

double ComfortEnergyReward::evaluate(std::span<const double>, std::span<const double> action,
                                     std::span<const double> x_next, std::span<const double> step_info,
                                     std::span<double> terms, std::span<double> info) const {
  const std::size_t nz = zones_.size();
  double comfort = 0.0, discomfort = 0.0;
  for (std::size_t z = 0; z < nz; ++z) {
    const Zone& zone = zones_[z];
    const double te = et_(x_next[zone.air], x_next[zone.radiant], action[zone.flow]);
    info[z] = te;
    const bool ok = te >= lo_ && te <= hi_;
    comfort += ok ? 1.0 : 0.0;
    discomfort += ok ? 0.0 : (te < lo_ ? lo_ - te : te - hi_);
  }
  const double inv = 1.0 / static_cast<double>(nz);
  comfort *= inv;
  discomfort *= inv;
  double hvac = 0.0;
  for (auto i : hvac_info_) hvac += std::fabs(step_info[i]);
  double fan = 0.0;
  for (auto d : fan_dims_) fan += action[d];
  const double energy = hvac + fan_w_ * fan;
  terms[0] = -penalty_ * (1.0 - comfort);
  terms[1] = -energy / weight_;
  info[nz] = energy;
  info[nz + 1] = hvac;
  info[nz + 2] = comfort;
  info[nz + 3] = discomfort;
  return terms[0] + terms[1];
}

}  // namespace mdp::cabin
