#include "mdp/runs/train.hpp"

#include <fmt/format.h>

#include "mdp/error.hpp"
#include "mdp/io.hpp"

namespace mdp::runs {

SolveResult train_to_dir(const Problem& problem, const std::filesystem::path& dir, const TrainOptions& options) {
  if (!options.solver.empty() && options.solver != problem.solver_type())
    throw Error(fmt::format("train: the problem was loaded for solver '{}', not '{}' (pass the type to Problem::load)",
                            problem.solver_type(), options.solver));
  // The problem is immutable: the solver is built from a private copy of its section, from any thread.
  auto solver = problem.make_solver();
  std::filesystem::create_directories(dir);
  write_atomic(dir / "resolved.yaml", problem.resolved_yaml());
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

}  // namespace mdp::runs
