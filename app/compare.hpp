#pragma once
// The experiment behind `mdp compare` (and `make demo`).
#include <cstdint>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "app.hpp"

namespace mdp::app {

struct CompareOptions {
  std::string problem_file;
  std::filesystem::path out;
  std::vector<std::string> sets;
  bool front = false;
  bool quick = false;
  bool tune = true;
  bool alpha = true;
  bool optimal = true;
  int seeds = 3;
  int bootstrap_resamples = 2000;  ///< --bootstrap: resamples of every interval in the statistics
  std::uint64_t bootstrap_seed = 1;
  int threads = 0;
  long tune_evals = 0;
  /// --tune-episodes: the last rung's episodes of the learner's search (0: a quarter of
  /// solver.episodes; --quick: all of them). rl@tuned then trains at the full solver.episodes.
  long tune_episodes = 0;
  /// --parity: re-tune this many of the best tuned controllers with the learner tuning's budget.
  int parity = 3;
  /// --parity-budget: what that budget counts. `steps` (default): the learner tuning's environment
  /// steps, at each controller's own steps per evaluation, so a rerun gives the same rows; `cpu`:
  /// its CPU seconds at each controller's CPU per evaluation (measured: not reproducible).
  std::string parity_budget = "steps";
  /// --solvers: the solver benchmark. Learning solver types (trained like `rl`, same seeds, rows
  /// NAME and NAME-seed<k>), `nlopt-tune` (the tuned baselines) and `dynamic-programming` (the
  /// oracle). Empty: no benchmark (the `rl` rows only).
  std::vector<std::string> solvers;
  /// --solver-set NAME:key.path=value: an override for one listed learning solver only (e.g. a key
  /// the shared solver section sets that this solver reads differently).
  std::vector<std::string> solver_sets;
  /// --include RESULTS.json[:ROW,ROW...]: rows of another run (results.json with its scenarios.csv
  /// beside it, on the same problem and test scenarios) added to the table and the JSON.
  std::vector<std::string> includes;
  /// --mpc: the problem's `mpc` controllers (left out otherwise) and their grid tunings, mpc@tuned.
  bool mpc = false;
  /// --mismatch LEVELS: also evaluate every row on perturbed test plants at these relative widths
  /// (the problem's plant_variation; implies --mpc).
  std::vector<double> mismatch;
  /// --mpc-grid: the (horizon, block) pairs an mpc@tuned tuning tries, "H:B,H:B,...".
  std::vector<std::string> mpc_grid;
  /// The flags given on the command line (e.g. "--seeds"): they override the problem's declared
  /// experiment (mdp/experiment.hpp); the others take its values.
  std::set<std::string> given;
  bool was_given(const std::string& flag) const { return given.count(flag) != 0; }
};

void run_compare(Context& ctx, const CompareOptions& options);

}  // namespace mdp::app
