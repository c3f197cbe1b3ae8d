// Stage 2 of `mdp compare`: every training and tuning in one parallel pool (a job whose output is
// on disk is skipped, so rerunning the command resumes), then the oracle's solve. Under mpirun the
// pool's jobs are shared over the ranks first (docs/mpi.md).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>

#include <fmt/format.h>

#include "compare_solvers.hpp"
#include "compare_stages.hpp"
#include "mdp/controller_spec.hpp"
#include "mdp/io.hpp"
#include "mdp/optim/learner_tune.hpp"
#include "mdp/optim/tune.hpp"
#include "mdp/parallel.hpp"
#include "mdp/progress.hpp"
#include "mdp/registry.hpp"
#include "mdp/runs/train.hpp"
#include "mpi_runner.hpp"

namespace mdp::app {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

using ProgressFn = std::function<void(long done, long total)>;
struct Job {
  std::string label;
  std::function<void(ProgressFn)> run;
  std::vector<std::size_t> after = {};  ///< jobs of the same pool that must finish first
};

[[noreturn]] void interrupted() { throw Error("interrupted: rerun the same command to resume"); }

/// Under mpirun a job that does its work (one not found done on disk) says so with its rank: the
/// MPI test counts these lines to check that no job ran twice.
void say_running(const std::string& label) {
  if (mpi::distributed()) fmt::print(stderr, "compare: rank {} runs {}\n", mpi::rank(), label);
}

/// rl@tuned's problem where the learner tuning ran on another rank: read from its file.
std::shared_ptr<const Problem> tuned_problem(Context& ctx, const ComparePlan& plan) {
  static std::mutex mu;  // (loading may load plugin libraries into the shared registry)
  std::lock_guard lock(mu);
  return load_tuned_learner(ctx, plan);
}

/// Seed k's training of `l` (on `problem`) into its folder (skipped when done); what it cost goes
/// to DIR/train_cost.json (this thread's CPU time: the training and its evaluations run on it).
/// `problem` is read when the job runs (rl@tuned's is loaded by the learner tuning job it waits for;
/// under mpirun that job may have run on another rank, and then its file is read here).
/// What it gives goes to `out` (the job's own slot of RunOutputs::trainings). A finished training
/// is read back when its solver wrote its policy file; one whose policy lived only in memory (a
/// solver that writes no files) trains again, to the same result.
Job training(Context& ctx, const ComparePlan& plan, const LearnerEntry& l,
             const std::shared_ptr<const Problem>& problem, int k, TrainedRun& out) {
  const auto dir = l.dirs[static_cast<std::size_t>(k)];
  const auto label = fmt::format("{}-seed{}", l.name, k + 1);
  return {label, [&ctx, &plan, &problem, dir, k, &out, label](ProgressFn progress) {
            if (std::filesystem::exists(dir / "done") && std::filesystem::exists(dir / "policy.bin")) {
              out.log = runs::read_training_log(dir);
              return;
            }
            say_running(label);
            runs::TrainOptions t;
            t.seed = static_cast<std::uint64_t>(k + 1);
            t.resume = true;
            t.checkpoint_every = plan.options.quick ? 0 : 10000;
            if (plan.options.quick) t.eval_every = 300;
            t.threads = 1;
            t.stop = StopCondition(&ctx.stop);
            t.progress = [progress](long d, long n, const std::string&) { progress(d, n); };
            const double cpu0 = thread_cpu_seconds();
            const auto p = problem ? problem : tuned_problem(ctx, plan);
            auto r = runs::train_to_dir(*p, dir, t);
            if (is_interrupted(r.status)) interrupted();
            out.log = std::move(r.log);
            out.policy = std::move(r.policy);
            RunCost c;
            c.wall_seconds = r.seconds;
            c.cpu_seconds = thread_cpu_seconds() - cpu0;
            c.env_steps = static_cast<double>(r.env_steps);
            c.episodes = static_cast<double>(r.episodes);
            write_cost(dir / "train_cost.json", c);
            write_atomic(dir / "done", fmt::format("{}\n", r.seconds));
          }};
}

/// The tuning of one named controller on the training scenarios with `evals` evaluations (skipped
/// when its file exists).
Job tuning(Context& ctx, const ComparePlan& plan, const TuneEntry& e, long evals, const std::string& label) {
  return {label, [&ctx, &plan, e, evals, label](ProgressFn progress) {
            if (std::filesystem::exists(e.file)) return;
            say_running(label);
            optim::TuneOptions t;
            t.max_evals = evals;
            t.seed = 1;
            t.threads = 1;
            t.stop = StopCondition(&ctx.stop);
            if (plan.options.quick) t.train_scenarios = 50;
            if (!e.grid.empty()) {
              t.grid = e.grid;
              t.max_evals = static_cast<long>(e.grid.size()) + 1;
              t.train_scenarios = e.grid_scenarios;
            }
            const long total = t.max_evals;
            t.progress = [progress, total](long evals, long, double) { progress(evals, total); };
            const double cpu0 = thread_cpu_seconds();
            const auto r = optim::tune_controller(*plan.problem, e.controller, t);
            if (is_interrupted(r.status)) interrupted();
            RunCost c;
            c.wall_seconds = r.seconds;
            c.cpu_seconds = thread_cpu_seconds() - cpu0;
            c.env_steps = static_cast<double>(r.env_steps);
            c.evaluations = static_cast<double>(r.evals);
            write_cost(e.cost_file, c);
            optim::write_tuned_file(e.file, r, t);
          }};
}

/// The search over the learner's solver.tune space on the training scenarios; writes its file last.
void search_learner(Context& ctx, const ComparePlan& plan, const ProgressFn& progress) {
  const auto& lt = *plan.learner_tuning;
  auto o = lt.options;
  o.stop = StopCondition(&ctx.stop);
  const long total = optim::planned_trainings(o);
  o.progress = [progress, total](long done, long, double) { progress(done, total); };
  std::mutex load_mutex;  // (loading may load plugin libraries into the shared registry)
  const optim::ProblemLoader load = [&](const std::vector<Override>& extra) {
    std::vector<Override> ov = extra;  // (the first override of a key wins: the trial's)
    for (const auto& s : plan.sets) ov.push_back(parse_override(s));
    std::lock_guard lock(load_mutex);
    return std::shared_ptr<const Problem>(Problem::load(plan.options.problem_file, ctx.registry, ov));
  };
  const auto r = optim::tune_learner(*plan.problem, load, o);
  if (is_interrupted(r.status)) interrupted();
  optim::write_learner_tune_cost(lt.cost_file, r);
  optim::write_tuned_solver(lt.file, r, o);
}

/// rl@tuned trains on the run seeds 1..n; the search trained each setting on its own derived seed.
/// The two sets must not meet, or a reported seed would be one the search chose on.
void check_disjoint_seeds(const ComparePlan& plan) {
  const auto& o = plan.learner_tuning->options;
  for (int i = 0; i < o.first_rung; ++i)
    for (int k = 1; k <= plan.options.seeds; ++k)
      if (optim::trial_seed(o, static_cast<std::size_t>(i)) == static_cast<std::uint64_t>(k))
        throw Error(fmt::format("rl@tuned: run seed {} is one the learner tuning trained setting {} on", k, i));
}

/// The learner's search (skipped when its file exists: the file is written last, so it marks the
/// search done), then the problem with its settings into `tuned`, for the rl@tuned trainings.
Job learner_tuning(Context& ctx, const ComparePlan& plan, std::shared_ptr<const Problem>& tuned) {
  return {"rl@tune", [&ctx, &plan, &tuned](ProgressFn progress) {
            if (!std::filesystem::exists(plan.learner_tuning->file)) {
              say_running("rl@tune");
              search_learner(ctx, plan, progress);
            }
            tuned = load_tuned_learner(ctx, plan);
            check_disjoint_seeds(plan);
          }};
}

/// The `parity` best tuned controllers by their tuning objective (the training scenarios they were
/// tuned on, never the test set), each with the evaluations the learner tuning's budget buys at its
/// own tuning's cost per evaluation (never fewer than it had). Counted in environment steps, both
/// costs are counts, so every rerun plans the same evaluations; in CPU seconds they are measured.
std::vector<ParityEntry> plan_parity(const ComparePlan& plan) {
  const auto& P = *plan.problem;
  const bool cpu = plan.options.parity_budget == "cpu";
  const auto of = [cpu](const RunCost& c) { return cpu ? c.cpu_seconds : c.env_steps; };
  const double budget = of(read_cost(plan.learner_tuning->cost_file));
  const auto& train = P.train_scenarios();
  const std::size_t n = plan.options.quick ? std::min<std::size_t>(50, train.size()) : train.size();
  const std::vector<std::vector<double>> scenarios(train.begin(), train.begin() + static_cast<long>(n));
  std::vector<ParityEntry> ranked;
  for (const auto& t : plan.tunings) {
    if (!t.grid.empty()) continue;  // (an MPC's grid is not an evaluation budget)
    auto c = make_controller(P, t.controller + "@" + t.file.string());
    ParityEntry e;
    const auto summary = evaluate(P, *c.controller, t.controller, scenarios, plan.threads);
    e.train_objective = P.objective().score(summary.at(P.objective().figure).mean);
    e.unit = cpu ? "cpu_seconds" : "env_steps";
    e.budget = budget;
    const auto dir = plan.options.out / "parity";
    e.tune = {t.controller, dir / (t.controller + ".yaml"), dir / (t.controller + ".cost.json"), {}};
    const auto cost = read_cost(t.cost_file);
    e.per_evaluation = of(cost) / cost.evaluations;
    e.evals = plan.tune_evals;
    if (std::isfinite(budget) && e.per_evaluation > 0)
      e.evals = std::max(e.evals, std::lround(budget / e.per_evaluation));
    ranked.push_back(std::move(e));
  }
  std::stable_sort(ranked.begin(), ranked.end(),
                   [](const ParityEntry& a, const ParityEntry& b) { return a.train_objective > b.train_objective; });
  ranked.resize(std::min<std::size_t>(ranked.size(), static_cast<std::size_t>(plan.parity)));
  return ranked;
}

/// Runs the jobs on `threads` workers with one progress bar (each job one unit, split by its own
/// done/total). A worker takes the first job, in list order, whose `after` jobs have finished. A
/// job's exception ends the pool (no new job starts) and is rethrown once every worker stopped.
void run_pool(std::vector<Job>& jobs, int threads, Clock::time_point t0, const std::string& title) {
  std::vector<double> frac(jobs.size(), 0.0);
  std::vector<char> started(jobs.size(), 0), finished(jobs.size(), 0);
  std::exception_ptr error;
  std::mutex mu;  // guards all of the above and the bar
  std::condition_variable changed;
  Progress bar(title, 1000);
  const auto ready = [&](std::size_t i) {
    return std::all_of(jobs[i].after.begin(), jobs[i].after.end(), [&](std::size_t d) { return finished[d] != 0; });
  };
  const auto next = [&](std::unique_lock<std::mutex>& lock) -> std::optional<std::size_t> {
    for (;;) {
      bool pending = false;
      for (std::size_t i = 0; i < jobs.size() && !error; ++i)
        if (!started[i]) {
          pending = true;
          if (ready(i)) return started[i] = 1, i;
        }
      if (error || !pending) return std::nullopt;
      changed.wait(lock);
    }
  };
  const auto work = [&] {
    std::unique_lock lock(mu);
    while (const auto i = next(lock)) {
      lock.unlock();
      std::exception_ptr failed;
      try {
        jobs[*i].run([&, k = *i](long d, long n) {
          std::lock_guard guard(mu);
          frac[k] = n > 0 ? static_cast<double>(d) / static_cast<double>(n) : 0.0;
          double sum = 0;
          for (double f : frac) sum += f;
          bar.update(static_cast<long>(1000 * sum / static_cast<double>(jobs.size())), jobs[k].label);
        });
      } catch (...) {
        failed = std::current_exception();
      }
      lock.lock();
      finished[*i] = 1;
      frac[*i] = 1.0;
      if (failed && !error) error = failed;
      changed.notify_all();
    }
  };
  std::vector<std::thread> workers;
  const auto n = std::min<std::size_t>(jobs.size(), static_cast<std::size_t>(std::max(1, threads)));
  for (std::size_t w = 0; w < n; ++w) workers.emplace_back(work);
  for (auto& w : workers) w.join();
  if (error) std::rethrow_exception(error);
  bar.finish(fmt::format("{:.0f} s", seconds_since(t0)));
}

/// Under mpirun: every job once, on the first rank to ask for it (rank 0 hands them out in list
/// order as their `after` jobs finish; each rank runs `threads` at a time), its outputs in the
/// shared output folder. What a job keeps in memory stays on the rank that ran it, so rank 0 then
/// runs the pool itself: every job finds its output on disk and reads it back, as a resumed run does.
void run_over_ranks(std::vector<Job>& jobs, int threads) {
  mpi::TaskGraph graph;
  graph.lanes = threads;
  for (const auto& j : jobs) graph.after.push_back(j.after);
  const mpi::Task task = [&jobs](std::size_t i) {
    jobs[i].run([](long, long) {});
    return std::string();
  };
  mpi::run_task_graph(jobs.size(), task, graph, {"train+tune", "tasks"});
}

/// The oracle's solver, through the registry, told to measure itself on the test scenarios: its
/// rollout there is the `optimal` row (evaluated here when the solver made none).
OracleRun solve_oracle(const ComparePlan& plan) {
  const auto& P = *plan.problem;
  fmt::print(stderr, "compare: solving the dynamic-programming oracle on {} ...\n", plan.oracle->grid);
  const double cpu0 = process_cpu_seconds();  // nothing else runs now: the oracle's threads
  const auto t0 = Clock::now();
  SolveOptions so;
  so.threads = plan.threads;
  so.eval_scenarios = &P.test_scenarios();
  auto r = P.registry().make_solver(P, plan.oracle->node())->solve(P, so, SolveHooks{});
  OracleRun o;
  o.rollout = r.evaluation ? *r.evaluation : evaluate(P, *r.policy, "optimal", P.test_scenarios(), plan.threads);
  o.cpu_seconds = process_cpu_seconds() - cpu0;
  o.wall_seconds = seconds_since(t0);
  const auto estimate = r.estimates.find("grid_estimate");
  o.grid_estimate = estimate != r.estimates.end() ? estimate->second : std::nan("");
  o.rollout.controller = "optimal";
  o.controller = std::move(r.policy);
  return o;
}

/// Budget parity's re-tune k, after the learner tuning and every controller tuning: the first of
/// them to run ranks the controllers (plan_parity) for all.
Job parity_tuning(Context& ctx, const ComparePlan& plan, std::size_t k, std::once_flag& once,
                  std::vector<ParityEntry>& parity) {
  return {fmt::format("parity-{}", k + 1), [&ctx, &plan, k, &once, &parity](ProgressFn progress) {
            std::call_once(once, [&] { parity = plan_parity(plan); });
            if (k >= parity.size()) return;
            const auto& p = parity[k];
            tuning(ctx, plan, p.tune, p.evals, p.tune.controller + "@parity").run(progress);
          }};
}

}  // namespace

const TrainedRun& RunOutputs::training(const std::filesystem::path& dir) const {
  const auto it = trainings.find(dir);
  if (it == trainings.end()) throw Error(fmt::format("compare: no training in {}", dir.string()));
  return it->second;
}

NamedController RunOutputs::policy_of(const Problem& p, const std::filesystem::path& dir) const {
  const auto file = dir / "policy.bin";
  if (std::filesystem::exists(file)) return make_controller(p, "policy:" + file.string());
  const auto& t = training(dir);
  if (!t.policy)
    throw Error(fmt::format("{}: the training left no policy (no policy.bin, none returned)", dir.string()));
  return {"policy", t.policy->clone()};
}

RunOutputs run_plan(Context& ctx, const ComparePlan& plan) {
  const auto t0 = Clock::now();
  RunOutputs out;
  std::once_flag parity_once;
  // One pool, in priority order: the learner tuning (rl@tuned's trainings and the parity re-tunes
  // wait for it), the controller tunings (the parity re-tunes wait for them too), the re-tunes,
  // then the trainings, which wait for nothing but the learner tuning.
  std::vector<Job> jobs;
  std::vector<std::size_t> first;  // what the parity re-tunes wait for
  if (plan.learner_tuning) {
    first.push_back(jobs.size());
    jobs.push_back(learner_tuning(ctx, plan, out.tuned_learner));
  }
  for (const auto& e : plan.tunings) {
    first.push_back(jobs.size());
    jobs.push_back(tuning(ctx, plan, e, plan.tune_evals, e.controller + "@tune"));
  }
  const std::size_t parity = plan.learner_tuning ? std::min<std::size_t>(plan.parity, plan.tunings.size()) : 0;
  for (std::size_t k = 0; k < parity; ++k) {
    jobs.push_back(parity_tuning(ctx, plan, k, parity_once, out.parity));
    jobs.back().after = first;
  }
  for (const auto& l : plan.learners)  // each training's slot, before the jobs that fill them run
    for (const auto& d : l.dirs) out.trainings[d];
  for (const auto& l : plan.learners)
    for (int k = 0; l.source == LearnerEntry::Source::tuned && k < plan.options.seeds; ++k) {
      jobs.push_back(training(ctx, plan, l, out.tuned_learner, k, out.trainings[l.dirs[static_cast<std::size_t>(k)]]));
      jobs.back().after = {0};  // (the learner tuning)
    }
  for (const auto& l : plan.learners)
    if (l.trains && l.source == LearnerEntry::Source::trained)
      for (int k = 0; k < plan.options.seeds; ++k)
        jobs.push_back(training(ctx, plan, l, l.problem, k, out.trainings[l.dirs[static_cast<std::size_t>(k)]]));
  if (mpi::rank() == 0) fmt::print(stderr, "compare: {} tasks over {} ranks\n", jobs.size(), mpi::size());
  if (mpi::distributed()) {
    run_over_ranks(jobs, plan.threads);
    if (mpi::rank() != 0) return out;  // (rank 0 alone reads the outputs back, evaluates and reports)
  }
  run_pool(jobs, plan.threads, t0, "train+tune");
  out.train_seconds = seconds_since(t0);
  if (plan.oracle) out.oracle = solve_oracle(plan);
  return out;
}

}  // namespace mdp::app
