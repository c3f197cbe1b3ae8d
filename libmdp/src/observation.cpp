// The declared observation (observation.hpp); feature expressions compiled by muparser.
#include "mdp/observation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <muParser.h>

#include "mdp/error.hpp"

namespace mdp {
namespace {

using Kind = ObservationComponent::Kind;

bool contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

std::vector<std::string> all_names(const ObservationScope& s) {
  std::vector<std::string> n = s.state;
  n.insert(n.end(), s.sensors.begin(), s.sensors.end());
  n.insert(n.end(), s.actions.begin(), s.actions.end());
  n.insert(n.end(), s.signals.begin(), s.signals.end());
  return n;
}

// An assignment ("x = 1", "x += 1") would write into the parser's variables: refused.
bool has_assignment(const std::string& e) {
  for (std::size_t i = 0; i < e.size(); ++i) {
    if (e[i] != '=') continue;
    const char prev = i > 0 ? e[i - 1] : ' ', next = i + 1 < e.size() ? e[i + 1] : ' ';
    if (next == '=') {
      ++i;
      continue;
    }
    if (prev != '<' && prev != '>' && prev != '!') return true;
  }
  return false;
}

// The scope's names on slots of vars (a name already defined keeps its first meaning).
void define_scope(mu::Parser& p, const ObservationScope& s, double* vars) {
  std::size_t k = 0;
  std::vector<std::string> seen;
  for (const auto* list : {&s.state, &s.sensors, &s.actions, &s.signals})
    for (const auto& name : *list) {
      double* slot = vars + k++;
      if (contains(seen, name)) continue;
      seen.push_back(name);
      try {
        p.DefineVar(name, slot);
      } catch (const mu::ParserError&) {}  // a name muparser cannot spell is not usable in expressions
    }
}

// Compiles expr onto vars (the first Eval builds the bytecode, so later ones allocate nothing).
std::unique_ptr<mu::Parser> compile(const std::string& expr, const ObservationScope& s, double* vars) {
  if (has_assignment(expr)) throw Error(fmt::format("'{}': assignments are not allowed in a feature", expr));
  auto p = std::make_unique<mu::Parser>();
  define_scope(*p, s, vars);
  try {
    p->SetExpr(expr);
    p->Eval();
    if (p->GetNumResults() != 1) throw Error(fmt::format("'{}': one expression per feature (no commas)", expr));
  } catch (const mu::ParserError& e) {
    if (e.GetCode() == mu::ecUNASSIGNABLE_TOKEN || e.GetCode() == mu::ecUNEXPECTED_VAR)
      throw Error(fmt::format("'{}': unknown name '{}' at character {}{} (names: {})", expr, e.GetToken(),
                              e.GetPos() + 1, did_you_mean(e.GetToken(), all_names(s)), fmt::join(all_names(s), ", ")));
    throw Error(fmt::format("'{}': {} (at character {})", expr, e.GetMsg(), e.GetPos() + 1));
  }
  return p;
}

void bounds(const ConfigNode& n, ObservationComponent& c) {
  c.min = n.number("min");
  c.max = n.number("max");
  if (!(c.min < c.max)) n.fail("max", fmt::format("max ({}) must exceed min ({})", c.max, c.min));
}

void add(const ConfigNode& section, std::vector<ObservationComponent>& out, ObservationComponent c) {
  for (const auto& o : out)
    if (o.name == c.name) section.fail(c.name, fmt::format("'{}' appears twice in the observation", c.name));
  out.push_back(std::move(c));
}

void read_state(const ConfigNode& n, const StateSpace& state, std::vector<ObservationComponent>& out) {
  const auto names = n.has("state") ? n.strings("state") : state.names();
  for (const auto& name : names) {
    const auto d = state.find(name);
    if (!d)
      n.fail("state", fmt::format("unknown state variable '{}'{} (state: {})", name, did_you_mean(name, state.names()),
                                  fmt::join(state.names(), ", ")));
    add(n, out, {name, Kind::state, *d, {}, state[*d].min, state[*d].max});
  }
}

void read_signals(const ConfigNode& n, const ObservationScope& scope, std::vector<ObservationComponent>& out) {
  const auto names = n.has("signals") ? n.strings("signals") : scope.signals;
  for (const auto& name : names) {
    const auto it = std::find(scope.signals.begin(), scope.signals.end(), name);
    if (it == scope.signals.end())
      n.fail("signals",
             fmt::format("unknown signal '{}'{} (signals: {})", name, did_you_mean(name, scope.signals),
                         scope.signals.empty() ? "none" : fmt::format("{}", fmt::join(scope.signals, ", "))));
    const auto k = static_cast<std::size_t>(it - scope.signals.begin());
    add(n, out, {name, Kind::signal, k, {}, scope.signal_min[k], scope.signal_max[k]});
  }
}

void read_sensors(const ConfigNode& n, const ObservationScope& scope, std::vector<ObservationComponent>& out) {
  const auto m = n.optional_child("sensors");
  for (const auto& name : m.keys()) {
    const auto it = std::find(scope.sensors.begin(), scope.sensors.end(), name);
    if (it == scope.sensors.end())
      m.fail(name, fmt::format("unknown sensor '{}'{} (sensors: {})", name, did_you_mean(name, scope.sensors),
                               fmt::join(scope.sensors, ", ")));
    const auto s = m.child(name);
    ObservationComponent c{name, Kind::sensor, static_cast<std::size_t>(it - scope.sensors.begin()), {}, 0, 0};
    bounds(s, c);
    s.finish();
    add(m, out, std::move(c));
  }
  m.finish();
}

void read_features(const ConfigNode& n, const ObservationScope& scope, std::vector<ObservationComponent>& out) {
  const auto m = n.optional_child("features");
  std::vector<double> vars(all_names(scope).size(), 0.0);
  for (const auto& name : m.keys()) {
    if (contains(scope.state, name) || contains(scope.sensors, name) || contains(scope.actions, name) ||
        contains(scope.signals, name))
      m.fail(name, fmt::format("feature '{}' would shadow a state variable, sensor, action dimension or signal of "
                               "that name: name it otherwise",
                               name));
    const auto f = m.child(name);
    ObservationComponent c{name, Kind::feature, 0, f.string("expr"), 0, 0};
    try {
      compile(c.expr, scope, vars.data());
    } catch (const Error& e) {
      f.fail("expr", e.what());
    }
    bounds(f, c);
    f.finish();
    add(m, out, std::move(c));
  }
  m.finish();
}

}  // namespace

std::vector<std::string> ObservationSpec::names() const {
  std::vector<std::string> n;
  for (const auto& c : components) n.push_back(c.name);
  return n;
}

bool ObservationSpec::needs_sensors() const {
  return std::any_of(components.begin(), components.end(),
                     [](const auto& c) { return c.kind == Kind::sensor || c.kind == Kind::feature; });
}

ObservationSpec read_observation(const ConfigNode& n, const StateSpace& state, const ActionSet& actions,
                                 ObservationScope scope) {
  ObservationSpec spec;
  spec.scope = std::move(scope);
  spec.declared = true;
  read_state(n, state, spec.components);
  read_signals(n, spec.scope, spec.components);
  read_sensors(n, spec.scope, spec.components);
  read_features(n, spec.scope, spec.components);
  if (n.boolean("last_action", false))
    for (std::size_t d = 0; d < actions.dim_count(); ++d) {
      const auto& v = actions.dim(d).values;
      ObservationComponent c{"last_" + actions.dim(d).name, Kind::last_action, d, {}, 0, 0};
      c.min = *std::min_element(v.begin(), v.end());
      c.max = *std::max_element(v.begin(), v.end());
      add(n, spec.components, std::move(c));
    }
  if (n.boolean("time_left", false))
    add(n, spec.components, {"time_left", Kind::time_left, 0, {}, 0.0, spec.scope.horizon * spec.scope.dt});
  if (spec.components.empty()) n.fail("state", "the observation is empty: name at least one component");
  n.finish();
  return spec;
}

ObservationMap::ObservationMap() = default;
ObservationMap::ObservationMap(ObservationMap&&) noexcept = default;
ObservationMap& ObservationMap::operator=(ObservationMap&&) noexcept = default;
ObservationMap::~ObservationMap() = default;

ObservationMap::ObservationMap(const ObservationSpec& spec)
    : components_(spec.components), scope_(spec.scope), vars_(all_names(spec.scope).size(), 0.0) {
  for (const auto& c : components_)
    parsers_.push_back(c.kind == Kind::feature ? compile(c.expr, scope_, vars_.data()) : nullptr);
}

void ObservationMap::compute(const Observation& obs, std::span<double> out) {
  if (out.size() != components_.size())
    throw Error(fmt::format("observation buffer of {} for {} components", out.size(), components_.size()));
  bool vars_set = false;
  for (std::size_t k = 0; k < components_.size(); ++k) {
    const auto& c = components_[k];
    switch (c.kind) {
      case Kind::state:
        out[k] = obs.state[c.index];
        break;
      case Kind::signal:
        out[k] = obs.signals[c.index];
        break;
      case Kind::sensor:
        out[k] = obs.sensors[c.index];
        break;
      case Kind::last_action:
        out[k] = obs.last_action[c.index];
        break;
      case Kind::time_left:
        out[k] = std::max(0, scope_.horizon - obs.step) * scope_.dt;
        break;
      case Kind::feature:
        if (!vars_set) {
          auto v = std::copy(obs.state.begin(), obs.state.end(), vars_.begin());
          v = std::copy(obs.sensors.begin(), obs.sensors.end(), v);
          v = std::copy(obs.last_action.begin(), obs.last_action.end(), v);
          std::copy(obs.signals.begin(), obs.signals.end(), v);
          vars_set = true;
        }
        out[k] = parsers_[k]->Eval();
        if (!std::isfinite(out[k]))
          throw NumericError(fmt::format("step {}: observation feature '{}' = {} — non-finite values are never used",
                                         obs.step, c.name, out[k]));
        break;
    }
  }
}

}  // namespace mdp
