// mdp-rl-bench: learning steps per second of the problem's sarsa-lambda solver on one core
// (act + learn + simulate, no evaluation), and the same loop's parts measured alone.
//   mdp-rl-bench PROBLEM.yaml [--episodes N] [--epsilon E] [--set k=v ...]
#include <time.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "mdp/plugins/all.hpp"
#include "mdp/problem.hpp"
#include "mdp/rl/q_function.hpp"
#include "mdp/rl/td_solver.hpp"

namespace {

double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace mdp;
  try {
    if (argc < 2) {
      std::fprintf(stderr, "usage: %s PROBLEM.yaml [--episodes N] [--epsilon E] [--learn-only] [--set k=v ...]\n",
                   argv[0]);
      return 2;
    }
    long episodes = 2000;
    double epsilon = -1;
    bool parts = true;
    std::vector<Override> ov;
    for (int i = 2; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "--episodes" && i + 1 < argc)
        episodes = std::atol(argv[++i]);
      else if (a == "--epsilon" && i + 1 < argc)
        epsilon = std::atof(argv[++i]);
      else if (a == "--learn-only")
        parts = false;
      else if (a == "--set" && i + 1 < argc)
        ov.push_back(parse_override(argv[++i]));
      else
        throw Error("unknown argument " + a);
    }
    Registry reg;
    register_all_plugins(reg);
    auto p = Problem::load(argv[1], reg, ov);
    auto solver = p->make_solver();
    const auto* s = dynamic_cast<const rl::TdSolver*>(solver.get());
    if (!s) throw Error("the problem's solver is not a tile-coded TD learner");
    const auto& cfg = s->config();
    const double eps = epsilon >= 0 ? epsilon : cfg.epsilon;
    rl::TileCoder coder(cfg.tiles, p->state_space(), p->actions());
    fmt::print("problem {}: {} tilings, {} weights ({:.1f} MB), {} actions, epsilon {}\n", p->name(), coder.tilings(),
               coder.size(), 8.0 * static_cast<double>(coder.size()) / 1e6, coder.actions(), eps);

    // 1. the learning loop (what `mdp train` runs between evaluations)
    rl::TdLearner learner(*p, coder, cfg.settings, s->algorithm());
    Rng starts(1), explore(2);
    Episode ep = p->make_episode(3);
    std::vector<double> x0(p->state_space().size());
    std::vector<std::vector<double>> visited;  // a sample of visited states, for the part timings
    double t0 = cpu_seconds(), ret = 0;
    for (long e = 0; e < episodes; ++e) {
      p->sample_start(starts, x0);
      ret += learner.run_episode(ep, x0, eps, explore);
      if (visited.size() < 200000) visited.push_back(ep.x);
    }
    const double learn_s = cpu_seconds() - t0;
    const auto& st = learner.stats();
    const double rate = static_cast<double>(st.steps) / learn_s;
    fmt::print(
        "learning: {} episodes, {} steps in {:.3f} s cpu: {:.4g} steps/s, {:.1f} ns/step "
        "({:.1f} % greedy steps, {:.2f} rebases/episode, {:.2f} tiling blocks gathered per greedy step); mean return "
        "{:.2f}\n",
        episodes, st.steps, learn_s, rate, 1e9 / rate,
        100.0 * static_cast<double>(st.greedy) / static_cast<double>(st.steps),
        static_cast<double>(st.rebases) / static_cast<double>(episodes),
        static_cast<double>(st.regathers) / static_cast<double>(st.greedy), ret / static_cast<double>(episodes));
    fmt::print("  projected 200,000 x {} steps: {:.1f} s\n", p->horizon(), 2e5 * p->horizon() / rate);

    if (!parts) return 0;
    // 2. parts alone over the visited states (repeated to ~2e6 calls)
    const long reps = std::max<long>(1, 2'000'000 / static_cast<long>(visited.size()));
    std::vector<std::uint64_t> sp(coder.tilings());
    std::vector<rl::TileCoder::Index> f(coder.tilings());
    std::vector<double> q(coder.actions());
    double sink = 0;
    t0 = cpu_seconds();
    for (long r = 0; r < reps; ++r)
      for (const auto& x : visited) {
        coder.state_part(x, sp.data());
        learner.memory().find(sp.data());
        sink += static_cast<double>(sp[0]);
      }
    const double n = static_cast<double>(reps * static_cast<long>(visited.size()));
    const double t_state = (cpu_seconds() - t0) / n;
    t0 = cpu_seconds();
    for (long r = 0; r < reps; ++r)
      for (const auto& x : visited) {
        coder.state_part(x, sp.data());
        learner.memory().find(sp.data());
        rl::action_values(coder, sp.data(), learner.weights().data(), q.data());
        sink += q[rl::argmax_first(q.data(), q.size())];
      }
    const double t_greedy = (cpu_seconds() - t0) / n - t_state;
    t0 = cpu_seconds();
    for (long r = 0; r < reps; ++r)
      for (std::size_t i = 0; i < visited.size(); ++i) {
        coder.state_part(visited[i], sp.data());
        learner.memory().find(sp.data());
        coder.features(sp.data(), i % coder.actions(), f.data());
        sink += f[0];
      }
    const double t_features = (cpu_seconds() - t0) / n - t_state;
    Rng ar(5);
    Episode e2 = p->make_episode(4);
    p->reset(e2, p->test_scenarios()[0]);
    long sims = 0;
    std::size_t next = 1;
    t0 = cpu_seconds();
    for (long k = 0; k < static_cast<long>(n); ++k) {
      const auto out = p->step(e2, ar.below(p->actions().size()));
      sink += out.reward;
      ++sims;
      if (out.terminated || out.truncated || out.absorbed)
        p->reset(e2, p->test_scenarios()[next++ % p->test_scenarios().size()]);
    }
    const double t_sim = (cpu_seconds() - t0) / static_cast<double>(sims);
    const double per_step = 1e9 / rate, greedy_frac = static_cast<double>(st.greedy) / static_cast<double>(st.steps);
    const double idx = 1e9 * (t_state + t_features), sel = 1e9 * t_greedy * greedy_frac, sim = 1e9 * t_sim;
    fmt::print(
        "parts alone (ns per step): tile indexing (state part + one action's features) {:.1f}, "
        "greedy selection over {} actions {:.1f} x {:.2f} of steps = {:.1f}, simulation (Problem::step) {:.1f}; "
        "rest of the learning step (trace reads/visits, updates, folds) {:.1f} of {:.1f}  [{:g}]\n",
        idx, coder.actions(), 1e9 * t_greedy, greedy_frac, sel, sim, per_step - idx - sel - sim, per_step,
        sink != 0 ? 1.0 : 0.0);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  return 0;
}
