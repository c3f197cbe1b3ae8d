#pragma once
// Derivative-free tuning of a controller's parameters with NLopt: optimise the problem's objective
// (Problem::objective: a figure and its direction) over its fixed TRAINING scenarios (never the test set). The defaults
// are evaluated first and the best point seen is returned, so tuning never does worse than the defaults on the training
// set. No global state: several tunings may run at once in different threads (NLopt's random
// generator is thread-local in the Debian build and is seeded in the thread that runs each stage).
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "mdp/params.hpp"
#include "mdp/plugin.hpp"
#include "mdp/problem.hpp"
#include "mdp/stop.hpp"

namespace mdp::optim {

/// One point of a grid search: parameter name -> value (the parameters it leaves out keep theirs).
using GridPoint = std::vector<std::pair<std::string, double>>;

struct TuneOptions {
  std::string global = "GN_CRS2_LM";  ///< NLopt derivative-free global algorithm (GN_*), or "none"
  std::string local = "LN_SBPLX";     ///< NLopt derivative-free local algorithm (LN_*), or "none"
  long max_evals = 600;               ///< objective evaluations in all, the defaults' included
  double global_share = 0.6;          ///< share of max_evals the global stage may use
  double local_step = 0.1;            ///< local stage's initial step, as a fraction of each range
  std::uint64_t seed = 1;             ///< NLopt's generator (CRS2, ESCH, ISRES, ... are randomised)
  int threads = 0;                    ///< threads for the rollouts of one evaluation (0: all cores)
  long train_scenarios = 0;           ///< use the first N training scenarios (0: all)
  std::vector<std::string> fixed;     ///< parameters held at their starting values
  /// A grid search instead of NLopt: these points (parameter name -> value; parameters a point
  /// leaves out keep their starting values), each evaluated once after the defaults, in order.
  /// For a few discrete settings an optimiser would only revisit (an MPC's horizon and blocking).
  std::vector<GridPoint> grid;
  /// Called after every evaluation (from the tuning thread).
  std::function<void(long evals, long max_evals, double best)> progress;
  StopCondition stop;  ///< Ctrl-C and/or a deadline (with one, results depend on speed): return the best so far
};

struct TuneResult {
  std::string controller;
  ParameterSet defaults;      ///< the starting parameters
  ParameterSet best;          ///< the best parameters seen (effective values, after clamping)
  std::string figure;         ///< the problem's objective figure (Problem::objective)
  double train_before = 0.0;  ///< its value on the training scenarios at the defaults
  double train_after = 0.0;   ///< at `best`; never worse than train_before in the objective's direction
  long evals = 0;             ///< objective evaluations done
  long train_scenarios = 0;   ///< training scenarios each evaluation ran
  long env_steps = 0;         ///< environment steps simulated
  double seconds = 0.0;
  SolveStatus status = SolveStatus::completed;  ///< evaluation/time budget, converged, interrupted, nothing_to_do
};

/// Tunes the named controller of `problem`.
TuneResult tune_controller(const Problem& problem, const std::string& name, const TuneOptions& options);
/// Tunes a copy of `prototype` (its current parameters are the starting point).
TuneResult tune_controller(const Problem& problem, const Controller& prototype, const std::string& name,
                           const TuneOptions& options);

/// Writes `result.best` as a parameter file (NAME@FILE.yaml). The comment holds only figures that
/// the seed determines (no timings), so the same seed and evaluation budget give the same bytes.
void write_tuned_file(const std::filesystem::path& file, const TuneResult& result, const TuneOptions& options);

/// Derivative-free NLopt algorithm names accepted above.
std::vector<std::string> algorithm_names();

}  // namespace mdp::optim
