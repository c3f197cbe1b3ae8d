// `mdp compare`: the four stages (compare_stages.hpp) in order, then the summary on stdout. Under
// mpirun every rank plans (the plan is deterministic) and shares the run stage's jobs and the
// studies' trainings; rank 0 alone evaluates and writes the outputs.
#include "compare.hpp"

#include <chrono>

#include <fmt/format.h>

#include "compare_stages.hpp"
#include "mdp/io.hpp"
#include "mpi_runner.hpp"
#include "report_inputs.hpp"

namespace mdp::app {

void run_compare(Context& ctx, const CompareOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto plan = make_plan(ctx, options);
  const bool lead = mpi::rank() == 0;
  if (lead)
    fmt::print(stderr, "compare: {} ({} test scenarios), {} RL seeds, {} controllers, {} threads\n",
               plan.problem->name(), plan.problem->test_scenarios().size(), plan.options.seeds, plan.controllers.size(),
               plan.threads);
  const auto run = run_plan(ctx, plan);
  if (!lead) {  // the studies' sweeps train over every rank; their files are rank 0's
    run_studies(ctx, plan);
    if (plan.options.front) run_front(ctx, plan, {});
    mpi::wait_for_all();
    return;
  }
  const auto results = evaluate_plan(plan, run);
  const auto& nominal = results.front();
  const auto st = compute_statistics(plan, nominal);
  const auto md = write_tables(plan, run, nominal, st);
  write_plots(plan, run, nominal, st);
  write_mismatch(plan, run, results, st);
  run_studies(ctx, plan);
  if (plan.options.front) run_front(ctx, plan, nominal);
  write_compare_report(ctx, plan);  // run.json and report.html, from the folder's files

  fmt::print("{}", md);
  const bool solvers_md = std::filesystem::exists(options.out / "solvers.md") && (!plan.bench.empty() || options.tune);
  if (solvers_md) fmt::print("\n{}", read_file(options.out / "solvers.md"));
  if (plan.plants.size() > 1) fmt::print("\n{}", read_file(options.out / "mismatch.md"));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  fmt::print("\nwrote {}: report.html, results.json, scenarios.csv, table.md, {}resolved.yaml, plots/ ({:.0f} s)\n",
             options.out.string(), solvers_md ? "solvers.md, " : "", seconds);
  mpi::wait_for_all();
}

}  // namespace mdp::app
