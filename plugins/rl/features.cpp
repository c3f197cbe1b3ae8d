// Derived features for tile coding (see features.hpp), expressions compiled by muparser.
#include "mdp/rl/features.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include <fmt/format.h>
#include <muParser.h>

#include "mdp/error.hpp"

namespace mdp::rl {
namespace {

bool contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

std::vector<std::string> all_names(const FeatureScope& s) {
  std::vector<std::string> n = s.state;
  n.insert(n.end(), s.sensors.begin(), s.sensors.end());
  n.insert(n.end(), s.actions.begin(), s.actions.end());
  return n;
}

std::string known(const FeatureScope& s) {
  return fmt::format("state: {}; sensors: {}; last action: {}", fmt::join(s.state, ", "), fmt::join(s.sensors, ", "),
                     fmt::join(s.actions, ", "));
}

// An assignment ("x = 1", "x += 1") would write into the parser's variables: refused.
bool has_assignment(const std::string& e) {
  for (std::size_t i = 0; i < e.size(); ++i) {
    if (e[i] != '=') continue;
    const char prev = i > 0 ? e[i - 1] : ' ', next = i + 1 < e.size() ? e[i + 1] : ' ';
    if (next == '=') {
      ++i;  // "=="
      continue;
    }
    if (prev != '<' && prev != '>' && prev != '!') return true;
  }
  return false;
}

// Defines the scope's names (state, then sensors, then actions; a name already defined keeps its
// first meaning; a name muparser cannot spell is not defined) on slots of vars.
void define_scope(mu::Parser& p, const FeatureScope& s, double* vars) {
  std::size_t k = 0;
  std::vector<std::string> seen;
  for (const auto* list : {&s.state, &s.sensors, &s.actions})
    for (const auto& name : *list) {
      double* slot = vars + k++;
      if (contains(seen, name)) continue;
      seen.push_back(name);
      try {
        p.DefineVar(name, slot);
      } catch (const mu::ParserError&) {}
    }
}

std::string parser_message(const mu::ParserError& e, const std::string& expr, const FeatureScope& s) {
  if (e.GetCode() == mu::ecUNASSIGNABLE_TOKEN || e.GetCode() == mu::ecUNEXPECTED_VAR)
    return fmt::format("'{}': unknown name '{}' at character {}{} (names: {})", expr, e.GetToken(), e.GetPos() + 1,
                       did_you_mean(e.GetToken(), all_names(s)), known(s));
  return fmt::format("'{}': {} (at character {})", expr, e.GetMsg(), e.GetPos() + 1);
}

// Compiles `expr` onto vars (the first Eval builds the bytecode, so later ones allocate nothing);
// throws Error with the reason.
std::unique_ptr<mu::Parser> compile(const std::string& expr, const FeatureScope& s, double* vars) {
  if (has_assignment(expr)) throw Error(fmt::format("'{}': assignments are not allowed in a feature", expr));
  auto p = std::make_unique<mu::Parser>();
  define_scope(*p, s, vars);
  try {
    p->SetExpr(expr);
    p->Eval();
    if (p->GetNumResults() != 1) throw Error(fmt::format("'{}': one expression per feature (no commas)", expr));
  } catch (const mu::ParserError& e) {
    throw Error(parser_message(e, expr, s));
  }
  return p;
}

bool uses_sensor(const mu::Parser& p, const FeatureScope& s) {
  for (const auto& [name, ptr] : p.GetUsedVar())
    if (contains(s.sensors, name) && !contains(s.state, name)) return true;
  return false;
}

// {observation: NAME}: a component of the problem's declared observation, as the sensor or
// expression feature it is (so policy files carry it like any other feature).
FeatureSpec observation_feature(const std::string& name, const ConfigNode& f, const Problem& p) {
  using Kind = ObservationComponent::Kind;
  const std::string wanted = f.string("observation");
  const auto& spec = p.observation();
  if (!spec.declared) f.fail("observation", "the problem declares no observation: section");
  const auto names = spec.names();
  const auto it = std::find(names.begin(), names.end(), wanted);
  if (it == names.end())
    f.fail("observation", fmt::format("'{}' is not in the problem's observation{} (observation: {})", wanted,
                                      did_you_mean(wanted, names), fmt::join(names, ", ")));
  const auto& c = spec.components[static_cast<std::size_t>(it - names.begin())];
  switch (c.kind) {
    case Kind::sensor:
      return {name, true, p.sensor_names()[c.index]};
    case Kind::feature:
      return {name, false, c.expr};
    case Kind::state:
      return {name, false, p.state_space()[c.index].name};
    case Kind::last_action:
      return {name, false, p.actions().dim(c.index).name};
    case Kind::signal:
      f.fail("observation",
             fmt::format("the signal '{}' cannot be tiled: a learner's features see no signals", wanted));
    case Kind::time_left:
      break;
  }
  f.fail("observation", "time_left cannot be tiled: a learner's features see no time");
}

}  // namespace

FeatureScope FeatureScope::of(const Problem& p) {
  FeatureScope s;
  s.state = p.state_space().names();
  s.sensors = p.sensor_names();
  s.actions = p.actions().names();
  return s;
}

std::vector<std::string> feature_names(const std::vector<FeatureSpec>& specs) {
  std::vector<std::string> n;
  for (const auto& f : specs) n.push_back(f.name);
  return n;
}

std::vector<FeatureSpec> read_features(const ConfigNode& n, const Problem& p) {
  const FeatureScope scope = FeatureScope::of(p);
  const ConfigNode m = n.child("features");
  std::vector<FeatureSpec> out;
  for (const auto& name : m.keys()) {
    if (contains(scope.state, name))
      m.fail(name, fmt::format("feature '{}' would shadow the state variable '{}': name it otherwise", name, name));
    if (contains(scope.actions, name))
      m.fail(name, fmt::format("feature '{}' would shadow the action dimension '{}': name it otherwise", name, name));
    const ConfigNode f = m.child(name);
    if (f.has("observation")) {
      out.push_back(observation_feature(name, f, p));
      f.finish();
      continue;
    }
    FeatureSpec s{name, f.has("sensor"), {}};
    if (s.sensor == f.has("expr")) f.fail("a feature is either {expr: \"...\"}, {sensor: NAME} or {observation: NAME}");
    if (s.sensor) {
      s.text = f.string("sensor");
      if (!p.find_sensor(s.text))
        f.fail("sensor", fmt::format("unknown sensor '{}'{} (sensors: {})", s.text, did_you_mean(s.text, scope.sensors),
                                     fmt::join(scope.sensors, ", ")));
    } else {
      s.text = f.string("expr");
      std::vector<double> vars(all_names(scope).size(), 0.0);
      try {
        compile(s.text, scope, vars.data());
      } catch (const Error& e) {
        f.fail("expr", e.what());
      }
    }
    f.finish();
    out.push_back(std::move(s));
  }
  m.finish();
  return out;
}

FeatureEvaluator::FeatureEvaluator() = default;
FeatureEvaluator::FeatureEvaluator(FeatureEvaluator&&) noexcept = default;
FeatureEvaluator& FeatureEvaluator::operator=(FeatureEvaluator&&) noexcept = default;
FeatureEvaluator::~FeatureEvaluator() = default;

FeatureEvaluator::FeatureEvaluator(std::vector<FeatureSpec> specs, const FeatureScope& scope)
    : specs_(std::move(specs)),
      n_state_(scope.state.size()),
      n_sensors_(scope.sensors.size()),
      n_actions_(scope.actions.size()),
      vars_(n_state_ + n_sensors_ + n_actions_, 0.0) {
  for (const auto& f : specs_) {
    if (f.sensor) {
      const auto it = std::find(scope.sensors.begin(), scope.sensors.end(), f.text);
      if (it == scope.sensors.end()) throw Error(fmt::format("feature '{}': unknown sensor '{}'", f.name, f.text));
      parsers_.push_back(nullptr);
      sensor_.push_back(static_cast<std::size_t>(it - scope.sensors.begin()));
      needs_sensors_ = true;
      continue;
    }
    try {
      parsers_.push_back(compile(f.text, scope, vars_.data()));
    } catch (const Error& e) {
      throw Error(fmt::format("feature '{}': {}", f.name, e.what()));
    }
    sensor_.push_back(0);
    needs_sensors_ = needs_sensors_ || uses_sensor(*parsers_.back(), scope);
  }
}

void FeatureEvaluator::compute(std::span<const double> x, std::span<const double> sensors,
                               std::span<const double> last_action, std::span<double> out) {
  if (x.size() != n_state_ || last_action.size() != n_actions_ || (needs_sensors_ && sensors.size() != n_sensors_) ||
      out.size() != n_state_ + specs_.size())
    throw Error("derived features: input sizes differ from the problem's");
  double* const v = vars_.data();
  std::copy(x.begin(), x.end(), out.begin());
  std::copy(x.begin(), x.end(), v);
  if (needs_sensors_) std::copy(sensors.begin(), sensors.end(), v + n_state_);
  std::copy(last_action.begin(), last_action.end(), v + n_state_ + n_sensors_);
  for (std::size_t i = 0; i < specs_.size(); ++i) {
    const double f = parsers_[i] ? parsers_[i]->Eval() : sensors[sensor_[i]];
    if (!std::isfinite(f))
      throw NumericError(
          fmt::format("feature '{}' is {} (not finite); check its expression '{}'", specs_[i].name, f, specs_[i].text));
    out[n_state_ + i] = f;
  }
}

}  // namespace mdp::rl
