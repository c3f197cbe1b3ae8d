// mdp-rl-mc-validate: Sutton & Barto's Mountain Car experiments with our tile-coded learners.
//   Figure 10.2: one-step semi-gradient Sarsa (lambda = 0), alpha = 0.1/8, 0.2/8, 0.5/8: steps per episode.
//   Figure 12.10: Sarsa(lambda) with replacing traces: steps per episode over the first 50 episodes.
//   Figure 12.11: true online Sarsa(lambda) against Sarsa(lambda): steps over the first 20 episodes.
// Settings from examples/mountaincar/mountaincar.yaml (8 tilings of 8 x 8, asymmetric offsets,
// epsilon 0, Q = 0, gamma 1), alpha and lambda as listed; episodes capped at the problem's horizon.
//   mdp-rl-mc-validate MOUNTAINCAR.yaml [--runs R] [--episodes E] [--solver NAME] [--epsilon E]
//                      [--traces replacing|accumulating] [--settings LAMBDA:ALPHA8,...]
// NAME: sarsa-lambda (default), q-lambda, expected-sarsa, true-online-sarsa.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "mdp/evaluate.hpp"
#include "mdp/plugins/all.hpp"
#include "mdp/problem.hpp"
#include "mdp/rl/td_learner.hpp"
#include "mdp/rl/td_solver.hpp"
#include "mdp/rl/training.hpp"

namespace {

struct Setting {
  double lambda, alpha8;
};

std::vector<Setting> parse_settings(const std::string& s) {
  std::vector<Setting> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) {
    const auto colon = item.find(':');
    if (colon == std::string::npos) throw mdp::Error("--settings: give LAMBDA:ALPHA8 pairs, e.g. 0.9:0.5,0.9:1.0");
    out.push_back({std::atof(item.substr(0, colon).c_str()), std::atof(item.substr(colon + 1).c_str())});
  }
  return out;
}

// Runs one learner of the named kind for all episodes; returns steps per episode.
template <class L>
std::vector<double> run(L& l, const mdp::Problem& p, std::uint64_t base, long episodes, double epsilon) {
  using namespace mdp;
  Rng starts(derive_seed(base, 1)), explore(derive_seed(base, 2));
  Episode ep = p.make_episode(derive_seed(base, 3));
  std::vector<double> x0(p.state_space().size()), steps;
  for (long e = 0; e < episodes; ++e) {
    p.sample_start(starts, x0);
    const long before = l.stats().steps;
    l.run_episode(ep, x0, epsilon, explore);
    steps.push_back(static_cast<double>(l.stats().steps - before));
  }
  return steps;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace mdp;
  try {
    if (argc < 2) {
      std::fprintf(stderr,
                   "usage: %s MOUNTAINCAR.yaml [--runs R] [--episodes E] [--solver NAME] [--epsilon E] "
                   "[--traces replacing|accumulating] [--settings LAMBDA:ALPHA8,...]\n",
                   argv[0]);
      return 2;
    }
    int runs = 100;
    long episodes = 500;
    std::string solver = "sarsa-lambda", traces;
    double epsilon = 0.0;
    std::vector<Setting> settings = {{0.0, 0.1}, {0.0, 0.2},  {0.0, 0.5},  {0.9, 0.5}, {0.9, 1.0},
                                     {0.9, 1.5}, {0.95, 0.5}, {0.95, 1.0}, {0.95, 1.5}};
    for (int i = 2; i + 1 < argc; i += 2) {
      const std::string a = argv[i];
      if (a == "--runs")
        runs = std::atoi(argv[i + 1]);
      else if (a == "--episodes")
        episodes = std::atol(argv[i + 1]);
      else if (a == "--solver")
        solver = argv[i + 1];
      else if (a == "--epsilon")
        epsilon = std::atof(argv[i + 1]);
      else if (a == "--traces")
        traces = argv[i + 1];
      else if (a == "--settings")
        settings = parse_settings(argv[i + 1]);
      else
        throw Error("unknown argument " + a);
    }
    if (episodes < 50) throw Error("--episodes: at least 50");
    rl::TdAlgorithm algo = rl::TdAlgorithm::sarsa;
    bool found = false;
    for (auto a : {rl::TdAlgorithm::sarsa, rl::TdAlgorithm::q_lambda, rl::TdAlgorithm::expected_sarsa,
                   rl::TdAlgorithm::true_online_sarsa})
      if (rl::algorithm_name(a) == solver) {
        algo = a;
        found = true;
      }
    if (!found) throw Error("--solver: one of sarsa-lambda, q-lambda, expected-sarsa, true-online-sarsa");
    Registry reg;
    register_all_plugins(reg);
    auto p = Problem::load(argv[1], reg);
    auto cfg = rl::LearningConfig::read(*p, ConfigNode::load_file(p->source_file()).child("solver"));
    if (!traces.empty()) cfg.settings.accumulating = traces == "accumulating";
    const std::string trace_name = algo == rl::TdAlgorithm::true_online_sarsa ? "dutch"
                                   : cfg.settings.accumulating                ? "accumulating"
                                                                              : "replacing";
    fmt::print("{} ({} traces), epsilon {}: {} runs x {} episodes, step cap {} per episode, {} tilings\n", solver,
               trace_name, epsilon, runs, episodes, p->horizon(),
               rl::TileCoder(cfg.tiles, p->state_space(), p->actions()).tilings());
    fmt::print("{:>7} {:>8} {:>16} {:>18} {:>18} {:>8} {:>16} {:>9}\n", "lambda", "alpha*8", "first 50 (±ci95)",
               fmt::format("episodes {}-{}", episodes - 49, episodes), fmt::format("episode {}", episodes), "capped",
               "first 20", "diverged");
    for (const auto& s : settings) {
      std::vector<double> first50, last50, at_end, first20;
      long capped = 0, diverged = 0;
      for (int r = 0; r < runs; ++r) {
        auto set = cfg.settings;
        set.lambda = s.lambda;
        set.alpha = s.alpha8 / 8.0;
        set.gamma = 1.0;
        const std::uint64_t base = derive_seed(p->solver_seed(), static_cast<std::uint64_t>(r));
        rl::TileCoder coder(cfg.tiles, p->state_space(), p->actions());
        std::vector<double> steps;
        try {
          rl::TdLearner l(*p, coder, set, algo);
          steps = run(l, *p, base, episodes, epsilon);
        } catch (const NumericError&) {  // a diverged run is counted, and left out of the means
          ++diverged;
          continue;
        }
        double f = 0, f20 = 0, lst = 0;
        for (long e = 0; e < episodes; ++e) {
          const double n = steps[static_cast<std::size_t>(e)];
          if (n >= p->horizon()) ++capped;
          if (e < 50) f += n / 50.0;
          if (e < 20) f20 += n / 20.0;
          if (e >= episodes - 50) lst += n / 50.0;
        }
        first50.push_back(f);
        first20.push_back(f20);
        last50.push_back(lst);
        at_end.push_back(steps.back());
      }
      if (first50.empty()) {
        fmt::print("{:>7} {:>8} {:>16} {:>18} {:>18} {:>8} {:>16} {:>9}\n", s.lambda, s.alpha8, "-", "-", "-", "-", "-",
                   diverged);
        continue;
      }
      const auto a = aggregate(first50), b = aggregate(last50), c = aggregate(at_end), d = aggregate(first20);
      fmt::print(
          "{:>7} {:>8} {:>9.1f} ±{:<5.1f} {:>11.1f} ±{:<5.1f} {:>11.1f} ±{:<5.1f} {:>8} {:>9.1f} ±{:<5.1f} {:>9}\n",
          s.lambda, s.alpha8, a.mean, a.ci95, b.mean, b.ci95, c.mean, c.ci95, capped, d.mean, d.ci95, diverged);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  return 0;
}
