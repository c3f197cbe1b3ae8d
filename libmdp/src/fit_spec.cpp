// The `fit:` section (fit_spec.hpp).
#include "mdp/fit_spec.hpp"

#include <cmath>

#include <fmt/format.h>

#include "mdp/space.hpp"

namespace mdp {
namespace {

void check_continuous(const ConfigNode& node, const SearchDim& d, const std::string& what) {
  if (d.scale == SearchDim::Scale::choice || d.integer)
    throw ConfigError(fmt::format("{}: {}.{}: {} are continuous: give [min, max] or {{range, scale}}", d.where,
                                  node.path(), d.key, what));
}

FitOutput read_output(const ConfigNode& outputs, const std::string& name, const StateSpace& state,
                      const std::vector<std::string>& sensors) {
  FitOutput o;
  o.name = name;
  o.where = outputs.where(name);
  if (auto i = state.find(name)) {
    o.index = *i;
  } else {
    std::size_t s = 0;
    while (s < sensors.size() && sensors[s] != name) ++s;
    if (s == sensors.size()) {
      auto all = state.names();
      all.insert(all.end(), sensors.begin(), sensors.end());
      outputs.fail(name, fmt::format("'{}' is neither a state variable nor a sensor{}", name, did_you_mean(name, all)));
    }
    o.source = FitOutput::Source::sensor;
    o.index = s;
  }
  const auto e = outputs.child(name);
  if (e.has("sigma") == e.has("weight")) e.fail("give one of sigma (the noise's standard deviation) or weight");
  o.weight =
      e.has("sigma") ? 1.0 / std::pow(e.number("sigma", Range::positive()), 2) : e.number("weight", Range::positive());
  e.finish();
  return o;
}

FitInitial read_initial(const ConfigNode& initial, const std::string& name, const StateSpace& state) {
  FitInitial r;
  r.variable = name;
  r.where = initial.where(name);
  const auto i = state.find(name);
  if (!i) initial.fail(name, fmt::format("'{}' is not a state variable{}", name, did_you_mean(name, state.names())));
  r.index = *i;
  if (initial.is_map_at(name) && !initial.child(name).has("range")) {
    const auto e = initial.child(name);
    if (e.has("from") == e.has("value")) e.fail("give one of range, from (a column) or value");
    if (e.has("from")) {
      r.rule = FitInitial::Rule::from_column;
      r.column = e.string("from");
    } else {
      r.rule = FitInitial::Rule::fixed;
      r.value = e.number("value");
    }
    e.finish();
    return r;
  }
  r.rule = FitInitial::Rule::estimate;
  r.range = read_search_dim(initial, name);
  check_continuous(initial, r.range, "estimated start states");
  return r;
}

}  // namespace

std::vector<const FitInitial*> FitSpec::estimated_initial() const {
  std::vector<const FitInitial*> out;
  for (const auto& i : initial)
    if (i.rule == FitInitial::Rule::estimate) out.push_back(&i);
  return out;
}

FitSpec read_fit_spec(const ConfigNode& section, const StateSpace& state, const std::vector<std::string>& sensors) {
  FitSpec spec;
  spec.where = section.where();
  spec.parameters = read_search_space(section.child("parameters"));
  for (const auto& d : spec.parameters) check_continuous(section.child("parameters"), d, "fitted parameters");
  const auto outputs = section.child("outputs");
  for (const auto& k : outputs.keys()) spec.outputs.push_back(read_output(outputs, k, state, sensors));
  if (spec.outputs.empty()) outputs.fail("name at least one measured output");
  outputs.finish();
  const auto initial = section.optional_child("initial");
  for (const auto& k : initial.keys()) spec.initial.push_back(read_initial(initial, k, state));
  initial.finish();
  if (spec.parameters.empty() && spec.estimated_initial().empty())
    section.fail("parameters", "name at least one parameter to estimate");
  return spec;
}

}  // namespace mdp
