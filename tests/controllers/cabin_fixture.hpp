#pragma once
// Loads examples/cabin/paper.yaml and asks its named controllers for decisions at hand-made states.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "mdp/plugins/all.hpp"
#include "mdp/problem.hpp"

namespace mdp::test {

inline std::string paper_yaml() { return std::string(MDP_SOURCE_DIR) + "/examples/cabin/paper.yaml"; }

struct Decision {
  double v_i, T_i, A_r;
};

class CabinTest : public ::testing::Test {
 protected:
  void SetUp() override { load({}); }
  void load(const std::vector<std::string>& sets) {
    registry = std::make_unique<Registry>();
    register_all_plugins(*registry);
    std::vector<Override> ov;
    for (const auto& s : sets) ov.push_back(parse_override(s));
    problem = Problem::load(paper_yaml(), *registry, std::move(ov));
  }
  /// The decision of controller `name` at state (T_c, T_m, T_amb) after last action `last_flow`.
  Decision decide(Controller& c, double t_c, double t_m, double t_amb, double last_flow = 1) {
    auto ep = problem->make_episode();
    problem->reset(ep, std::vector<double>{t_c, t_m, t_amb});
    ep.action[problem->actions().dim_index("v_i")] = last_flow;
    const auto a = c.act(problem->observe(ep));
    const auto& A = problem->actions();
    return {A.value(a, A.dim_index("v_i")), A.value(a, A.dim_index("T_i")), A.value(a, A.dim_index("A_r"))};
  }
  Decision decide(const std::string& name, double t_c, double t_m, double t_amb, double last_flow = 1) {
    auto c = problem->make_named_controller(name);
    return decide(*c, t_c, t_m, t_amb, last_flow);
  }
  std::unique_ptr<Registry> registry;
  std::shared_ptr<const Problem> problem;
};

/// Snaps to the nearest of `values` (ties to the lower), as docs/controllers.md states.
inline double nearest(double v, const std::vector<double>& values) {
  double best = values.front();
  for (double x : values)
    if (std::fabs(x - v) < std::fabs(best - v) || (std::fabs(x - v) == std::fabs(best - v) && x < best)) best = x;
  return best;
}
inline const std::vector<double> fans{1, 34, 67, 100};
inline const std::vector<double> vents{7, 20.25, 33.5, 46.75, 60};

}  // namespace mdp::test
