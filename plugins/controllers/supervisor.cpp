#include "mdp/controllers/supervisor.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "mdp/controllers/bound_law.hpp"
#include "mdp/registry.hpp"

namespace mdp::controllers {
namespace {

struct Rule {
  std::string name;
  std::size_t sensor = 0;
  bool below = true;    ///< on while the sensor is below `on` (else above), until it passes `off`
  std::size_t on = 0;   ///< parameter index of the on-threshold
  std::size_t off = 0;  ///< parameter index of the off-threshold
  std::vector<std::pair<std::size_t, std::size_t>> set;  ///< (dimension, component) it forces
  bool active = false;                                   ///< episode state
};

class Supervisor final : public Controller, public BoundLaw {
 public:
  Supervisor(const Problem& p, const ConfigNode& node) : actions_(&p.actions()) {
    inner_ = p.registry().make_controller(p, node.child("controller"));
    params_ = inner_->parameters();
    inner_count_ = params_.size();
    const auto rn = node.child("rules");
    if (rn.keys().empty()) rn.fail("a supervisor needs at least one rule (a map: rule name -> rule)");
    for (const auto& name : rn.keys()) read_rule(p, rn.child(name), name);
    components_.assign(actions_->dim_count(), 0);
    const auto* bound = dynamic_cast<const BoundLaw*>(inner_.get());
    // A law without bindings may set any dimension (a constant sets all).
    if (bound) {
      bindings_ = bound->bindings();
    } else {
      bindings_.drives = actions_->names();
    }
    for (const auto& r : rules_) {
      add_name(bindings_.sensors, p.sensor_names()[r.sensor]);
      for (const auto& [d, c] : r.set) add_name(bindings_.drives, actions_->dim(d).name);
    }
  }
  Supervisor(const Supervisor& o)
      : actions_(o.actions_),
        inner_(o.inner_->clone()),
        inner_count_(o.inner_count_),
        rules_(o.rules_),
        params_(o.params_),
        components_(o.components_),
        bindings_(o.bindings_) {}

  std::size_t act(const Observation& o) override {
    const std::size_t a = inner_->act(o);
    bool any = false;
    for (auto& r : rules_) {
      const double s = o.sensors[r.sensor];
      const double on = params_.value(r.on), off = params_.value(r.off);
      if (r.below)
        r.active = r.active ? !(s > off) : s < on;
      else
        r.active = r.active ? !(s < off) : s > on;
      any = any || r.active;
    }
    if (!any) return a;
    const auto& A = *actions_;
    for (std::size_t d = 0; d < components_.size(); ++d) components_[d] = A.component(a, d);
    for (const auto& r : rules_)  // (a later rule wins where two set one dimension)
      if (r.active)
        for (const auto& [d, c] : r.set) components_[d] = c;
    return A.compose(components_);
  }
  void reset() override {
    inner_->reset();
    for (auto& r : rules_) r.active = false;
  }
  std::unique_ptr<Controller> clone() const override { return std::make_unique<Supervisor>(*this); }
  ParameterSet parameters() const override { return params_; }
  void set_parameters(std::span<const double> v) override {
    params_.assign(v);
    inner_->set_parameters(std::vector<double>(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(inner_count_)));
    const auto eff = inner_->parameters();  // (what the law made of its values)
    for (std::size_t i = 0; i < inner_count_; ++i) params_[i].value = eff.value(i);
    for (const auto& r : rules_) order(r);
  }
  Bindings bindings() const override { return bindings_; }

 private:
  static void add_name(std::vector<std::string>& to, const std::string& n) {
    if (std::find(to.begin(), to.end(), n) == to.end()) to.push_back(n);
  }

  /// The off-threshold on the released side of the on-threshold (a tuner may propose either order).
  void order(const Rule& r) {
    auto& off = params_[r.off].value;
    const double on = params_.value(r.on);
    off = r.below ? std::max(off, on) : std::min(off, on);
  }

  void read_rule(const Problem& p, const ConfigNode& r, const std::string& name) {
    Rule rule;
    rule.name = name;
    const auto sensor = r.string("sensor");
    const auto s = p.find_sensor(sensor);
    if (!s)
      r.fail("sensor", fmt::format("'{}' is not a sensor of this problem (sensors: {})", sensor,
                                   fmt::join(p.sensor_names(), ", ")));
    rule.sensor = *s;
    if (r.has("below") == r.has("above"))
      r.fail("give exactly one of `below: ON` (on while the sensor is below ON) or `above: ON`");
    rule.below = r.has("below");
    const char* on_key = rule.below ? "below" : "above";
    const auto range = r.numbers("range");
    if (range.size() != 2 || !(range[0] < range[1]))
      r.fail("range", "expected [MIN, MAX] with MIN < MAX: the span the thresholds may take (and a tuner searches)");
    const Range span{range[0], range[1]};
    const double on = r.number(on_key, span);
    const double off = r.number("off", on, span);
    if (rule.below ? off < on : off > on)
      r.fail("off", fmt::format("the off-threshold {} must be {} the on-threshold {}: the rule stays on until the "
                                "sensor passes it",
                                off, rule.below ? "at or above" : "at or below", on));
    for (const auto& q : params_)
      if (q.name.rfind(name + ".", 0) == 0)
        r.fail(fmt::format("rule name '{}' clashes with the wrapped controller's parameter '{}'", name, q.name));
    const std::string side = rule.below ? "below" : "above";
    rule.on = params_.add({name + "." + on_key, on, range[0], range[1], false,
                           fmt::format("rule {}: on while {} is {} this", name, sensor, side)});
    rule.off = params_.add(
        {name + ".off", off, range[0], range[1], false, fmt::format("rule {}: off once {} passes this", name, sensor)});
    const auto set = r.child("set");
    if (set.keys().empty()) set.fail("a rule sets at least one action dimension (dimension: value)");
    const auto& A = p.actions();
    for (const auto& dim : set.keys()) {
      const auto d = A.find_dim(dim);
      if (!d)
        set.fail(dim, fmt::format("'{}' is not an action dimension (actions: {})", dim, fmt::join(A.names(), ", ")));
      const double v = set.number(dim);
      const auto& values = A.dim(*d).values;
      const auto it = std::find(values.begin(), values.end(), v);
      if (it == values.end())
        set.fail(dim, fmt::format("{} is not a value of '{}' (values: {})", v, dim, fmt::join(values, ", ")));
      rule.set.emplace_back(*d, static_cast<std::size_t>(it - values.begin()));
    }
    set.finish();
    r.finish();
    rules_.push_back(std::move(rule));
  }

  const ActionSet* actions_;
  std::unique_ptr<Controller> inner_;
  std::size_t inner_count_ = 0;  ///< the wrapped controller's parameters come first
  std::vector<Rule> rules_;
  ParameterSet params_;
  std::vector<std::size_t> components_;  ///< scratch
  Bindings bindings_;
};

}  // namespace

std::unique_ptr<Controller> make_supervisor(const Problem& p, const ConfigNode& node) {
  return std::make_unique<Supervisor>(p, node);
}

}  // namespace mdp::controllers
