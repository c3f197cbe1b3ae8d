// A learning solver living outside the tree: stochastic hill climbing over the tunable parameters
// of one of the problem's named controllers. Each iteration perturbs the best parameters so far
// (Gaussian steps scaled to each parameter's range), scores the candidate on a few training
// scenarios and keeps it when it is better by the problem's objective.
//
// It writes no files: its learning curve (the best parameters' test figures every `eval_every`
// training episodes) and its timings are data in SolveResult::log, reported as they grow through
// SolveHooks::on_evaluation (mdp/training_log.hpp); `mdp train` and `mdp compare` write and plot them
// like any solver's. Its policy is the controller with the best parameters, returned in memory.
//
//   solver: {type: hill-climb, controller: pump, iterations: 120, scenarios: 10, step: 0.2, eval_every: 300}
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "mdp/evaluate.hpp"
#include "mdp/problem.hpp"
#include "mdp/registry.hpp"
#include "mdp/rng.hpp"

namespace {

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// A standard normal draw from two uniforms (Box–Muller): the project's Rng, so runs reproduce.
double normal(mdp::Rng& rng) {
  const double u = 1.0 - rng.uniform(), v = rng.uniform();
  return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * M_PI * v);
}

struct Settings {
  std::string controller;
  long iterations = 0, scenarios = 0, eval_every = 0;
  double step = 0;
};

class HillClimb final : public mdp::Solver {
 public:
  HillClimb(const mdp::Problem& p, const mdp::ConfigNode& n) {
    s_.controller = n.string("controller");
    const auto names = p.controller_names();
    if (std::find(names.begin(), names.end(), s_.controller) == names.end())
      n.fail("controller", fmt::format("no controller '{}' in `controllers:`", s_.controller));
    if (p.make_named_controller(s_.controller)->parameters().empty())
      n.fail("controller", "this controller has no tunable parameters to climb over");
    s_.iterations = n.integer("iterations", 100, mdp::Range{1, 1e7});
    s_.scenarios = n.integer("scenarios", 10, mdp::Range{1, static_cast<double>(p.train_scenarios().size())});
    s_.eval_every = n.integer("eval_every", 100, mdp::Range{1, 1e12});
    s_.step = n.number("step", 0.2, mdp::Range{1e-9, 1.0});
  }

  mdp::SolveResult solve(const mdp::Problem& p, const mdp::SolveOptions& o, const mdp::SolveHooks& hooks) override {
    const auto t0 = std::chrono::steady_clock::now();
    const double cpu0 = thread_cpu_seconds();
    mdp::Rng rng(mdp::derive_seed(p.solver_seed(), o.seed));
    const auto& train = p.train_scenarios();
    const std::vector<std::vector<double>> batch(train.begin(), train.begin() + s_.scenarios);
    const auto& measure = o.eval_scenarios ? *o.eval_scenarios : p.test_scenarios();
    const long every = o.eval_every > 0 ? o.eval_every : s_.eval_every;
    const auto& objective = p.objective();

    auto best = p.make_named_controller(s_.controller), candidate = best->clone();
    const mdp::ParameterSet params = best->parameters();
    std::vector<double> x(params.size()), y(params.size());
    for (std::size_t i = 0; i < x.size(); ++i) x[i] = params.value(i);
    long episodes = 0, env_steps = 0;
    const auto score = [&](mdp::Controller& c) {
      const auto s = mdp::evaluate(p, c, s_.controller, batch, 1);
      episodes += s_.scenarios;
      env_steps += std::lround(s.at("steps").mean * static_cast<double>(s_.scenarios));
      return objective.score(s.at(objective.figure).mean);
    };
    double best_score = score(*best);

    mdp::SolveResult r;
    r.log.curve = mdp::LearningCurve({"train_objective"}, p);
    const auto add_row = [&] {
      const double own[] = {best_score};
      r.log.curve.add(episodes, own, mdp::evaluate(p, *best, s_.controller, measure, o.threads));
      r.log.timing.push_back({episodes, env_steps, thread_cpu_seconds() - cpu0,
                              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()});
      if (hooks.on_evaluation) hooks.on_evaluation(r.log);
    };
    for (long it = 0; it < s_.iterations; ++it) {
      if (hooks.stop()) {
        r.status = hooks.stop.status();
        break;
      }
      for (std::size_t i = 0; i < x.size(); ++i)
        y[i] = params[i].admit(x[i] + s_.step * (params[i].max - params[i].min) * normal(rng));
      candidate->set_parameters(y);
      const long before = episodes;
      if (const double s = score(*candidate); s > best_score) {
        best_score = s;
        x = y;
        best->set_parameters(x);
      }
      if (episodes / every > before / every || it + 1 == s_.iterations) add_row();
      if (hooks.progress) hooks.progress(it + 1, s_.iterations, fmt::format("best {:.4g}", best_score));
    }
    r.policy = std::move(best);
    r.episodes = episodes;
    r.env_steps = env_steps;
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
  }

 private:
  Settings s_;
};

}  // namespace

extern "C" void mdp_register_plugins(mdp::Registry& r) {
  r.add_solver("hill-climb", "stochastic hill climbing over a named controller's parameters (out-of-tree example)",
               [](const mdp::Problem& p, const mdp::ConfigNode& n) { return std::make_unique<HillClimb>(p, n); });
}
