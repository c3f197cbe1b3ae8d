#pragma once
// The solver benchmark of `mdp compare --solvers`: what each training (or tuning, or the oracle)
// cost, read back from its folder, and the report built from it (DIR/solvers.md, the `solvers`
// object of results.json, plots/solver_benchmark).
#include <filesystem>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mdp/evaluate.hpp"
#include "mdp/report_spec.hpp"
#include "mdp/training_log.hpp"

namespace mdp::app {

/// CPU seconds used so far by the calling thread / by the whole process.
double thread_cpu_seconds();
double process_cpu_seconds();

/// What a training, a tuning or the oracle cost. NaN / -1: unknown.
struct RunCost {
  double wall_seconds = std::numeric_limits<double>::quiet_NaN();
  double cpu_seconds = std::numeric_limits<double>::quiet_NaN();
  double env_steps = -1;
  double episodes = -1;
  double evaluations = -1;  ///< tuning: objective evaluations
};
nlohmann::json cost_json(const RunCost& c);
/// Writes / reads a cost file (JSON); a missing or unreadable file reads as all unknown.
void write_cost(const std::filesystem::path& file, const RunCost& c);
RunCost read_cost(const std::filesystem::path& file);

/// One learning-curve row (its objective figure's test mean) with what the training had cost when
/// it was evaluated.
struct CurvePoint {
  double episode = 0, env_steps = 0, cpu_seconds = 0, wall_seconds = 0, value = 0;
};
struct TrainRecord {
  std::vector<CurvePoint> curve;
  RunCost total;
  bool measured = false;  ///< true: the solver's timings; false: costs pro rata to episodes from the run's total
};
/// A training's curve (column FIGURE_mean) with its cost at each row: the solver's timings where it
/// measured one per curve row; otherwise each row's cost is the run's total (`saved`, what compare
/// measured around the training) in proportion to its episode.
TrainRecord read_training(const TrainingLog& log, const RunCost& saved, const std::string& figure);
/// The same from a training folder (its learning_curve.csv, timing.csv and train_cost.json).
TrainRecord read_training(const std::filesystem::path& dir, const std::string& figure);

/// One benchmark entry: a learning solver over seeds, the tuned baselines, or the oracle.
struct BenchEntry {
  std::string name;                      ///< as listed in --solvers
  std::string kind;                      ///< "learning", "tuning" or "oracle"
  std::string row;                       ///< the results row it reports
  const EvalSummary* summary = nullptr;  ///< that row
  Aggregate reward;  ///< the objective figure: learning: over the seeds' test means; else over test scenarios
  std::vector<double> seed_rewards;                         ///< learning: each seed's test mean of the objective figure
  double score = std::numeric_limits<double>::quiet_NaN();  ///< normalised; NaN without the oracle
  RunCost cost;                   ///< learning: mean per seed; tuning: that controller's tuning
  RunCost total;                  ///< learning: all seeds; tuning: every controller tuned
  std::vector<TrainRecord> runs;  ///< learning: per seed
  std::string note;
};

/// The objective a benchmark compares entries on, and the other figures solvers.md shows.
struct BenchFigures {
  std::string objective;              ///< its figure (JSON keys OBJECTIVE, OBJECTIVE_ci95)
  std::string label;                  ///< its axis label
  std::vector<ReportFigure> columns;  ///< the report table's other columns
};

/// The `solvers` object of results.json.
nlohmann::json bench_json(const std::vector<BenchEntry>& entries, const BenchFigures& figures);
/// DIR/solvers.md.
std::string bench_markdown(const std::vector<BenchEntry>& entries, const std::string& problem_name,
                           std::size_t test_scenarios, const BenchFigures& figures);
/// plots/solver_benchmark.{dat,gp,png,svg}: the test objective against training CPU time and against
/// environment steps, per learning solver; the tuned best controller and the oracle as lines.
void bench_plot(const std::filesystem::path& plots, const std::vector<BenchEntry>& entries,
                const BenchFigures& figures);

}  // namespace mdp::app
