#pragma once
// Training into an output folder, as `mdp train` does, callable in-process: `mdp compare` and
// `mdp sweep` run several of these on parallel threads. Generic over solvers (it only builds the
// problem's solver and runs it), so it lives with the front ends' shared code, not in a plugin. Trainings share nothing
// mutable (each has its own solver, generators, weights and folder) and each is deterministic given its seed.
//
// Thread safety: the Problem is immutable (its configuration document is frozen once loaded) and the
// solver is built from a private copy of its section, so several trainings may share one const
// Problem with no lock. Give each training its own `dir`, and pass
// `threads = 1` when running trainings side by side (the evaluator otherwise uses all cores).
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>

#include "mdp/plugin.hpp"
#include "mdp/problem.hpp"

namespace mdp::runs {

struct TrainOptions {
  std::string solver;  ///< expected solver type (empty: any); the problem's own, see Problem::load
  std::uint64_t seed = 1;
  long eval_every = 0;        ///< 0: solver.eval_every, else episodes / 50
  long checkpoint_every = 0;  ///< 0: no periodic checkpoints (Ctrl-C still writes one)
  bool resume = false;        ///< continue from DIR/checkpoint.bin when it exists
  int threads = 1;            ///< threads for evaluating the learning curve (<= 0: all cores)
  StopCondition stop;         ///< when it fires: checkpoint at the next episode boundary and return
  std::function<void(long done, long total, const std::string& status)> progress;
};

/// Writes DIR/resolved.yaml; DIR/learning_curve.csv and DIR/timing.csv from the solver's log
/// (SolveResult::log: mdp/training_log.hpp) after each curve row it reports and when it returns,
/// whatever plugin the solver comes from (no curve: no files; no timings: no timing.csv); and what the
/// solver writes itself (the tile-coded learners: DIR/policy.bin unless stopped, DIR/checkpoint.bin
/// every checkpoint_every episodes and when stopped).
/// Throws mdp::Error on bad input, mdp::NumericError when learning diverges.
SolveResult train_to_dir(const Problem& problem, const std::filesystem::path& dir, const TrainOptions& options);

/// Writes DIR/learning_curve.csv and DIR/timing.csv (each only when the log has rows for it), atomically.
void write_training_log(const std::filesystem::path& dir, const TrainingLog& log);
/// Reads them back (a missing file reads as no rows; a malformed one is an mdp::Error naming it).
TrainingLog read_training_log(const std::filesystem::path& dir);

}  // namespace mdp::runs
