// The `dynamic-programming` solver plugin, the controller of the same name, the policy loader,
// and solve_optimal (the `optimal` yardstick for mdp compare).
#include <chrono>

#include <fmt/format.h>

#include "mdp/dp/oracle.hpp"
#include "mdp/dp/policy.hpp"
#include "mdp/dp/policy_file.hpp"
#include "mdp/error.hpp"
#include "mdp/io.hpp"

namespace mdp::dp {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

class DpSolver final : public Solver {
 public:
  DpSolver(const Problem& p, DpOptions o) : options_(std::move(o)) { check_tables_fit(p, options_, 0); }

  ParameterSet parameters() const override {
    ParameterSet s;
    s.add({"hold", static_cast<double>(options_.hold), 1, 1e6, true, "steps an action is held (one DP stage)"});
    return s;
  }

  SolveResult solve(const Problem& problem, const SolveOptions& so, const SolveHooks& hooks) override {
    if (so.eval_scenarios) return solve_and_roll_out(problem, so);
    const auto t0 = std::chrono::steady_clock::now();
    SolveResult res;
    auto data = build_policy_data(problem, options_, so.threads, &hooks);
    if (!data) {
      res.status = hooks.stop.status();
      res.seconds = seconds_since(t0);
      return res;
    }
    long steps = data->model_steps;
    double slice_seconds = 0.0;
    if (options_.constants == DpOptions::Constants::episode) {
      // Nothing to presolve: each episode's slice is solved when it starts. Solve one (the first
      // training start state's) to check the model fits the method and to time a slice.
      const auto t1 = std::chrono::steady_clock::now();
      SliceSolver s(data->layout);
      std::vector<double> c;
      for (auto d : data->layout.constant_dims()) c.push_back(problem.train_scenarios().front()[d]);
      SliceValues v;
      s.solve(c, v, so.threads);
      steps += s.model_steps();
      slice_seconds = seconds_since(t1);
      if (hooks.progress) hooks.progress(1, 1, fmt::format("one slice solved in {:.2f} s", slice_seconds));
    }
    res.policy = std::make_unique<DpController>(data);
    res.env_steps = steps;
    res.seconds = seconds_since(t0);
    write_files(problem, so, res, data->layout, steps, slice_seconds);
    return res;
  }

 private:
  /// Told where to measure itself (SolveOptions::eval_scenarios): its final rollout there, which in
  /// `episode` mode is what solves each episode's slice, and the grid's estimate of the mean reward
  /// beside it (`mdp compare`'s `optimal` row). Nothing is solved before: the rollout is the check.
  SolveResult solve_and_roll_out(const Problem& problem, const SolveOptions& so) const {
    auto r = solve_optimal(problem, options_, *so.eval_scenarios, so.threads);
    SolveResult res;
    res.policy = std::move(r.controller);
    res.evaluation = std::make_shared<const EvalSummary>(std::move(r.rollout));
    res.estimates["grid_estimate"] = r.grid_estimate_mean.mean;
    res.seconds = r.seconds;
    if (!so.out_dir.empty()) {
      res.policy_file = so.out_dir / "policy.bin";
      write_policy_file(res.policy_file, problem, options_);
    }
    return res;
  }

  void write_files(const Problem& problem, const SolveOptions& so, SolveResult& res, const Layout& layout, long steps,
                   double slice_seconds) const {
    if (so.out_dir.empty()) return;
    res.policy_file = so.out_dir / "policy.bin";
    write_policy_file(res.policy_file, problem, options_);
    std::string info = options_yaml(options_);
    info += fmt::format("stages: {}\ngrid_points: {}\nmodel_steps: {}\nseconds: {:.3f}\n", layout.stages(),
                        layout.grid_size(), steps, res.seconds);
    if (slice_seconds > 0) info += fmt::format("seconds_per_episode_slice: {:.3f}\n", slice_seconds);
    write_atomic(so.out_dir / "dp.yaml", info);
  }

  DpOptions options_;
};

}  // namespace

std::unique_ptr<Controller> make_policy(const Problem& problem, const DpOptions& options, int threads) {
  return std::make_unique<DpController>(build_policy_data(problem, options, threads));
}

OptimalResult solve_optimal(const Problem& problem, const DpOptions& options,
                            const std::vector<std::vector<double>>& scenarios, int threads) {
  const auto t0 = std::chrono::steady_clock::now();
  OptimalResult r;
  auto log = std::make_shared<EstimateLog>();
  const DpController prototype(build_policy_data(problem, options, threads), log);
  r.rollout = evaluate(problem, prototype, "optimal", scenarios, threads);
  for (const auto& x0 : scenarios) {
    // An episode that starts terminal never asks its controller: nothing follows, V_0 = 0.
    const double v = log->find(x0).value_or(0.0);
    r.grid_value.push_back(v);
    r.grid_estimate.push_back(v / problem.horizon());
  }
  r.grid_estimate_mean = aggregate(r.grid_estimate);
  r.controller = prototype.clone();
  r.seconds = seconds_since(t0);
  return r;
}

OptimalResult solve_optimal(const Problem& problem, const DpOptions& options, int threads) {
  return solve_optimal(problem, options, problem.test_scenarios(), threads);
}

void register_plugins(Registry& r) {
  r.add_solver("dynamic-programming",
               "finite-horizon backward induction on a grid (multilinear interpolation, held actions, exact model)",
               [](const Problem& p, const ConfigNode& n) { return std::make_unique<DpSolver>(p, read_options(p, n)); });
  r.add_controller(
      "dynamic-programming",
      "the DP policy, each episode's slice solved when it starts (same keys as the solver; constants: episode)",
      [](const Problem& p, const ConfigNode& n) -> std::unique_ptr<Controller> {
        const auto o = read_options(p, n);
        if (o.constants != DpOptions::Constants::episode)
          n.fail("constants",
                 "a dynamic-programming controller solves per episode; use the solver for constants: grid");
        return make_policy(p, o);
      });
  r.add_policy_loader(std::string(kPolicyMagic, 8),
                      "dynamic-programming policy (solver options; values recomputed on load)", load_policy_file);
}

}  // namespace mdp::dp
