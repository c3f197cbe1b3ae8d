#pragma once
// The four stages of `mdp compare`, each taking the previous one's typed output:
//   plan     every row, training, tuning and input decided and checked before anything runs;
//   run      the trainings and tunings (one parallel pool, resumable) and the oracle's solve;
//   evaluate every row on the test scenarios of each plant;
//   report   table.md, results.json, scenarios.csv, solvers.md, the plots and the studies.
// The problem's KPIs, plots and start states come from its report spec and the figure it is optimised
// and ranked by from its objective (Problem::objective). Plugins are reached through the registry and
// the core's interfaces only: the trainings' curves, timings and policies are what their solvers
// return (TrainedRun), the oracle is a solver section built by type (OracleSpec). What runs is the
// problem's declared experiment (mdp/experiment.hpp: rows, tunings, references, studies; the default
// one, its reference type included, from libmdp/). Not yet every name comes from the problem: the
// solver benchmark's `--solvers` entries for the tuner and the reference solver, the model-predictive
// rows' default grid and quick block (compare_plan.cpp), the randomised learner's solver key, the
// studies' `solver.episodes` (a solver reading another budget key keeps its own), the default
// reference's grid and hold (compare_experiment.cpp) and --front's help text.
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app.hpp"
#include "compare.hpp"
#include "mdp/config.hpp"
#include "mdp/controller_spec.hpp"
#include "mdp/evaluate.hpp"
#include "mdp/experiment.hpp"
#include "mdp/optim/learner_tune.hpp"
#include "mdp/optim/tune.hpp"
#include "mdp/plugin.hpp"
#include "mdp/stats.hpp"
#include "mdp/training_log.hpp"

namespace mdp::app {

// --- plan -------------------------------------------------------------------------------------

/// What produced a results row.
enum class RowKind {
  learned,       ///< one seed's training of a learning solver (NAME-seed<k>)
  learned_mean,  ///< the per-scenario mean over a learner's seeds (`rl`, or a --solvers name)
  controller,    ///< a named controller of the problem, as declared
  tuned,         ///< a named controller with the parameters `mdp tune` found (NAME@tuned)
  parity,        ///< re-tuned with the learner's tuning CPU budget (NAME@parity)
  oracle,        ///< the dynamic-programming oracle's rollout (`optimal`)
  imported,      ///< read from another run's results.json and scenarios.csv (--include)
  reference,     ///< a named controller the experiment declares a reference (e.g. a model-predictive one)
};
std::string_view to_string(RowKind kind);

/// A learning solver trained for every seed: `rl` (the problem's solver), a --solvers entry, or
/// `rl@tuned` (the problem's solver with the settings compare's own search found).
struct LearnerEntry {
  /// How its settings come about: the file's (and --set's), or the learner tuning's (then
  /// `problem` is null until the run stage has tuned: RunOutputs::tuned_learner).
  enum class Source { trained, tuned };
  std::string name;                         ///< its mean row; seeds are NAME-seed<k>
  std::shared_ptr<const Problem> problem;   ///< the problem with this solver (null: tuned)
  std::vector<std::filesystem::path> dirs;  ///< one training folder per seed
  std::vector<ScheduleEvent> schedule;      ///< as the solver reports it (marked on learning curves)
  Source source = Source::trained;
  bool trains = true;  ///< false: `rl`'s trainings serve (the problem's own solver, unchanged)
};

/// A named controller tuned on the training scenarios: its row is NAME@tuned.
struct TuneEntry {
  std::string controller;
  std::filesystem::path file;       ///< the parameter file (NAME@FILE spec)
  std::filesystem::path cost_file;  ///< what the tuning cost (beside, so the parameters stay timing-free)
  /// Not empty: a grid search over these points (an mpc controller's horizon and block), on 20
  /// training scenarios; such a tuning takes no part in budget parity.
  std::vector<optim::GridPoint> grid;
  long grid_scenarios = 20;  ///< the training scenarios a grid search evaluates each point on
};

/// The search over the problem's `solver.tune` space before `rl@tuned` trains (`mdp tune --solver`
/// inside compare): on the training scenarios only, at a smaller episode budget than the trainings.
struct LearnerTuning {
  std::filesystem::path file;       ///< the tuned settings (FILE.yaml, as `mdp tune --solver` writes)
  std::filesystem::path cost_file;  ///< FILE.cost.json
  optim::LearnerTuneOptions options;
};

/// Rows taken from another run's results (results.json with scenarios.csv beside it).
struct ImportEntry {
  std::filesystem::path results;  ///< the results.json
  std::vector<std::string> rows;  ///< empty: every row
};

/// The plants the rows are evaluated on: the nominal model (no plants), or one perturbed plant
/// per test scenario at a relative width of the problem's plant_variation (--mismatch).
struct PlantEntry {
  std::optional<double> mismatch;                        ///< empty: the nominal model
  std::vector<std::shared_ptr<const Problem>> problems;  ///< per test scenario (perturbed only)
};

/// The reference row's solver (`optimal`): a solver section built through the registry like any
/// other, solved on the nominal model with SolveOptions::eval_scenarios at the test scenarios (its
/// rollout there is the row), and built as the controller of the same type on each perturbed plant.
struct OracleSpec {
  std::string section;  ///< YAML: {type: dynamic-programming, hold: 10, grid: {T_c: 26, T_m: 26}}
  std::string grid;     ///< `T_c×26, T_m×26`, for messages
  /// The section as a node (a solver's and its controller's: the same keys).
  ConfigNode node() const { return ConfigNode::load_string(section, "compare's oracle"); }
};

/// One entry of the solver benchmark (--solvers).
struct BenchItem {
  enum class Kind { learning, tuning, oracle };
  std::string name;
  Kind kind = Kind::learning;
  std::size_t learner = 0;  ///< learning: index into ComparePlan::learners
};
std::string_view to_string(BenchItem::Kind kind);

struct ComparePlan {
  CompareOptions options;         ///< the flags, with the declared experiment's values where a flag is not given
  ExperimentSpec experiment;      ///< the problem's `experiment:` (or the default)
  std::vector<std::string> sets;  ///< --set, with --quick's defaults
  std::shared_ptr<const Problem> problem;
  int threads = 1;
  long tune_evals = 0;
  std::vector<LearnerEntry> learners;              ///< [0] is `rl`
  std::vector<std::string> controllers;            ///< the problem's named controllers, in file order
  std::vector<std::string> reference_controllers;  ///< named controllers as reference rows
  std::vector<TuneEntry> tunings;                  ///< those with parameters, when tuning
  std::optional<LearnerTuning> learner_tuning;     ///< when tuning and the solver declares solver.tune
  int parity = 0;                    ///< re-tune this many best tuned controllers at the learner tuning's budget
  std::optional<OracleSpec> oracle;  ///< the oracle's solver, when it runs
  std::string no_oracle;             ///< why there is no oracle row (empty: there is, or --no-optimal)
  std::vector<ImportEntry> imports;
  std::vector<PlantEntry> plants{PlantEntry{}};  ///< [0] the nominal model, then each --mismatch level
  bool mpc = false;                              ///< the mpc controllers are rows (--mpc, --mismatch)
  std::optional<double> plant_level;             ///< set on a copy that reports one perturbed level
  std::vector<BenchItem> bench;
};

/// The declared experiment into the plan: each flag not given takes its value (plan.options).
void apply_experiment(ComparePlan& plan);
/// The references' solver section (plan.oracle) from the experiment, checked against the problem.
void plan_references(ComparePlan& plan);
/// Each study's key is read by the problem's solver (loaded with it set), or an error at the key.
void check_studies(Context& ctx, const ComparePlan& plan);
/// The problem with `sets`, every override checked against the keys it read.
std::shared_ptr<const Problem> load_checked(Context& ctx, const std::string& file,
                                            const std::vector<std::string>& sets);

/// Loads the problem (and one per benchmarked learner), checks every option and override, and
/// writes OUT/resolved.yaml. Throws mdp::Error before anything runs.
ComparePlan make_plan(Context& ctx, const CompareOptions& options);
/// The problem with the learner tuning's settings (read from its file; they win over --set).
std::shared_ptr<const Problem> load_tuned_learner(Context& ctx, const ComparePlan& plan);

// --- run --------------------------------------------------------------------------------------

struct OracleRun {
  EvalSummary rollout;                     ///< on the test scenarios, row `optimal`
  std::unique_ptr<Controller> controller;  ///< for the trajectory plots
  double wall_seconds = 0, cpu_seconds = 0;
  double grid_estimate = 0;  ///< the grid's estimate of the mean reward
};

/// A re-tuning of a tuned controller at budget parity: as many evaluations as the learner's tuning
/// budget buys at the controller's own cost per evaluation, counted in environment steps (default:
/// the same on every run) or in measured CPU seconds (--parity-budget cpu).
struct ParityEntry {
  TuneEntry tune;              ///< its files (NAME@FILE spec; row NAME@parity)
  long evals = 0;              ///< the evaluation budget
  std::string unit;            ///< `env_steps` or `cpu_seconds`: what the budget counts
  double budget = 0;           ///< the learner tuning's env steps or CPU seconds
  double per_evaluation = 0;   ///< the controller's first tuning's cost per evaluation, same unit
  double train_objective = 0;  ///< the first tuning's training-scenario objective (why chosen)
};

/// What a learner's training gave, as data (a solver of any plugin: it need write no file).
struct TrainedRun {
  TrainingLog log;                           ///< its learning curve and timings
  std::shared_ptr<const Controller> policy;  ///< null when read back: DIR/policy.bin is the policy
};

struct RunOutputs {
  double train_seconds = 0;  ///< the train+tune pools' wall time
  /// Every learner training by its folder: its results as its solver returned them, or read back
  /// from the folder when an earlier run had finished it.
  std::map<std::filesystem::path, TrainedRun> trainings;
  /// The training in `dir` (mdp::Error when the run has none).
  const TrainedRun& training(const std::filesystem::path& dir) const;
  /// Its policy on `p`: DIR/policy.bin where the solver wrote one, else the policy it returned.
  NamedController policy_of(const Problem& p, const std::filesystem::path& dir) const;
  std::optional<OracleRun> oracle;
  std::shared_ptr<const Problem> tuned_learner;  ///< the problem with the tuned settings (rl@tuned)
  std::vector<ParityEntry> parity;               ///< the budget-parity re-tunes, best first
};

/// Tunes the learner and the controllers and trains every learner's seeds; then trains
/// rl@tuned and re-tunes the best controllers at budget parity (finished ones are skipped, so a
/// rerun resumes), then solves the oracle. Ctrl-C: an mdp::Error saying how to resume. Under mpirun
/// the jobs run over the ranks and rank 0 alone returns the outputs (the others: empty ones).
RunOutputs run_plan(Context& ctx, const ComparePlan& plan);

// --- evaluate ---------------------------------------------------------------------------------

struct RowInfo {
  RowKind kind = RowKind::controller;
  std::string family;       ///< controllers: Problem::controller_family (LAW-SENSOR -> LAW)
  std::string source;       ///< imported: the results file it came from
  double eval_seconds = 0;  ///< wall time of its evaluation (controllers with their own costs, e.g. MPC)
  /// Model-predictive rows: the controller's own compute time per decision (CPU-thread seconds
  /// in act(), over the decisions taken); 0 for other rows.
  double decision_seconds = 0;
};

struct CompareResults {
  std::vector<EvalSummary> rows;  ///< report order: learners, oracle, controllers, tuned, imported
  std::vector<RowInfo> info;      ///< per row
  const EvalSummary* find(const std::string& name) const;
  void add(EvalSummary row, RowInfo info);
};

/// Every row on the test scenarios (one CompareResults per plan plant).
std::vector<CompareResults> evaluate_plan(const ComparePlan& plan, const RunOutputs& run);
/// The rows of `entry` (checked: same problem, scenarios and figures as `plan`'s).
std::vector<EvalSummary> read_included_rows(const ComparePlan& plan, const ImportEntry& entry);

// --- report -----------------------------------------------------------------------------------

/// One row's statistics over its seeds and the test scenarios (docs/statistics.md).
struct RowStatistics {
  stats::Runs runs;  ///< [seed][scenario]: the learner's seed rows, or the row itself as one seed
  stats::Interval mean, median, iqm, optimality_gap;
  stats::Profile profile;  ///< normalised only
};

/// rl@tuned against one NAME@tuned row on the objective's figure: the paired per-scenario
/// difference, rl@tuned's seed k minus the row (oriented: negated for a minimised figure, so above 0
/// is better), bootstrapped like every interval; won: the estimate is above 0 and so is the whole interval.
struct Duel {
  std::size_t rival = 0;  ///< row index
  stats::Interval difference;
  bool won = false;
};

/// The statistics of every row of a results table, in row order.
struct CompareStatistics {
  std::string figure;       ///< `normalised_score`, or the objective's figure where that is not defined
  bool normalised = false;  ///< the oracle defines the normalised score (optimality gap, profiles)
  stats::BootstrapOptions bootstrap;
  std::vector<double> taus;  ///< the performance profiles' thresholds
  std::vector<RowStatistics> rows;
  std::vector<std::vector<stats::Interval>> improvement;  ///< [a][b]: P(row a > row b), paired per scenario
  std::optional<std::size_t> tuned_learner;               ///< the rl@tuned row, when there is one
  std::vector<Duel> duels;                                ///< rl@tuned against every tuned row
};
CompareStatistics compute_statistics(const ComparePlan& plan, const CompareResults& results);
/// Adds each row's statistics and the top-level `bootstrap` record to results.json.
void add_statistics_json(nlohmann::json& j, const CompareResults& results, const CompareStatistics& st);
nlohmann::json interval_json(const stats::Interval& i);

/// results.json, scenarios.csv, table.md and (with --solvers) solvers.md; returns table.md's text.
std::string write_tables(const ComparePlan& plan, const RunOutputs& run, const CompareResults& results,
                         const CompareStatistics& st);
/// plots/learning_curve, plots/profiles and the problem's trajectory plots.
void write_plots(const ComparePlan& plan, const RunOutputs& run, const CompareResults& results,
                 const CompareStatistics& st);
/// --mismatch: each level's tables (OUT/mismatch/LEVEL/) and the summary over levels
/// (mismatch.md, mismatch.json, plots/mismatch): results[0] is the nominal model's.
void write_mismatch(const ComparePlan& plan, const RunOutputs& run, const std::vector<CompareResults>& results,
                    const CompareStatistics& nominal_statistics);
/// The declared studies (NAME.json, plots/NAME) and, with --front, the front (plots/front).
void run_studies(Context& ctx, const ComparePlan& plan);
void run_front(Context& ctx, const ComparePlan& plan, const CompareResults& results);

/// The oracle's row, and whether the normalised score (R − R_worst)/(R_optimal − R_worst) of the
/// mean reward is defined: only for that objective (Objective::normalisable), and not when the
/// oracle does no better than the worst step reward.
struct Score {
  const EvalSummary* optimal = nullptr;
  double worst = 0;
  bool defined = false;
  double of_reward(double r) const { return (r - worst) / (optimal->at(kMeanReward).mean - worst); }
  double of(const EvalSummary& r) const { return of_reward(r.at(kMeanReward).mean); }
};
Score score_of(const Problem& p, const CompareResults& results);

/// The row name of the best (by the objective) untuned and tuned row of each family.
struct FamilyBest {
  std::string family;
  const EvalSummary* untuned = nullptr;
  const EvalSummary* tuned = nullptr;
};
std::vector<FamilyBest> family_bests(const ComparePlan& plan, const CompareResults& results);

}  // namespace mdp::app
