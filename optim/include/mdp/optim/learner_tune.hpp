#pragma once
// Tuning a learning solver's settings (`mdp tune --solver`): successive halving (the inner loop of
// Hyperband, Li et al. 2018) over the problem's `solver.tune` search space. The first rung trains
// `first_rung` settings (the file's own settings and draws from the space) for a small episode
// budget; each rung keeps the best 1/eta and trains them eta times longer, the last rung at the full
// budget. Every training is scored by its greedy policy's mean of the problem's objective figure
// (Problem::objective, in its direction) on training scenarios, and
// measures itself on them too (SolveOptions::eval_scenarios): no choice ever sees the test set.
// A setting that diverges scores worst and the search goes on. Each setting trains with its own
// seed (from the tuning seed and its index), so results do not depend on the thread count.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "mdp/problem.hpp"
#include "mdp/search_space.hpp"
#include "mdp/stop.hpp"

namespace mdp::optim {

struct LearnerTrial {
  std::size_t setting = 0;  ///< index into LearnerTuneResult::settings
  int rung = 0;
  long episodes = 0;
  /// The greedy policy's mean objective figure on the training scenarios, oriented so that higher is
  /// better (Objective::score: a minimised figure negated); -inf: diverged.
  double score = 0;
  bool diverged = false;
  std::string error;         ///< why it diverged
  long env_steps = 0;        ///< training and scoring
  double cpu_seconds = 0.0;  ///< the training thread's
};

/// Runs trial(i) for every i in [0, n) and returns the trials in index order. The default (empty)
/// runs them on the options' threads in this process; `mdp tune --solver` under mpirun shares them
/// over the ranks (docs/mpi.md). Every trial depends only on its index, so results do not depend on
/// who ran it.
using TrialRunner =
    std::function<std::vector<LearnerTrial>(std::size_t n, const std::function<LearnerTrial(std::size_t)>& trial)>;

struct LearnerTuneOptions {
  long max_episodes = 0;      ///< the last rung's episodes (0: the solver's own `episodes`)
  int first_rung = 27;        ///< settings trained at the first rung (the file's own is one)
  int eta = 3;                ///< each rung keeps the best 1/eta, trained eta times longer
  int rungs = 4;              ///< rung r trains max_episodes / eta^(rungs - 1 - r) episodes
  std::uint64_t seed = 1;     ///< draws of the settings and the trainings' seeds
  int threads = 0;            ///< trainings at once (0: all cores)
  long train_scenarios = 50;  ///< score on the first N training scenarios (0: all)
  std::function<void(long done, long total, double best)> progress;
  StopCondition stop;      ///< Ctrl-C: the search stops and says so (nothing half-written)
  TrialRunner run_trials;  ///< empty: parallel_for on `threads`
};

/// Loads the problem with extra `--set` overrides, which win over the loader's own (put them first:
/// the first override of a key is the one read).
using ProblemLoader = std::function<std::shared_ptr<const Problem>(const std::vector<Override>& extra)>;

struct LearnerTuneResult {
  std::string solver;
  std::string score_figure;           ///< the problem's objective figure (Problem::objective)
  std::vector<SearchPoint> settings;  ///< [0]: the file's own settings
  std::vector<LearnerTrial> trials;   ///< rung by rung, in setting order within a rung
  std::size_t best = 0;               ///< the best setting of the last rung
  double best_score = 0;
  long train_scenarios = 0;
  long env_steps = 0, trainings = 0;
  double cpu_seconds = 0.0, wall_seconds = 0.0;
  SolveStatus status = SolveStatus::completed;
};

/// The budgets of the rungs (episodes), checked: at least 1 episode at the first rung.
std::vector<long> rung_episodes(long max_episodes, const LearnerTuneOptions& o);

/// The seed setting `setting` trains with at every rung (from the tuning seed and its index).
std::uint64_t trial_seed(const LearnerTuneOptions& o, std::size_t setting);

/// Trainings a full search runs: first_rung, then ceil(k / eta) per rung.
long planned_trainings(const LearnerTuneOptions& o);

/// Tunes the solver of `base` (its `solver.tune` space) by successive halving.
LearnerTuneResult tune_learner(const Problem& base, const ProblemLoader& load, const LearnerTuneOptions& options);

/// FILE.yaml: the best setting as a `solver:` section to apply with `--set` (or `mdp train
/// --tuned FILE`), and every trial's score; no timings, so the same seed gives the same bytes.
void write_tuned_solver(const std::filesystem::path& file, const LearnerTuneResult& r, const LearnerTuneOptions& o);
/// FILE.cost.json beside it: environment steps, CPU and wall seconds, trainings.
void write_learner_tune_cost(const std::filesystem::path& file, const LearnerTuneResult& r);
/// Reads a file written by write_tuned_solver back as `--set solver.KEY=VALUE` overrides.
std::vector<Override> read_tuned_solver(const std::filesystem::path& file);

}  // namespace mdp::optim
