// mdp-rl-td-bench: CPU time per learning step (act + learn + simulate) of every tile-coded learner
// with the problem's solver settings (its solver section, read as sarsa-lambda keys), interleaved
// repetitions (the machine is shared: the minimum over repetitions is the figure to quote).
//   mdp-rl-td-bench PROBLEM.yaml [--episodes N] [--epsilon E] [--repeat R]
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "mdp/plugins/all.hpp"
#include "mdp/problem.hpp"
#include "mdp/rl/td_learner.hpp"
#include "mdp/rl/training.hpp"

namespace {

double ns_per_step(mdp::rl::TdLearner& l, const mdp::Problem& p, long episodes, double epsilon, double& mean_return) {
  using namespace mdp;
  Rng starts(1), explore(2);
  Episode ep = p.make_episode(3);
  std::vector<double> x0(p.state_space().size());
  double ret = 0.0;
  const double t0 = rl::thread_cpu_seconds();
  for (long e = 0; e < episodes; ++e) {
    p.sample_start(starts, x0);
    ret += l.run_episode(ep, x0, epsilon, explore);
  }
  const double s = rl::thread_cpu_seconds() - t0;
  mean_return = ret / static_cast<double>(episodes);
  return 1e9 * s / static_cast<double>(l.stats().steps);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace mdp;
  try {
    if (argc < 2) {
      std::fprintf(stderr, "usage: %s PROBLEM.yaml [--episodes N] [--epsilon E] [--repeat R]\n", argv[0]);
      return 2;
    }
    long episodes = 1000;
    double epsilon = -1;
    int repeat = 3;
    for (int i = 2; i + 1 < argc; i += 2) {
      const std::string a = argv[i];
      if (a == "--episodes")
        episodes = std::atol(argv[i + 1]);
      else if (a == "--epsilon")
        epsilon = std::atof(argv[i + 1]);
      else if (a == "--repeat")
        repeat = std::atoi(argv[i + 1]);
      else
        throw Error("unknown argument " + a);
    }
    Registry reg;
    register_all_plugins(reg);
    auto p = Problem::load(argv[1], reg);
    const auto cfg = rl::LearningConfig::read(*p, ConfigNode::load_file(p->source_file()).child("solver"));
    const double eps = epsilon >= 0 ? epsilon : cfg.epsilon;
    const rl::TileCoder coder = cfg.coder(*p);
    fmt::print(
        "{}: {} tilings, {} weights, {} actions, epsilon {}, {} episodes x {} repetitions (CPU ns per step, min / "
        "max)\n",
        p->name(), coder.tilings(), coder.size(), coder.actions(), eps, episodes, repeat);
    const rl::TdAlgorithm algos[] = {rl::TdAlgorithm::sarsa, rl::TdAlgorithm::q_lambda, rl::TdAlgorithm::expected_sarsa,
                                     rl::TdAlgorithm::true_online_sarsa};
    std::vector<double> lo(4, std::numeric_limits<double>::infinity()), hi(4, 0.0), ret(4, 0.0);
    for (int r = 0; r < repeat; ++r)
      for (int k = 0; k < 4; ++k) {
        rl::TdLearner l(*p, coder, cfg.settings, algos[k], cfg.features);
        const double ns = ns_per_step(l, *p, episodes, eps, ret[k]);
        lo[k] = std::min(lo[k], ns), hi[k] = std::max(hi[k], ns);
      }
    for (int k = 0; k < 4; ++k)
      fmt::print("  {:<28} {:>8.0f} / {:<8.0f} mean return {:.4g}\n", rl::algorithm_name(algos[k]), lo[k], hi[k],
                 ret[k]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  return 0;
}
