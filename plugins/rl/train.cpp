#include "mdp/plugins/rl/train.hpp"

#include <mutex>

#include "mdp/io.hpp"

namespace mdp::rl {

SolveResult train_to_dir(const Problem& problem, const std::filesystem::path& dir, const TrainOptions& options) {
  // Building a solver records into the problem's shared configuration document: one at a time.
  static std::mutex config_mutex;
  std::unique_ptr<Solver> solver;
  std::string resolved;
  {
    std::lock_guard lock(config_mutex);
    solver = problem.make_solver(options.solver);
    resolved = problem.resolved_yaml();
  }
  std::filesystem::create_directories(dir);
  write_atomic(dir / "resolved.yaml", resolved);
  SolveOptions o;
  o.seed = options.seed;
  o.out_dir = dir;
  o.eval_every = options.eval_every;
  o.checkpoint_every = options.checkpoint_every;
  o.resume = options.resume;
  o.threads = options.threads;
  SolveHooks hooks;
  hooks.progress = options.progress;
  hooks.stop = options.stop;
  return solver->solve(problem, o, hooks);
}

}  // namespace mdp::rl
