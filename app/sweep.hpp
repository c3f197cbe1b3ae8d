#pragma once
// Grid sweeps: train (or tune) and evaluate a problem at every grid point for every seed, in
// parallel, one folder per job, resumable (finished jobs are read back, not redone). Each job's
// seed comes from its identity (seed index), never from the worker or the order it ran in, so the
// results do not depend on how the jobs were scheduled. `mdp sweep` and `mdp compare` use it.
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app.hpp"
#include "mdp/evaluate.hpp"

namespace mdp::app {

/// One axis: a key and its values, as typed (so labels and --set values stay exact).
struct GridAxis {
  std::string key;
  std::vector<std::string> values;
};
/// Parses "key=v1,v2,..." or "key=start:stop:step" (stop included when it lands on the grid).
GridAxis parse_grid(const std::string& spec);
/// Checks every `solver.NAME` axis whose NAME the solver declares in parameters(): each value a
/// number inside that parameter's range (a whole number for an integer one), else an Error naming
/// the axis, the value and the range. Other keys (undeclared settings such as `solver.traces`, and
/// misspellings) are left to the configuration's checks when each point is loaded.
void check_solver_axes(const std::vector<GridAxis>& grid, const Solver& solver, const std::string& solver_type);

struct SweepSpec {
  std::string problem_file;
  std::vector<std::string> sets;  ///< --set for every job
  std::vector<GridAxis> grid;     ///< Cartesian product
  int seeds = 1;
  std::uint64_t seed_base = 1;
  std::string solver;  ///< --solver (empty: the problem's)
  long eval_every = 0;
  long checkpoint_every = 0;
  int threads = 0;  ///< concurrent jobs; <= 0: all cores
  std::filesystem::path out;
  bool progress = true;
};

/// A job's result: its test-set figures (mean and ci95 over scenarios), as stored in done.json.
struct JobResult {
  std::string point_label;
  std::map<std::string, std::string> settings;
  int seed_index = 0;
  std::uint64_t seed = 0;
  std::filesystem::path dir;
  nlohmann::json figures;  ///< {name: {"mean":..,"ci95":..}}
  double train_seconds = 0;
  long env_steps = 0;
  bool diverged = false;  ///< the solver stopped with a NumericError (recorded, not fatal)
};

struct Job {
  std::string point_label;
  std::map<std::string, std::string> settings;
  std::vector<std::string> sets;  ///< base --set plus this point's
  int seed_index = 0;
  std::uint64_t seed = 0;
  std::filesystem::path dir;
};

/// The jobs of a sweep, in a fixed order (points in grid order, seeds inner).
std::vector<Job> make_jobs(const SweepSpec& spec);
/// Runs one job (or reads it back when DIR/done.json exists).
JobResult run_job(Context& ctx, const SweepSpec& spec, const Job& job, int solver_threads,
                  const std::function<void(long, long)>& progress = {});
/// Runs every job on `spec.threads` workers and writes the aggregate DIR/sweep.json, sweep.csv, table.md.
std::vector<JobResult> run_sweep(Context& ctx, const SweepSpec& spec);
/// Writes the aggregate outputs from results (also used by the MPI gatherer).
void write_sweep_outputs(const SweepSpec& spec, const std::vector<JobResult>& results);

/// Mean over seeds of each point's figure `name`, with a CI over seeds (over scenarios if one seed).
struct PointSummary {
  std::string label;
  std::map<std::string, std::string> settings;
  std::map<std::string, Aggregate> figures;  ///< over the seeds that did not diverge
  int seeds = 0;
  int diverged = 0;
};
std::vector<PointSummary> summarise(const std::vector<JobResult>& results);

/// Test-set figures of an evaluation as JSON {name: {"mean":..,"ci95":..}}.
nlohmann::json figures_json(const EvalSummary& s);

namespace mpi {
/// Runs the jobs over all MPI ranks (mpi_runner.hpp). Rank 0 returns every result in job order;
/// other ranks return an empty vector. Every rank must call it with the same jobs. Throws (on
/// rank 0) the first job error after all ranks have stopped.
std::vector<JobResult> run_jobs(Context& ctx, const SweepSpec& spec, const std::vector<Job>& jobs);
}  // namespace mpi

}  // namespace mdp::app
