// Stage 2 of `mdp compare`: every training and tuning in one parallel pool (a job whose output is
// on disk is skipped, so rerunning the command resumes), then the oracle's solve.
#include <chrono>
#include <functional>
#include <mutex>

#include <fmt/format.h>

#include "compare_solvers.hpp"
#include "compare_stages.hpp"
#include "mdp/io.hpp"
#include "mdp/optim/tune.hpp"
#include "mdp/parallel.hpp"
#include "mdp/progress.hpp"
#include "mdp/rl/train.hpp"

namespace mdp::app {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

using ProgressFn = std::function<void(long done, long total)>;
struct Job {
  std::string label;
  std::function<void(ProgressFn)> run;
};

[[noreturn]] void interrupted() { throw Error("interrupted: rerun the same command to resume"); }

/// Seed k's training of `l` into its folder (skipped when done); what it cost goes to
/// DIR/train_cost.json (this thread's CPU time: the training and its evaluations run on it).
Job training(Context& ctx, const ComparePlan& plan, const LearnerEntry& l, int k) {
  const auto dir = l.dirs[static_cast<std::size_t>(k)];
  return {fmt::format("{}-seed{}", l.name, k + 1), [&ctx, &plan, &l, dir, k](ProgressFn progress) {
            if (std::filesystem::exists(dir / "done")) return;
            rl::TrainOptions t;
            t.seed = static_cast<std::uint64_t>(k + 1);
            t.resume = true;
            t.checkpoint_every = plan.options.quick ? 0 : 10000;
            if (plan.options.quick) t.eval_every = 300;
            t.threads = 1;
            t.stop = StopCondition(&ctx.stop);
            t.progress = [progress](long d, long n, const std::string&) { progress(d, n); };
            const double cpu0 = thread_cpu_seconds();
            const auto r = rl::train_to_dir(*l.problem, dir, t);
            if (is_interrupted(r.status)) interrupted();
            RunCost c;
            c.wall_seconds = r.seconds;
            c.cpu_seconds = thread_cpu_seconds() - cpu0;
            c.env_steps = static_cast<double>(r.env_steps);
            c.episodes = static_cast<double>(r.episodes);
            write_cost(dir / "train_cost.json", c);
            write_atomic(dir / "done", fmt::format("{}\n", r.seconds));
          }};
}

/// The tuning of one named controller on the training scenarios (skipped when its file exists).
Job tuning(Context& ctx, const ComparePlan& plan, const TuneEntry& e) {
  return {e.controller + "@tune", [&ctx, &plan, &e](ProgressFn progress) {
            if (std::filesystem::exists(e.file)) return;
            optim::TuneOptions t;
            t.max_evals = plan.tune_evals;
            t.seed = 1;
            t.threads = 1;
            t.stop = StopCondition(&ctx.stop);
            if (plan.options.quick) t.train_scenarios = 50;
            const long total = plan.tune_evals;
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

/// Runs the jobs on the plan's threads with one progress bar (each job one unit, split by its own
/// done/total). A job's exception ends the pool and propagates.
void run_pool(std::vector<Job>& jobs, int threads, Clock::time_point t0) {
  std::vector<double> frac(jobs.size(), 0.0);
  std::mutex mu;
  Progress bar("train+tune", 1000);
  parallel_for(jobs.size(), threads, [&](std::size_t i, int) {
    jobs[i].run([&, i](long d, long n) {
      std::lock_guard lock(mu);
      frac[i] = n > 0 ? static_cast<double>(d) / static_cast<double>(n) : 0.0;
      double s = 0;
      for (double f : frac) s += f;
      bar.update(static_cast<long>(1000 * s / static_cast<double>(jobs.size())), jobs[i].label);
    });
    std::lock_guard lock(mu);
    frac[i] = 1.0;
  });
  bar.finish(fmt::format("{:.0f} s", seconds_since(t0)));
}

OracleRun solve_oracle(const ComparePlan& plan) {
  const auto& d = *plan.oracle;
  std::string grid;
  for (const auto& a : d.grid) grid += fmt::format("{}{}×{}", grid.empty() ? "" : ", ", a.variable, a.points);
  fmt::print(stderr, "compare: solving the dynamic-programming oracle on {} ...\n", grid);
  const double cpu0 = process_cpu_seconds();  // nothing else runs now: the oracle's threads
  auto r = dp::solve_optimal(*plan.problem, d, plan.threads);
  OracleRun o;
  o.cpu_seconds = process_cpu_seconds() - cpu0;
  o.wall_seconds = r.seconds;
  o.grid_estimate = r.grid_estimate_mean.mean;
  o.rollout = std::move(r.rollout);
  o.rollout.controller = "optimal";
  o.controller = std::move(r.controller);
  return o;
}

}  // namespace

RunOutputs run_plan(Context& ctx, const ComparePlan& plan) {
  const auto t0 = Clock::now();
  std::vector<Job> jobs;
  for (const auto& l : plan.learners)
    if (l.trains)
      for (int k = 0; k < plan.options.seeds; ++k) jobs.push_back(training(ctx, plan, l, k));
  for (const auto& e : plan.tunings) jobs.push_back(tuning(ctx, plan, e));
  run_pool(jobs, plan.threads, t0);
  RunOutputs out;
  out.train_seconds = seconds_since(t0);
  if (plan.oracle) out.oracle = solve_oracle(plan);
  return out;
}

}  // namespace mdp::app
