#include "mdp/controllers/zoned.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "mdp/controllers/bound_law.hpp"
#include "mdp/registry.hpp"

namespace mdp::controllers {
namespace {

/// How a dimension gets its component: from no zone (the initial action's), from its one zone, or
/// from the zones that drive it by a rule over their values.
struct DimPlan {
  enum class Rule { none, single, min, max, mean, zone } rule = Rule::none;
  std::vector<std::size_t> owners;  ///< zones driving it, in declaration order
  std::size_t pick = 0;             ///< Rule::zone: the zone whose choice it takes
};

/// A zoned parameter sets one parameter (or, tied, the same-named one) in each of these zones.
struct Target {
  std::size_t zone, index;
};

struct Zone {
  std::string name;
  std::unique_ptr<Controller> law;
  Bindings bindings;
};

class Zoned final : public Controller, public BoundLaw {
 public:
  Zoned(const Problem& p, const ConfigNode& node) : actions_(&p.actions()) {
    build_zones(p, node.child("zones"));
    plan_dims(p, node.optional_child("shared"));
    plan_parameters(node);
    zone_action_.assign(zones_.size(), 0);
    const auto& A = *actions_;
    components_.assign(A.dim_count(), 0);
    const auto init = p.initial_action_index();
    for (std::size_t d = 0; d < A.dim_count(); ++d) components_[d] = A.component(init, d);
  }
  Zoned(const Zoned& o)
      : actions_(o.actions_),
        dims_(o.dims_),
        targets_(o.targets_),
        params_(o.params_),
        zone_action_(o.zone_action_),
        components_(o.components_) {
    for (const auto& z : o.zones_) zones_.push_back({z.name, z.law->clone(), z.bindings});
  }

  std::size_t act(const Observation& o) override {
    for (std::size_t z = 0; z < zones_.size(); ++z) zone_action_[z] = zones_[z].law->act(o);
    const auto& A = *actions_;
    for (std::size_t d = 0; d < dims_.size(); ++d) {
      const auto& plan = dims_[d];
      switch (plan.rule) {
        case DimPlan::Rule::none:
          break;
        case DimPlan::Rule::single:
          components_[d] = A.component(zone_action_[plan.owners.front()], d);
          break;
        case DimPlan::Rule::zone:
          components_[d] = A.component(zone_action_[plan.pick], d);
          break;
        default:
          components_[d] = combine(plan, d);
      }
    }
    return A.compose(components_);
  }
  void reset() override {
    for (auto& z : zones_) z.law->reset();
  }
  std::unique_ptr<Controller> clone() const override { return std::make_unique<Zoned>(*this); }
  ParameterSet parameters() const override { return params_; }
  void set_parameters(std::span<const double> v) override {
    params_.assign(v);
    for (std::size_t z = 0; z < zones_.size(); ++z) {
      auto values = zones_[z].law->parameters().values();
      for (std::size_t k = 0; k < targets_.size(); ++k)
        for (const auto& t : targets_[k])
          if (t.zone == z) values[t.index] = params_.value(k);
      zones_[z].law->set_parameters(values);
    }
    // What the laws made of them (a fuzzy engine orders its breakpoints): the first zone's value.
    for (std::size_t k = 0; k < targets_.size(); ++k) {
      const auto& t = targets_[k].front();
      params_[k].value = zones_[t.zone].law->parameters().value(t.index);
    }
  }
  Bindings bindings() const override {
    Bindings b;
    auto add = [](std::vector<std::string>& to, const std::vector<std::string>& from) {
      for (const auto& n : from)
        if (std::find(to.begin(), to.end(), n) == to.end()) to.push_back(n);
    };
    for (const auto& z : zones_) {
      add(b.sensors, z.bindings.sensors);
      add(b.state, z.bindings.state);
      add(b.drives, z.bindings.drives);
    }
    return b;
  }

 private:
  void build_zones(const Problem& p, const ConfigNode& zn) {
    const auto names = zn.keys();
    if (names.empty()) zn.fail("a zoned controller needs at least one zone (a map: zone name -> its law)");
    for (const auto& name : names) {
      auto law = p.registry().make_controller(p, zn.child(name));
      const auto* bound = dynamic_cast<const BoundLaw*>(law.get());
      if (!bound)
        zn.fail(name,
                "this law declares no bindings (what it reads and drives): a zone's law is bang-bang, proportional, "
                "commercial, fuzzy, or a supervisor or zoned controller over them");
      auto b = bound->bindings();
      zones_.push_back({name, std::move(law), std::move(b)});
    }
  }

  void plan_dims(const Problem& p, const ConfigNode& shared) {
    const auto& A = p.actions();
    dims_.assign(A.dim_count(), {});
    for (std::size_t z = 0; z < zones_.size(); ++z)
      for (const auto& d : zones_[z].bindings.drives) dims_[A.dim_index(d)].owners.push_back(z);
    std::vector<std::string> rules = {"min", "max", "mean"};
    for (const auto& z : zones_) rules.push_back(z.name);
    for (const auto& key : shared.keys()) {
      const auto d = A.find_dim(key);
      if (!d || dims_[*d].owners.size() < 2)
        shared.fail(key, fmt::format("'{}' is not an action dimension two or more zones drive", key));
    }
    for (std::size_t d = 0; d < dims_.size(); ++d) {
      auto& plan = dims_[d];
      if (plan.owners.size() < 2) {
        plan.rule = plan.owners.empty() ? DimPlan::Rule::none : DimPlan::Rule::single;
        continue;
      }
      const auto& name = A.dim(d).name;
      if (!shared.has(name)) {
        std::vector<std::string> who;
        for (auto z : plan.owners) who.push_back(zones_[z].name);
        shared.fail(name, fmt::format("zones {} all drive '{}': declare which value it takes (shared: {{{}: RULE}}, "
                                      "RULE one of {})",
                                      fmt::join(who, ", "), name, name, fmt::join(rules, ", ")));
      }
      const auto rule = shared.choice(name, rules);
      plan.rule = rule == "min"    ? DimPlan::Rule::min
                  : rule == "max"  ? DimPlan::Rule::max
                  : rule == "mean" ? DimPlan::Rule::mean
                                   : DimPlan::Rule::zone;
      if (plan.rule == DimPlan::Rule::zone) {
        for (std::size_t z = 0; z < zones_.size(); ++z)
          if (zones_[z].name == rule) plan.pick = z;
        if (std::find(plan.owners.begin(), plan.owners.end(), plan.pick) == plan.owners.end())
          shared.fail(name, fmt::format("zone '{}' does not drive '{}'", rule, name));
      }
    }
    shared.finish();
  }

  /// Tied names first (one parameter each, over every zone), then each zone's others as ZONE.NAME.
  void plan_parameters(const ConfigNode& node) {
    const auto tied = node.strings("tie", {});
    std::vector<ParameterSet> sets;
    for (const auto& z : zones_) sets.push_back(z.law->parameters());
    for (const auto& name : tied) {
      Parameter joint;
      std::vector<Target> to;
      for (std::size_t z = 0; z < zones_.size(); ++z) {
        const auto i = sets[z].find(name);
        if (!i)
          node.fail("tie", fmt::format("zone '{}' has no parameter '{}' (it has: {})", zones_[z].name, name,
                                       fmt::join(sets[z].names(), ", ")));
        const auto& q = sets[z][*i];
        if (to.empty()) {
          joint = q;
        } else {
          if (q.value != joint.value)
            node.fail("tie", fmt::format("'{}' is {} in zone '{}' but {} in zone '{}': a tied parameter starts at one "
                                         "value",
                                         name, joint.value, zones_[to.front().zone].name, q.value, zones_[z].name));
          joint.min = std::max(joint.min, q.min);
          joint.max = std::min(joint.max, q.max);
          joint.integer = joint.integer || q.integer;
        }
        to.push_back({z, *i});
      }
      if (joint.min > joint.max) node.fail("tie", fmt::format("the zones' ranges of '{}' do not overlap", name));
      if (std::count(tied.begin(), tied.end(), name) > 1) node.fail("tie", fmt::format("'{}' is listed twice", name));
      joint.description = "all zones: " + joint.description;
      params_.add_admitted(std::move(joint));
      targets_.push_back(std::move(to));
    }
    for (std::size_t z = 0; z < zones_.size(); ++z)
      for (std::size_t i = 0; i < sets[z].size(); ++i) {
        if (std::find(tied.begin(), tied.end(), sets[z][i].name) != tied.end()) continue;
        auto q = sets[z][i];
        q.name = zones_[z].name + "." + q.name;
        q.description = zones_[z].name + ": " + q.description;
        params_.add(std::move(q));
        targets_.push_back({{z, i}});
      }
    if (!tied.empty()) set_parameters(params_.values());  // (a tied range narrower than a zone's own)
  }

  /// min / max: the component of the smallest / largest value the zones chose; mean: the allowed
  /// value nearest their mean.
  std::size_t combine(const DimPlan& plan, std::size_t d) const {
    const auto& A = *actions_;
    const auto& values = A.dim(d).values;
    std::size_t best = A.component(zone_action_[plan.owners.front()], d);
    double sum = 0;
    for (auto z : plan.owners) {
      const std::size_t c = A.component(zone_action_[z], d);
      sum += values[c];
      if ((plan.rule == DimPlan::Rule::min && values[c] < values[best]) ||
          (plan.rule == DimPlan::Rule::max && values[c] > values[best]))
        best = c;
    }
    if (plan.rule == DimPlan::Rule::mean) return A.nearest_component(d, sum / static_cast<double>(plan.owners.size()));
    return best;
  }

  const ActionSet* actions_;
  std::vector<Zone> zones_;
  std::vector<DimPlan> dims_;
  std::vector<std::vector<Target>> targets_;  ///< per parameter of params_
  ParameterSet params_;
  std::vector<std::size_t> zone_action_;  ///< scratch: each zone's action this step
  std::vector<std::size_t> components_;   ///< scratch; dimensions no zone drives keep the initial action's
};

}  // namespace

std::unique_ptr<Controller> make_zoned(const Problem& p, const ConfigNode& node) {
  return std::make_unique<Zoned>(p, node);
}

}  // namespace mdp::controllers
