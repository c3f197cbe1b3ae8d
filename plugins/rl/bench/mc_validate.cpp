// mdp-rl-mc-validate: Sutton & Barto's Mountain Car experiments with our sarsa-lambda learner.
//   Figure 10.2: one-step semi-gradient Sarsa (lambda = 0), alpha = 0.1/8, 0.2/8, 0.5/8: steps per episode.
//   Figure 12.10: Sarsa(lambda) with replacing traces: steps per episode over the first 50 episodes.
// Settings from examples/mountaincar/mountaincar.yaml (8 tilings of 8 x 8, asymmetric offsets,
// epsilon 0, Q = 0, gamma 1), alpha and lambda as listed; episodes capped at the problem's horizon.
//   mdp-rl-mc-validate MOUNTAINCAR.yaml [--runs R] [--episodes E]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "mdp/evaluate.hpp"
#include "mdp/plugins/all.hpp"
#include "mdp/plugins/rl/sarsa.hpp"
#include "mdp/problem.hpp"

int main(int argc, char** argv) {
  using namespace mdp;
  try {
    if (argc < 2) {
      std::fprintf(stderr, "usage: %s MOUNTAINCAR.yaml [--runs R] [--episodes E]\n", argv[0]);
      return 2;
    }
    int runs = 100;
    long episodes = 500;
    for (int i = 2; i + 1 < argc; i += 2) {
      const std::string a = argv[i];
      if (a == "--runs") runs = std::atoi(argv[i + 1]);
      else if (a == "--episodes") episodes = std::atol(argv[i + 1]);
      else throw Error("unknown argument " + a);
    }
    Registry reg;
    register_all_plugins(reg);
    auto p = Problem::load(argv[1], reg);
    auto solver = p->make_solver();
    const auto& cfg = dynamic_cast<const rl::SarsaLambdaSolver&>(*solver).config();
    struct Setting {
      double lambda, alpha8;
    };
    const std::vector<Setting> settings = {{0.0, 0.1}, {0.0, 0.2}, {0.0, 0.5}, {0.9, 0.5}, {0.9, 1.0},
                                           {0.9, 1.5}, {0.95, 0.5}, {0.95, 1.0}, {0.95, 1.5}};
    fmt::print("{} runs x {} episodes, step cap {} per episode, {} tilings\n", runs, episodes, p->horizon(),
               rl::TileCoder(cfg.tiles, p->state_space(), p->actions()).tilings());
    fmt::print("{:>7} {:>8} {:>16} {:>18} {:>18} {:>8}\n", "lambda", "alpha*8", "first 50 (±ci95)", "episodes 451-500",
               "episode 500", "capped");
    for (const auto& s : settings) {
      std::vector<double> first50, last50, at500;
      long capped = 0;
      for (int r = 0; r < runs; ++r) {
        auto set = cfg.settings;
        set.lambda = s.lambda;
        set.alpha = s.alpha8 / 8.0;
        set.gamma = 1.0;
        rl::SarsaLearner l(*p, rl::TileCoder(cfg.tiles, p->state_space(), p->actions()), set);
        const std::uint64_t base = derive_seed(p->solver_seed(), static_cast<std::uint64_t>(r));
        Rng starts(derive_seed(base, 1)), explore(derive_seed(base, 2));
        Episode ep = p->make_episode(derive_seed(base, 3));
        std::vector<double> x0(p->state_space().size());
        double f = 0, lst = 0, last = 0;
        for (long e = 0; e < episodes; ++e) {
          p->sample_start(starts, x0);
          const double steps = -l.run_episode(ep, x0, 0.0, explore);
          if (steps >= p->horizon()) ++capped;
          if (e < 50) f += steps / 50.0;
          if (e >= episodes - 50) lst += steps / 50.0;
          last = steps;
        }
        first50.push_back(f);
        last50.push_back(lst);
        at500.push_back(last);
      }
      const auto a = aggregate(first50), b = aggregate(last50), c = aggregate(at500);
      fmt::print("{:>7} {:>8} {:>9.1f} ±{:<5.1f} {:>11.1f} ±{:<5.1f} {:>11.1f} ±{:<5.1f} {:>8}\n", s.lambda, s.alpha8,
                 a.mean, a.ci95, b.mean, b.ci95, c.mean, c.ci95, capped);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  return 0;
}
