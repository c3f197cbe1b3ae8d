#include "mdp/controllers/fuzzy.hpp"

#include <cmath>

#include "mdp/controllers/fuzzy_engine.hpp"
#include "mdp/controllers/hvac_io.hpp"

namespace mdp::controllers {
namespace {

class Fuzzy final : public Controller, public BoundLaw {
 public:
  Bindings bindings() const override { return io_.bindings(); }
  Fuzzy(const Problem& p, const ConfigNode& node)
      : io_(p, node, {StateRole::mass}), engine_(node.file("rules"), read_names(node)) {
    const auto s = engine_.shape();
    // The shape comes from the rules file, not from YAML keys: its breakpoints are brought inside their bounds.
    auto add = [&](std::string name, double value, double min, double max, std::string description) {
      params_.add_admitted({std::move(name), value, min, max, false, std::move(description)});
    };
    auto input = [&](const char* who, const FuzzyShape::Input& in) {
      const std::string w(who);
      add(w + "_centre", in.centre, in.centre - 4.0, in.centre + 4.0, "centre of the neutral set of " + w + ", degC");
      add(w + "_halfwidth", in.halfwidth, 0.0, 5.0, "half-width of the flat top of neutral (" + w + "), K");
      add(w + "_ramp", in.ramp, 0.1, 10.0, "width of the ramps between cold/neutral/hot (" + w + "), K");
    };
    input("sensor", s.sensor);
    input("mass", s.mass);
    auto output = [&](const char* who, const FuzzyShape::Output& out, std::array<double, 2> r) {
      const std::string w(who);
      add(w + "_low", out.low, r[0], r[1], w + ": 'low' is full below this");
      add(w + "_medium", out.medium, r[0], r[1], w + ": peak of 'medium'");
      add(w + "_high", out.high, r[0], r[1], w + ": 'high' is full above this");
    };
    output("vent", s.vent, engine_.vent_range());
    output("fan", s.fan, engine_.fan_range());
  }

  std::size_t act(const Observation& o) override {
    double vent = 0, fan = 0;
    engine_.process(io_.sensor(o), io_.state(o, StateRole::mass), vent, fan);
    // No rule fired (only possible with a user FLL whose sets leave gaps): hold gently.
    if (std::isnan(vent)) vent = engine_.shape().vent.medium;
    if (std::isnan(fan)) fan = engine_.fan_range()[0];
    return io_.action(o, fan, vent);
  }
  std::unique_ptr<Controller> clone() const override { return std::make_unique<Fuzzy>(*this); }
  ParameterSet parameters() const override { return params_; }
  void set_parameters(std::span<const double> v) override {
    params_.assign(v);
    std::array<double, FuzzyShape::count> a{};
    for (std::size_t i = 0; i < a.size(); ++i) a[i] = params_.value(i);
    engine_.set_shape(FuzzyShape::from_array(a));
    const auto eff = engine_.shape().to_array();  // breakpoints ordered by the engine
    for (std::size_t i = 0; i < eff.size(); ++i) params_[i].value = eff[i];
  }

 private:
  static FuzzyNames read_names(const ConfigNode& node) {
    FuzzyNames n;
    auto in = node.optional_child("inputs");
    n.sensor = in.string("sensor", n.sensor);
    n.mass = in.string("mass", n.mass);
    in.finish();
    auto out = node.optional_child("outputs");
    n.vent = out.string("vent", n.vent);
    n.fan = out.string("fan", n.fan);
    out.finish();
    return n;
  }
  HvacIo io_;
  FuzzyEngine engine_;
  ParameterSet params_;
};

}  // namespace

std::unique_ptr<Controller> make_fuzzy(const Problem& p, const ConfigNode& node) {
  return std::make_unique<Fuzzy>(p, node);
}

}  // namespace mdp::controllers
