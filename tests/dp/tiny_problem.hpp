#pragma once
// A tiny problem with a known optimum: a 1-D integrator x' = x + gain u, u in {-1, 0, 1}, with a
// second state variable c (the target) that never changes, reward -(x' - c)^2 / 10, and x outside
// [0, 10] absorbing with a fixed penalty. With gain 1 and an 11-point grid every successor of a
// grid point is a grid point, so DP on the grid is exact and must equal brute force.
#include <algorithm>
#include <functional>
#include <limits>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "mdp/plugins/all.hpp"
#include "mdp/problem.hpp"
#include "mdp/registry.hpp"

namespace mdp::dp::testing {

class Integrator final : public Transition {
 public:
  explicit Integrator(double gain) : gain_(gain) {}
  void step(std::span<const double> x, std::span<const double> a, std::span<double> xn, std::span<double>,
            Rng&) const override {
    xn[0] = x[0] + gain_ * a[0];
    xn[1] = x[1];
  }

 private:
  double gain_;
};

class Target final : public Reward {
 public:
  std::vector<std::string> term_names() const override { return {"distance"}; }
  double evaluate(std::span<const double>, std::span<const double>, std::span<const double> xn, std::span<const double>,
                  std::span<double> terms, std::span<double>) const override {
    terms[0] = -(xn[0] - xn[1]) * (xn[0] - xn[1]) / 10.0;
    return terms[0];
  }
  double worst() const override { return -40.0; }
};

inline void register_test_plugins(Registry& r) {
  register_all_plugins(r);
  r.add_transition("test-integrator", "x' = x + gain u", [](const BuildContext&, const ConfigNode& n) {
    return std::make_unique<Integrator>(n.number("gain", 1.0));
  });
  r.add_reward("test-target", "-(x' - c)^2 / 10",
               [](const BuildContext&, const ConfigNode&) { return std::make_unique<Target>(); });
}

inline std::string tiny_yaml(double gain = 1.0, int horizon = 7, double penalty = -0.5, double discount = 1.0) {
  return fmt::format(R"(name: integrator
state:
  - {{name: x, min: 0, max: 10}}
  - {{name: c, min: 0, max: 20}}
actions:
  - {{name: u, values: [-1, 0, 1]}}
dt: 1
horizon: {}
discount: {}
out_of_bounds: {{variables: [x], penalty: {}}}
start: {{type: uniform, ranges: {{x: [0, 10], c: [0, 20]}}}}
scenarios: {{test: {{count: 4, seed: 1}}, train: {{count: 4, seed: 2}}}}
transition: {{type: test-integrator, gain: {}}}
reward: {{type: test-target}}
)",
                     horizon, discount, penalty, gain);
}

/// Best (discounted) return over all action sequences that hold each action `hold` steps (the
/// last block takes what is left), stepping the real problem.
inline double brute_force(const Problem& p, std::span<const double> x0, int hold, double gamma) {
  const int H = p.horizon();
  std::function<double(const Episode&, int)> best = [&](const Episode& ep, int t) -> double {
    if (t >= H || ep.terminated) return 0.0;
    const int len = std::min(hold, H - t);
    double b = -std::numeric_limits<double>::infinity();
    for (std::size_t a = 0; a < p.actions().size(); ++a) {
      Episode e = ep;
      double r = 0.0, g = 1.0;
      for (int j = 0; j < len && !e.terminated; ++j, g *= gamma) r += g * p.step(e, a).reward;
      b = std::max(b, r + g * best(e, t + len));
    }
    return b;
  };
  Episode ep = p.make_episode();
  p.reset(ep, x0);
  return best(ep, 0);
}

}  // namespace mdp::dp::testing
