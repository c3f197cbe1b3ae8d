#pragma once
// Loads example problems through the YAML plugin path (the registry of every bundled module).
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "mdp/cabin/thermal_transition.hpp"
#include "mdp/plugins/all.hpp"
#include "mdp/problem.hpp"

namespace cabin_test {

inline std::string example(const std::string& rel) { return std::string(MDP_SOURCE_DIR) + "/examples/" + rel; }

inline std::string read_text(const std::string& file) {
  std::ifstream in(file);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// A registry and a problem that points into it (the registry must outlive the problem).
struct Loaded {
  std::unique_ptr<mdp::Registry> registry = std::make_unique<mdp::Registry>();
  std::shared_ptr<const mdp::Problem> problem;
  const mdp::Problem& operator*() const { return *problem; }
  const mdp::Problem* operator->() const { return problem.get(); }
  const mdp::cabin::ThermalNetworkTransition& transition() const {
    return dynamic_cast<const mdp::cabin::ThermalNetworkTransition&>(problem->transition());
  }
};

inline Loaded load(const std::string& file, const std::vector<std::string>& sets = {}) {
  Loaded l;
  mdp::register_all_plugins(*l.registry);
  std::vector<mdp::Override> ov;
  for (const auto& s : sets) ov.push_back(mdp::parse_override(s));
  l.problem = mdp::Problem::load(file, *l.registry, std::move(ov));
  return l;
}

inline Loaded load_text(const std::string& text, const std::string& name) {
  Loaded l;
  mdp::register_all_plugins(*l.registry);
  l.problem = mdp::Problem::load_string(text, name, *l.registry);
  return l;
}

/// Action index from values, e.g. {100, 7, 0}.
inline std::size_t action(const mdp::Problem& p, std::vector<double> values) { return *p.actions().find(values); }

inline std::size_t index_of(const std::vector<std::string>& names, const std::string& n) {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == n) return i;
  throw std::runtime_error("no name " + n);
}

}  // namespace cabin_test
