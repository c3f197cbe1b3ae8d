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
  hooks.on_evaluation = [&dir](const TrainingLog& log) { write_training_log(dir, log); };
  auto result = solver->solve(problem, o, hooks);
  write_training_log(dir, result.log);  // (a solver need not report rows as it goes)
  return result;
}

void write_training_log(const std::filesystem::path& dir, const TrainingLog& log) {
  if (!log.curve.empty()) write_atomic(dir / "learning_curve.csv", log.curve.csv());
  if (!log.timing.empty()) write_atomic(dir / "timing.csv", timing_csv(log.timing));
}

TrainingLog read_training_log(const std::filesystem::path& dir) {
  TrainingLog log;
  std::error_code ec;
  const auto curve = dir / "learning_curve.csv", timing = dir / "timing.csv";
  if (std::filesystem::exists(curve, ec)) log.curve = LearningCurve::parse(read_file(curve), curve.string());
  if (std::filesystem::exists(timing, ec)) log.timing = parse_timing_csv(read_file(timing), timing.string());
  return log;
}

}  // namespace mdp::runs
