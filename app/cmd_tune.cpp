// mdp tune: NLopt tuning of one named controller on the training scenarios (writes NAME@FILE.yaml
// parameters and shows untuned vs tuned on the test set), or with --solver TYPE successive halving
// over a learning solver's `solver.tune` space (writes FILE.yaml and FILE.cost.json).
#include <limits>
#include <mutex>

#include <nlohmann/json.hpp>

#include <cmath>
#include <sstream>

#include <fmt/format.h>

#include "app.hpp"
#include "mdp/controller_spec.hpp"
#include "mdp/evaluate.hpp"
#include "mdp/io.hpp"
#include "mdp/optim/learner_tune.hpp"
#include "mdp/optim/tune.hpp"
#include "mdp/progress.hpp"
#include "mpi_runner.hpp"
#include "report.hpp"
#include "report_html.hpp"

namespace mdp::app {
namespace {

struct SolverTuneOpts {
  std::string type;
  optim::LearnerTuneOptions tune;
};

/// A trial as text for its trip between ranks (the score of a diverged trial is -inf: not JSON).
std::string trial_text(const optim::LearnerTrial& t) {
  return nlohmann::json{
      {"setting", t.setting},   {"rung", t.rung},   {"episodes", t.episodes},   {"score", t.diverged ? 0.0 : t.score},
      {"diverged", t.diverged}, {"error", t.error}, {"env_steps", t.env_steps}, {"cpu_seconds", t.cpu_seconds}}
      .dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

optim::LearnerTrial trial_from(const std::string& text) {
  const auto j = nlohmann::json::parse(text);
  optim::LearnerTrial t;
  t.setting = j["setting"];
  t.rung = j["rung"];
  t.episodes = j["episodes"];
  t.diverged = j["diverged"];
  t.score = t.diverged ? -std::numeric_limits<double>::infinity() : j["score"].get<double>();
  t.error = j["error"];
  t.env_steps = j["env_steps"];
  t.cpu_seconds = j["cpu_seconds"];
  return t;
}

/// Under mpirun: each rung's trainings shared over the ranks (one at a time per rank), every rank
/// then holding every trial, so all ranks promote the same settings; the doubles travel as JSON
/// numbers, which round-trip exactly.
optim::TrialRunner mpi_trials(bool quiet) {
  return [quiet](std::size_t n, const std::function<optim::LearnerTrial(std::size_t)>& trial) {
    const auto texts = mpi::run_tasks_everywhere(n, [&](std::size_t i) { return trial_text(trial(i)); },
                                                 {"rung", "trainings", !quiet});
    std::vector<optim::LearnerTrial> out;
    for (const auto& t : texts) out.push_back(trial_from(t));
    return out;
  };
}

nlohmann::json read_cost_json(const std::filesystem::path& file) {
  const auto j = nlohmann::json::parse(read_file(file), nullptr, false);
  return j.is_discarded() ? nlohmann::json::object() : j;
}

/// Beside a controller's FILE.yaml, for its page: FILE.parameters.json (the declared parameters)
/// and FILE.run.json (the command, version and the tuning's time).
void write_tune_report_inputs(const Context& ctx, const std::filesystem::path& out, const std::string& controller,
                              const optim::TuneResult& r) {
  auto list = nlohmann::json::array();
  for (const auto& p : r.defaults)
    list.push_back({{"name", p.name}, {"value", p.value}, {"min", p.min}, {"max", p.max}});
  write_atomic(std::filesystem::path(out).replace_extension(".parameters.json"),
               nlohmann::json{{controller, list}}.dump(2) + "\n");
  write_run_record(std::filesystem::path(out).replace_extension(".run.json"), ctx.start,
                   {{"tuning_wall_seconds", r.seconds}});
}

void tune_solver(Context& ctx, const ProblemOptions& po, const SolverTuneOpts& so, const std::string& out, bool quiet) {
  auto p = load_problem(ctx, po, so.type);
  check_overrides(*p);
  if (out.empty()) throw Error("mdp tune --solver: --out FILE.yaml is required");
  auto opts = so.tune;
  const bool lead = mpi::rank() == 0;  // (under mpirun rank 0 reports and writes; all ranks train)
  if (mpi::distributed()) opts.run_trials = mpi_trials(quiet);
  Progress bar("tune " + p->solver_type(), optim::planned_trainings(opts), !quiet && lead && !mpi::distributed());
  opts.stop = StopCondition(&ctx.stop);
  opts.progress = [&](long done, long, double best) { bar.update(done, fmt::format("best {:.6g}", best)); };
  std::mutex load_mutex;  // (loading may load plugin libraries into the shared registry)
  const optim::ProblemLoader load = [&](const std::vector<Override>& extra) {
    std::vector<Override> ov = extra;  // (the first override of a key wins: the trial's)
    for (const auto& s : po.sets) ov.push_back(parse_override(s));
    std::lock_guard lock(load_mutex);
    return Problem::load(po.file, ctx.registry, std::move(ov), so.type);
  };
  const auto r = optim::tune_learner(*p, load, opts);
  bar.finish(std::string(to_string(r.status)));
  if (!lead) return;
  optim::write_tuned_solver(out, r, opts);
  const auto cost = std::filesystem::path(out).replace_extension(".cost.json");
  optim::write_learner_tune_cost(cost, r);
  fmt::print("{}: {} trainings, {} environment steps, {:.1f} s CPU, {:.1f} s wall ({})\n", r.solver, r.trainings,
             r.env_steps, r.cpu_seconds, r.wall_seconds, to_string(r.status));
  fmt::print("best: setting {} (training-scenario {} {:.6g}):", r.best, r.score_figure, r.best_score);
  for (const auto& [k, v] : r.settings[r.best]) fmt::print(" {}={}", k, v);
  write_run_record(std::filesystem::path(out).replace_extension(".run.json"), ctx.start, read_cost_json(cost));
  fmt::print("\nwrote {}, {} and {}\n", out, cost.string(), write_report(out).string());
}

/// --grid NAME=V1,V2,... (repeatable): every combination, the first NAME varying slowest.
std::vector<optim::GridPoint> grid_points(const std::vector<std::string>& axes) {
  std::vector<optim::GridPoint> points;
  if (axes.empty()) return points;
  points.emplace_back();
  for (const auto& axis : axes) {
    const auto eq = axis.find('=');
    if (eq == std::string::npos || eq == 0) throw Error(fmt::format("--grid {}: expected NAME=V1,V2,...", axis));
    std::vector<double> values;
    std::stringstream in(axis.substr(eq + 1));
    for (std::string v; std::getline(in, v, ',');) {
      std::size_t used = 0;
      double x = 0;
      try {
        x = std::stod(v, &used);
      } catch (const std::exception&) {}
      if (used == 0 || used != v.size() || !std::isfinite(x))
        throw Error(fmt::format("--grid {}: '{}' is not a number", axis, v));
      values.push_back(x);
    }
    if (values.empty()) throw Error(fmt::format("--grid {}: no values", axis));
    std::vector<optim::GridPoint> next;
    for (const auto& p : points)
      for (double v : values) {
        next.push_back(p);
        next.back().emplace_back(axis.substr(0, eq), v);
      }
    points = std::move(next);
  }
  return points;
}

}  // namespace

void add_tune_command(CLI::App& app, Context& ctx) {
  struct Opts {
    ProblemOptions problem;
    std::string controller, out;
    optim::TuneOptions tune;
    double max_seconds = 0.0;  // wall-clock budget (0: none)
    bool test = true, quiet = false, list = false;
    SolverTuneOpts solver;
    std::vector<std::string> grid;  // --grid NAME=V1,V2,...
  };
  auto o = std::make_shared<Opts>();
  auto* cmd = app.add_subcommand("tune", "tune a named controller's parameters with NLopt on the training scenarios");
  add_problem_options(*cmd, o->problem);
  auto* controller =
      cmd->add_option("--controller", o->controller, "a controller declared under controllers: in the problem");
  auto* solver = cmd->add_option("--solver", o->solver.type,
                                 "a learning solver type: successive halving over its solver.tune settings instead");
  controller->excludes(solver);
  cmd->add_option("--first-rung", o->solver.tune.first_rung, "--solver: settings trained at the first rung")
      ->transform(whole_number(1, 10000))
      ->capture_default_str();
  cmd->add_option("--eta", o->solver.tune.eta, "--solver: keep the best 1/eta per rung, eta times the episodes")
      ->transform(whole_number(2, 100))
      ->capture_default_str();
  cmd->add_option("--rungs", o->solver.tune.rungs, "--solver: rungs, the last at the full episodes")
      ->transform(whole_number(1, 20))
      ->capture_default_str();
  cmd->add_option("--episodes", o->solver.tune.max_episodes,
                  "--solver: the last rung's episodes (default: the solver's)")
      ->transform(whole_number(1));
  cmd->add_option("--out", o->out,
                  "parameter file to write (use as --controller NAME@FILE.yaml); required unless --parameters");
  cmd->add_flag("--parameters", o->list, "print the controller's parameters (default, bounds) and exit");
  cmd->add_option("--algorithm", o->tune.global,
                  "NLopt global stage: GN_CRS2_LM, GN_DIRECT_L, GN_ESCH, GN_ISRES, ... or none")
      ->capture_default_str();
  cmd->add_option("--local", o->tune.local,
                  "NLopt local stage from the best point: LN_SBPLX, LN_BOBYQA, LN_NELDERMEAD, ... or none")
      ->capture_default_str();
  cmd->add_option("--max-evals", o->tune.max_evals, "objective evaluations in all (the defaults' included)")
      ->transform(whole_number(1))
      ->capture_default_str();
  cmd->add_option("--max-seconds", o->max_seconds, "wall-clock budget, 0: none (results then depend on speed)")
      ->check(real_number(0))
      ->capture_default_str();
  cmd->add_option("--global-share", o->tune.global_share, "share of the evaluations for the global stage")
      ->check(real_number(0, 1))
      ->capture_default_str();
  cmd->add_option("--seed", o->tune.seed, "NLopt seed")->transform(whole_number(0))->capture_default_str();
  cmd->add_option("--threads", o->tune.threads, "threads per evaluation (0: all cores); results do not depend on it")
      ->transform(thread_count());
  cmd->add_option("--train-scenarios", o->tune.train_scenarios, "use the first N training scenarios (0: all)")
      ->transform(whole_number(0));
  cmd->add_option("--fixed", o->tune.fixed, "parameters held at their defaults (repeatable)");
  cmd->add_option("--grid", o->grid,
                  "a grid search instead of NLopt: NAME=V1,V2,... (repeatable; every combination is evaluated, e.g. "
                  "--grid horizon=10,20,40 --grid block=5,10 for an mpc controller)");
  cmd->add_flag("!--no-test", o->test, "skip the untuned-vs-tuned evaluation on the test set");
  cmd->add_flag("--quiet", o->quiet, "no progress bar");
  cmd->callback([&ctx, o] {
    if (!o->solver.type.empty()) {
      o->solver.tune.seed = o->tune.seed;
      o->solver.tune.threads = o->tune.threads;
      if (o->tune.train_scenarios > 0) o->solver.tune.train_scenarios = o->tune.train_scenarios;
      return tune_solver(ctx, o->problem, o->solver, o->out, o->quiet);
    }
    if (o->controller.empty()) throw Error("mdp tune: --controller NAME or --solver TYPE is required");
    if (mpi::distributed())
      throw Error(
          "mdp tune --controller runs in one process; under mpirun only --solver shares its work (docs/mpi.md)");
    auto p = load_problem(ctx, o->problem);
    check_overrides(*p);
    auto c = p->make_named_controller(o->controller);
    if (o->list) {
      for (const auto& q : c->parameters())
        fmt::print("{:<18} {:>8.4g}  [{}, {}]  {}\n", q.name, q.value, q.min, q.max, q.description);
      return;
    }
    if (o->out.empty()) throw Error("mdp tune: --out FILE.yaml is required");
    auto opts = o->tune;
    opts.grid = grid_points(o->grid);
    if (!opts.grid.empty()) opts.max_evals = static_cast<long>(opts.grid.size()) + 1;
    Progress bar("tune " + o->controller, opts.max_evals, !o->quiet);
    opts.stop = StopCondition(&ctx.stop, o->max_seconds);
    opts.progress = [&](long done, long, double best) { bar.update(done, fmt::format("best {:.6g}", best)); };
    const auto r = optim::tune_controller(*p, *c, o->controller, opts);
    bar.finish(std::string(to_string(r.status)));
    optim::write_tuned_file(o->out, r, opts);
    write_tune_report_inputs(ctx, o->out, o->controller, r);
    fmt::print("{}: {} evaluations in {:.1f} s (stopped by {}), {} training scenarios\n", o->controller, r.evals,
               r.seconds, to_string(r.status), r.train_scenarios);
    fmt::print("training {} ({}) {:.6g} -> {:.6g}\n", r.figure, p->objective().direction(), r.train_before,
               r.train_after);
    for (std::size_t i = 0; i < r.best.size(); ++i)
      fmt::print("  {:<18} {:>10.4g} -> {:<10.4g} [{}, {}]\n", r.best[i].name, r.defaults[i].value, r.best[i].value,
                 r.best[i].min, r.best[i].max);
    fmt::print("wrote {} and {}\n", o->out, write_report(o->out).string());
    if (o->test) {
      std::vector<EvalSummary> rows;
      rows.push_back(evaluate(*p, *c, o->controller, p->test_scenarios(), o->tune.threads));
      c->set_parameters(r.best.values());
      rows.push_back(evaluate(*p, *c, o->controller + "@tuned", p->test_scenarios(), o->tune.threads));
      fmt::print("test set ({} scenarios; mean ± 95 % CI):\n{}", p->test_scenarios().size(), report_table(*p, rows));
    }
  });
}

}  // namespace mdp::app
