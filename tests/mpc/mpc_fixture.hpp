#pragma once
// Problems for the mpc tests: the DP tests' tiny integrator and the paper's cabin, with an `mpc`
// controller section given as YAML text.
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "mdp/mpc/controller.hpp"
#include "mdp/plugins/all.hpp"
#include "mdp/problem.hpp"
#include "tiny_problem.hpp"

namespace mdp::mpc::testing {

inline std::string example(const std::string& rel) { return std::string(MDP_SOURCE_DIR) + "/examples/" + rel; }

/// A registry (with the tiny problem's plugins) and problems that point into it.
struct Fixture {
  std::unique_ptr<Registry> registry = std::make_unique<Registry>();
  Fixture() { dp::testing::register_test_plugins(*registry); }

  /// The tiny integrator with `controllers: {mpc: {CONTROLLER}}`.
  std::shared_ptr<const Problem> tiny(const std::string& controller, double gain = 1.0, int horizon = 7,
                                      double penalty = -0.5) {
    return Problem::load_string(
        dp::testing::tiny_yaml(gain, horizon, penalty) + "controllers:\n  mpc: {" + controller + "}\n", "tiny.yaml",
        *registry);
  }
  /// examples/cabin/paper.yaml with one more controller, `m: {type: mpc}`, its keys set by
  /// overrides (`controllers.m.horizon=6`).
  std::shared_ptr<const Problem> cabin(const std::vector<std::string>& sets) {
    std::vector<Override> ov;
    for (const auto& s : sets) ov.push_back(parse_override(s));
    std::ifstream in(example("cabin/paper.yaml"));
    std::stringstream text;
    text << in.rdbuf();
    std::string yaml = text.str();
    const std::string section = "\ncontrollers:\n";
    const auto at = yaml.find(section);
    if (at == std::string::npos) throw Error("paper.yaml has no controllers section");
    yaml.insert(at + section.size(), "  m: {type: mpc}\n");
    return Problem::load_string(yaml, "paper.yaml", *registry, std::move(ov), example("cabin"));
  }
};

inline std::unique_ptr<MpcController> controller(const Problem& p, const std::string& name = "mpc") {
  auto c = p.make_named_controller(name);
  auto* m = dynamic_cast<MpcController*>(c.get());
  if (!m) throw Error("not an mpc controller");
  c.release();
  return std::unique_ptr<MpcController>(m);
}

/// The closed-loop return of `c` from x0 over the whole episode.
inline double rollout(const Problem& p, Controller& c, std::span<const double> x0) {
  Episode ep = p.make_episode(1);
  p.reset(ep, x0);
  c.reset();
  double ret = 0.0;
  for (int t = 0; t < p.horizon() && !ep.terminated; ++t) {
    auto obs = p.observe(ep);
    ret += p.step(ep, c.act(obs)).reward;
  }
  return ret;
}

}  // namespace mdp::mpc::testing
