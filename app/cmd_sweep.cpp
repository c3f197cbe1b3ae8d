// mdp sweep: train and evaluate over a grid of settings and seeds, in parallel, resumable.
#include <fmt/format.h>

#include "app.hpp"
#include "mdp/io.hpp"
#include "mpi_runner.hpp"
#include "report_html.hpp"
#include "sweep.hpp"

namespace mdp::app {

void add_sweep_command(CLI::App& app, Context& ctx) {
  struct Opts {
    SweepSpec spec;
    std::vector<std::string> grids;
    std::string out;
  };
  auto o = std::make_shared<Opts>();
  auto* cmd = app.add_subcommand("sweep", "train and evaluate at every point of a grid of settings, for several seeds");
  cmd->add_option("problem", o->spec.problem_file, "problem file (YAML)")->required();
  cmd->add_option("--grid", o->grids,
                  "key=v1,v2,... or key=start:stop:step (repeatable: Cartesian product); a solver parameter "
                  "(solver.NAME, see mdp validate) is checked against its range")
      ->required();
  cmd->add_option("--seeds", o->spec.seeds, "seeds per point (seeds 1..N)")->transform(whole_number(1, 1000));
  cmd->add_option("--seed", o->spec.seed_base, "first seed")->transform(whole_number(0));
  cmd->add_option("--solver", o->spec.solver, "solver (default: the problem's)");
  cmd->add_option("--eval-every", o->spec.eval_every, "learning-curve evaluation interval (episodes)")
      ->transform(whole_number(0));
  cmd->add_option("--checkpoint-every", o->spec.checkpoint_every, "checkpoint interval (episodes)")
      ->transform(whole_number(0));
  cmd->add_option("--threads", o->spec.threads, "concurrent jobs (default: all cores)")->transform(thread_count());
  cmd->add_option("--set", o->spec.sets, "override a configuration value for every job: key.path=value");
  cmd->add_option("--out", o->out, "output folder")->required();
  cmd->callback([&ctx, o] {
    install_stop_handler(ctx);
    o->spec.out = o->out;
    for (const auto& g : o->grids) o->spec.grid.push_back(parse_grid(g));
    {
      // Every value of a solver parameter against its declared range, then every point loaded once:
      // a bad value or key fails before any training starts.
      std::vector<Override> base;
      for (const auto& s : o->spec.sets) base.push_back(parse_override(s));
      const auto base_problem = Problem::load(o->spec.problem_file, ctx.registry, std::move(base), o->spec.solver);
      check_solver_axes(o->spec.grid, *base_problem->make_solver(), base_problem->solver_type());
      for (const auto& job : make_jobs(o->spec)) {
        if (job.seed_index != 0) continue;
        std::vector<Override> ov;
        for (const auto& s : job.sets) ov.push_back(parse_override(s));
        auto p = Problem::load(o->spec.problem_file, ctx.registry, std::move(ov), o->spec.solver);
        check_overrides(*p);
      }
    }
    auto results = run_sweep(ctx, o->spec);
    if (mpi::rank() != 0) return;  // rank 0 gathered the results and wrote the outputs
    write_run_record(o->spec.out / "run.json", ctx.start,
                     nlohmann::json::parse(read_file(o->spec.out / "timing.json")));
    write_report(o->spec.out);
    fmt::print("{}", read_file(o->spec.out / "table.md"));
    fmt::print("wrote {}/report.html, sweep.json, sweep.csv, table.md, timing.json, run.json ({} jobs)\n",
               o->spec.out.string(), results.size());
  });
}

}  // namespace mdp::app
