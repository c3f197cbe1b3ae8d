// mdp compare: the problem's declared experiment end to end (docs/experiment.md): trains the learners
// (several seeds in parallel), tunes the named controllers on the training scenarios, solves the
// references, evaluates everything on the test scenarios, and writes the tables, JSON, CSV and plots.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include <fmt/format.h>

#include "app.hpp"
#include "compare.hpp"
#include "mdp/controller_spec.hpp"
#include "mdp/io.hpp"

namespace mdp::app {

void add_compare_command(CLI::App& app, Context& ctx) {
  auto o = std::make_shared<CompareOptions>();
  auto* cmd = app.add_subcommand("compare",
                                 "the problem's declared experiment: train the learners, tune the controllers, "
                                 "evaluate, tables and plots (docs/experiment.md)");
  cmd->add_option("problem", o->problem_file, "problem file (YAML)")->required();
  cmd->add_option("--out", o->out, "output folder")->required();
  cmd->add_flag("--front", o->front, "also train RL for log10 w = 3 ... 4.5 and plot the energy-comfort front");
  cmd->add_flag("--quick", o->quick, "small budgets, every step and output kept (a first look; tests)");
  cmd->add_option("--seeds", o->seeds, "RL seeds (default 3)")->transform(whole_number(1, 100));
  cmd->add_option("--bootstrap", o->bootstrap_resamples,
                  "bootstrap resamples of every statistic's 95 % interval (default 2000)")
      ->transform(whole_number(100, 1000000));
  cmd->add_option("--bootstrap-seed", o->bootstrap_seed, "seed of the bootstrap (default 1)");
  cmd->add_option("--threads", o->threads, "worker threads (default: all cores)")->transform(thread_count());
  cmd->add_option("--tune-evals", o->tune_evals, "evaluations per controller when tuning (default 120; quick 12)")
      ->transform(whole_number(1));
  cmd->add_option("--tune-episodes", o->tune_episodes,
                  "the learner search's last rung, in episodes (default: a quarter of solver.episodes; rl@tuned then "
                  "trains at all of them)")
      ->transform(whole_number(1));
  cmd->add_option("--parity", o->parity,
                  "re-tune this many best tuned controllers with the learner tuning's budget (rows NAME@parity; "
                  "default 3, 0: none)")
      ->transform(whole_number(0, 100));
  cmd->add_option("--parity-budget", o->parity_budget,
                  "what the parity budget counts: steps (the learner tuning's environment steps; default, "
                  "reproducible) or cpu (its CPU seconds; differs between runs and machines)")
      ->check(CLI::IsMember({"steps", "cpu"}));
  cmd->add_flag("!--no-tune", o->tune, "skip tuning the hand-coded controllers and the learner (rl@tuned)");
  cmd->add_flag("!--no-alpha", o->alpha, "skip the experiment's studies (e.g. the learning-rate study)");
  cmd->add_flag("!--no-optimal", o->optimal, "skip the experiment's references (the `optimal` row and reference rows)");
  cmd->add_option("--solvers", o->solvers,
                  "solver benchmark: comma-separated solver types to train and compare (`mdp list` names them), "
                  "or NAME=TYPE (a named variant: give its settings with --solver-set NAME:key=value), plus nlopt-tune "
                  "(the tuned baselines) and dynamic-programming (the oracle); writes solvers.md")
      ->delimiter(',');
  cmd->add_option("--solver-set", o->solver_sets,
                  "an override for one --solvers entry only: SOLVER:key.path=value (repeatable), "
                  "e.g. TYPE:solver.traces=dutch");
  cmd->add_option("--include", o->includes,
                  "rows of another run: RESULTS.json[:ROW,ROW...] (its scenarios.csv beside it; the same problem and "
                  "test scenarios), added to the tables (repeatable)");
  cmd->add_flag("--mpc", o->mpc,
                "add the problem's model-predictive controllers (type mpc) and their grid tunings (rows mpc, "
                "mpc@tuned)");
  cmd->add_option("--mismatch", o->mismatch,
                  "also evaluate every row on perturbed plants at these relative widths of the problem's "
                  "plant_variation (e.g. 0.1,0.2,0.3; implies --mpc); writes OUT/mismatch/")
      ->delimiter(',');
  cmd->add_option("--mpc-grid", o->mpc_grid,
                  "the horizon:block pairs mpc@tuned tries on the training scenarios (default "
                  "20:10,30:15,40:20,60:30,30:30; --quick 20:20,30:30,40:40)")
      ->delimiter(',');
  cmd->add_option("--set", o->sets, "override a configuration value: key.path=value (repeatable)");
  cmd->callback([&ctx, o, cmd] {
    for (const auto* opt : cmd->get_options())
      if (opt->count() > 0) o->given.insert(opt->get_name());
    install_stop_handler(ctx);
    run_compare(ctx, *o);
  });
}

}  // namespace mdp::app
