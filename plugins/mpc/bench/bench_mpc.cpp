// mdp-mpc-bench: CPU time per decision of a controller (meant for `mpc`) on one core, over a few
// training scenarios' episodes, with the episodes' mean reward per step.
//   mdp-mpc-bench PROBLEM.yaml [--controller NAME] [--scenarios N] [--steps K] [--set k=v ...]
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "mdp/controller_spec.hpp"
#include "mdp/mpc/controller.hpp"
#include "mdp/plugins/all.hpp"
#include "mdp/problem.hpp"

namespace {

double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Args {
  std::string problem, controller = "mpc";
  long scenarios = 5, steps = -1;
  std::vector<mdp::Override> overrides;
};

Args parse(int argc, char** argv) {
  Args a;
  a.problem = argv[1];
  for (int i = 2; i < argc; ++i) {
    const std::string s = argv[i];
    if (s == "--controller" && i + 1 < argc)
      a.controller = argv[++i];
    else if (s == "--scenarios" && i + 1 < argc)
      a.scenarios = std::atol(argv[++i]);
    else if (s == "--steps" && i + 1 < argc)
      a.steps = std::atol(argv[++i]);
    else if (s == "--set" && i + 1 < argc)
      a.overrides.push_back(mdp::parse_override(argv[++i]));
    else
      throw mdp::Error("unknown argument " + s);
  }
  return a;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace mdp;
  try {
    if (argc < 2) {
      std::fprintf(stderr, "usage: %s PROBLEM.yaml [--controller NAME] [--scenarios N] [--steps K] [--set k=v ...]\n",
                   argv[0]);
      return 2;
    }
    const Args args = parse(argc, argv);
    Registry reg;
    register_all_plugins(reg);
    const auto p = Problem::load(args.problem, reg, args.overrides);
    auto named = make_controller(*p, args.controller);
    Controller& c = *named.controller;
    const auto* mpc = dynamic_cast<const mpc::MpcController*>(&c);
    Episode ep = p->make_episode(1);
    const auto& scen = p->train_scenarios();
    const long n = std::min<long>(args.scenarios, static_cast<long>(scen.size()));
    const int steps = args.steps > 0 ? static_cast<int>(std::min<long>(args.steps, p->horizon())) : p->horizon();
    double act_seconds = 0.0, worst = 0.0, reward = 0.0;
    long decisions = 0, blocks = 0, model_steps = 0;
    for (long s = 0; s < n; ++s) {
      p->reset(ep, scen[static_cast<std::size_t>(s)]);
      c.reset();
      for (int t = 0; t < steps && !ep.terminated; ++t) {
        const auto obs = p->observe(ep);
        const double t0 = cpu_seconds();
        const std::size_t a = c.act(obs);
        const double dt = cpu_seconds() - t0;
        act_seconds += dt;
        worst = std::max(worst, dt);
        ++decisions;
        if (mpc) blocks += mpc->last_blocks_stepped();
        if (mpc) model_steps += mpc->last_steps_taken();
        reward += p->step(ep, a).reward;
      }
    }
    const std::string setting =
        mpc ? fmt::format(" (horizon {}, block {})", mpc->options().horizon, mpc->options().block) : std::string();
    fmt::print("controller {}{}: {} decisions over {} scenarios x {} steps\n", named.name, setting, decisions, n,
               steps);
    fmt::print("  CPU per decision: mean {:.4f} ms, worst {:.4f} ms\n", 1e3 * act_seconds / decisions, 1e3 * worst);
    if (mpc)
      fmt::print("  blocks stepped per decision: {:.1f}, model steps per decision: {:.0f}\n",
                 static_cast<double>(blocks) / decisions, static_cast<double>(model_steps) / decisions);
    fmt::print("  mean reward per step: {:.6f}\n", reward / decisions);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
