// Stage 1 of `mdp compare`: decide and check everything before anything runs, so a bad option,
// override or problem file fails in seconds, not after an hour of training.
#include <algorithm>
#include <map>

#include <fmt/format.h>

#include "compare_stages.hpp"
#include "mdp/io.hpp"
#include "mdp/optim/learner_tune.hpp"
#include "mdp/parallel.hpp"
#include "mdp/registry.hpp"

namespace mdp::app {
namespace {

bool has_set(const std::vector<std::string>& sets, const std::string& key) {
  for (const auto& s : sets)
    if (s.rfind(key + "=", 0) == 0) return true;
  return false;
}

/// The episodes the problem's solver section asks for (-1 when it does not say), read through a
/// const view of the resolved configuration (a non-const YAML::Node lookup would write into it).
long solver_episodes(const Problem& p) {
  const YAML::Node& resolved = p.config().resolved;
  const YAML::Node solver = resolved["solver"];
  if (!solver.IsDefined() || !solver.IsMap()) return -1;
  const YAML::Node episodes = solver["episodes"];  // (undefined for a solver without that key)
  return episodes.IsDefined() && episodes.IsScalar() ? episodes.as<long>() : -1;
}

/// --solver-set NAME:key=value, grouped by solver.
std::map<std::string, std::vector<std::string>> solver_sets(const CompareOptions& o) {
  std::map<std::string, std::vector<std::string>> out;
  for (const auto& a : o.solver_sets) {
    const auto colon = a.find(':');
    if (colon == std::string::npos || colon == 0 || a.find('=', colon) == std::string::npos)
      throw Error(fmt::format("--solver-set {}: expected SOLVER:key.path=value", a));
    const auto name = a.substr(0, colon);
    const bool listed = std::any_of(o.solvers.begin(), o.solvers.end(),
                                    [&](const std::string& e) { return e == name || e.rfind(name + "=", 0) == 0; });
    if (!listed) throw Error(fmt::format("--solver-set {}: '{}' is not listed in --solvers", a, name));
    if (name == "nlopt-tune" || name == "dynamic-programming")
      throw Error(fmt::format("--solver-set {}: only learning solvers take settings here", a));
    out[name].push_back(a.substr(colon + 1));
  }
  return out;
}

LearnerEntry make_learner(const std::string& name, std::shared_ptr<const Problem> p, const std::filesystem::path& dir,
                          int seeds) {
  LearnerEntry l;
  l.name = name;
  l.problem = std::move(p);
  l.schedule = l.problem->make_solver()->schedule();
  for (int k = 0; k < seeds; ++k) l.dirs.push_back(dir / fmt::format("seed{}", k + 1));
  return l;
}

std::string registered_solvers(const Problem& p) {
  std::string known;
  const auto catalogue = p.registry().catalogue();  // (a named copy: iterating a temporary's member dangles)
  for (const auto& [n, d] : catalogue.at("solver")) known += (known.empty() ? "" : ", ") + n;
  return known;
}

/// A --solvers entry: TYPE, or NAME=TYPE (a named variant of a learning solver, so one type can be
/// benchmarked under several settings, each given by --solver-set NAME:key=value).
struct SolverEntry {
  std::string name, type;
};
SolverEntry parse_solver_entry(const std::string& a) {
  const auto eq = a.find('=');
  if (eq == std::string::npos) return {a, a};
  SolverEntry e{a.substr(0, eq), a.substr(eq + 1)};
  if (e.name.empty() || e.type.empty()) throw Error(fmt::format("--solvers {}: expected TYPE or NAME=TYPE", a));
  if (e.name == "rl" || e.name.find_first_of("@:/ ") != std::string::npos || e.name.find("-seed") != std::string::npos)
    throw Error(
        fmt::format("--solvers {}: '{}' cannot name a row (not rl, no '@', ':', '/', ' ' or '-seed')", a, e.name));
  if (e.type == "nlopt-tune" || e.type == "dynamic-programming")
    throw Error(fmt::format("--solvers {}: only a learning solver takes a NAME=", a));
  return e;
}

/// The solver benchmark (--solvers): each entry checked, each other learning solver planned as a
/// learner with the same solver section (episodes, step sizes, tiles, ...) and another type.
void plan_bench(Context& ctx, ComparePlan& plan) {
  const auto& o = plan.options;
  const auto& P = *plan.problem;
  auto per_solver = solver_sets(o);
  for (const auto& entry : o.solvers) {
    const auto [name, type] = parse_solver_entry(entry);
    for (const auto& b : plan.bench)
      if (b.name == name) throw Error(fmt::format("--solvers: '{}' is listed twice", name));
    BenchItem b{name, BenchItem::Kind::learning, 0};
    if (name == "nlopt-tune") {
      if (!o.tune) throw Error("--solvers nlopt-tune: needs the tuned baselines (drop --no-tune)");
      b.kind = BenchItem::Kind::tuning;
    } else if (name == "dynamic-programming") {
      if (!o.optimal || !P.registry().has_solver(name))
        throw Error("--solvers dynamic-programming: needs the oracle (drop --no-optimal)");
      b.kind = BenchItem::Kind::oracle;
    } else if (!P.registry().has_solver(type)) {
      throw Error(fmt::format("--solvers {}: unknown solver (registered: {})", entry, registered_solvers(P)));
    } else if (type == P.solver_type() && !per_solver.count(name)) {
      auto l = plan.learners.front();  // the problem's own solver: `rl`'s trainings serve
      l.name = name;
      l.trains = false;
      b.learner = plan.learners.size();
      plan.learners.push_back(std::move(l));
    } else {
      auto s2 = plan.sets;
      put_set(s2, "solver.type=" + type);
      for (const auto& a : per_solver[name]) put_set(s2, a);  // what this learner reads differently
      b.learner = plan.learners.size();
      plan.learners.push_back(
          make_learner(name, load_checked(ctx, o.problem_file, s2), o.out / "solvers" / name, o.seeds));
    }
    plan.bench.push_back(std::move(b));
  }
}

/// --include FILE[:ROW,ROW...].
std::vector<ImportEntry> plan_imports(const CompareOptions& o) {
  std::vector<ImportEntry> out;
  for (const auto& a : o.includes) {
    ImportEntry e;
    const auto colon = a.rfind(':');
    const bool has_rows = colon != std::string::npos && a.find(".json", colon) == std::string::npos;
    e.results = has_rows ? a.substr(0, colon) : a;
    if (has_rows) {
      std::string row;
      for (char c : a.substr(colon + 1) + ",")
        if (c != ',') {
          row += c;
        } else if (!row.empty()) {
          e.rows.push_back(row);
          row.clear();
        }
      if (e.rows.empty()) throw Error(fmt::format("--include {}: no row names after ':'", a));
    }
    if (!std::filesystem::is_regular_file(e.results))
      throw Error(fmt::format("--include {}: no file {}", a, e.results.string()));
    out.push_back(std::move(e));
  }
  return out;
}

/// The learner's search (rows rl@tuned): rungs up to a quarter of the training episodes (about one
/// training's cost in all, docs/tuning.md), or the --quick budgets; the trainings use every episode.
void plan_learner_tuning(ComparePlan& plan) {
  const auto& o = plan.options;
  LearnerTuning t;
  t.file = o.out / "tuned" / "rl.yaml";
  t.cost_file = o.out / "tuned" / "rl.cost.json";
  auto& so = t.options;
  so.seed = 1;
  so.threads = std::max(1, plan.threads / 2);  // (in the pool, beside its other jobs)
  const long episodes = solver_episodes(*plan.problem);
  const auto& declared = plan.experiment.learners;
  so.first_rung = o.quick ? declared.quick_first_rung : declared.first_rung;
  so.rungs = o.quick ? declared.quick_rungs : declared.rungs;
  if (o.quick) so.train_scenarios = 20;
  so.max_episodes = o.tune_episodes > 0 ? o.tune_episodes : (o.quick || episodes < 4 ? episodes : episodes / 4);
  if (so.max_episodes <= 0)
    throw Error(fmt::format("{}: solver.episodes is needed to size the learner's tuning", o.problem_file));
  try {
    optim::rung_episodes(so.max_episodes, so);
  } catch (const Error& e) {
    throw Error(fmt::format("--tune-episodes {}: {}", so.max_episodes, e.what()));
  }
  plan.learner_tuning = t;
  LearnerEntry l;
  l.name = "rl@tuned";
  l.source = LearnerEntry::Source::tuned;
  for (int k = 0; k < o.seeds; ++k) l.dirs.push_back(o.out / "rl-tuned" / fmt::format("seed{}", k + 1));
  plan.learners.push_back(std::move(l));
  plan.parity = o.parity;
}

/// --mpc-grid's "H:B" pairs as tuning points. The default keeps one or two decisions per look-ahead:
/// an exact search visits (actions)^(H/B) sequences, 3,600 for 60 actions at two.
std::vector<optim::GridPoint> mpc_grid(const CompareOptions& o) {
  const std::vector<std::string> fallback = o.quick
                                                ? std::vector<std::string>{"20:20", "30:30", "40:40"}
                                                : std::vector<std::string>{"20:10", "30:15", "40:20", "60:30", "30:30"};
  std::vector<optim::GridPoint> out;
  for (const auto& pair : o.mpc_grid.empty() ? fallback : o.mpc_grid) {
    const auto colon = pair.find(':');
    std::size_t used_h = 0, used_b = 0;
    long h = 0, b = 0;
    try {
      h = std::stol(pair.substr(0, colon), &used_h);
      b = colon == std::string::npos ? 0 : std::stol(pair.substr(colon + 1), &used_b);
    } catch (const std::exception&) {}
    if (colon == std::string::npos || used_h != colon || used_b != pair.size() - colon - 1 || h < 1 || b < 1 || b > h)
      throw Error(fmt::format("--mpc-grid {}: expected HORIZON:BLOCK, whole numbers with 1 <= BLOCK <= HORIZON", pair));
    out.push_back({{"horizon", static_cast<double>(h)}, {"block", static_cast<double>(b)}});
  }
  return out;
}

/// --quick with MPC rows: one held action per plan (block = horizon, about a tenth of the default's
/// compute per decision) unless --set gives the block, so the quick run stays quick.
void quick_mpc_sets(Context& ctx, ComparePlan& plan) {
  const auto& o = plan.options;
  if (!o.quick || (!o.mpc && o.mismatch.empty())) return;
  bool changed = false;
  for (const auto& n : plan.problem->controller_names()) {
    const auto key = fmt::format("controllers.{}.block", n);
    if (!plan.problem->controller_traits(n).model_predictive || has_set(plan.sets, key)) continue;
    const auto params = plan.problem->make_named_controller(n)->parameters();
    const auto h = params.find("horizon");
    if (!h) continue;
    put_set(plan.sets, fmt::format("{}={}", key, std::min(50.0, params.value(*h))));
    changed = true;
  }
  if (changed) plan.problem = load_checked(ctx, o.problem_file, plan.sets);
}

/// The nominal model, then one perturbed plant per test scenario at each --mismatch level.
void plan_plants(ComparePlan& plan) {
  for (double level : plan.options.mismatch) {
    for (const auto& p : plan.plants)
      if (p.mismatch == level) throw Error(fmt::format("--mismatch {}: the level is listed twice", level));
    PlantEntry e;
    e.mismatch = level;
    e.problems = perturbed_test_plants(*plan.problem, level);
    plan.plants.push_back(std::move(e));
  }
}

/// With --mismatch: `rl@randomised`, the problem's learner trained on perturbed plants at the
/// largest level (domain randomisation, solver.plant_variation), same seeds and episodes as rl.
void plan_randomised_learner(Context& ctx, ComparePlan& plan) {
  const auto& o = plan.options;
  if (o.mismatch.empty() || plan.problem->solver_type().empty()) return;
  if (plan.problem->solver_type() == "dynamic-programming") return;
  if (plan.problem->config().consumed.count("solver.plant_variation.level")) {
    fmt::print(stderr,
               "compare: {}'s learner already trains on perturbed plants (solver.plant_variation): rl is "
               "the randomised row\n",
               o.problem_file);
    return;
  }
  auto sets = plan.sets;
  const double level = *std::max_element(o.mismatch.begin(), o.mismatch.end());
  if (!has_set(sets, "solver.plant_variation"))
    put_set(sets, fmt::format("solver.plant_variation={{level: {}, plants: 32}}", level));
  auto p = load_checked(ctx, o.problem_file, sets);
  // (its folder names the level: another --mismatch list trains anew rather than reuse another level's)
  const auto dir = o.out / fmt::format("rl-randomised-{}", level);
  plan.learners.push_back(make_learner("rl@randomised", std::move(p), dir, o.seeds));
}

/// The controller rows: the experiment's declared rows, else every named controller that is not
/// model-predictive; with --mpc the model-predictive ones too; then the reference controllers.
void plan_controller_rows(ComparePlan& plan) {
  const auto& P = *plan.problem;
  const auto& c = plan.experiment.controllers;
  const auto names = P.controller_names();
  const auto known = [&](const std::string& n) { return std::find(names.begin(), names.end(), n) != names.end(); };
  const auto fail = [&](const std::string& where, const std::string& n, const char* what) {
    throw ConfigError(
        fmt::format("{}: '{}' {} (this problem's controllers: {})", where, n, what, fmt::join(names, ", ")));
  };
  for (const auto& n : c.rows.value_or(std::vector<std::string>{})) {
    if (!known(n)) fail(c.rows_where, n, "is not a named controller");
    if (std::count(c.rows->begin(), c.rows->end(), n) > 1) fail(c.rows_where, n, "is listed twice");
  }
  for (const auto& n : names) {
    const bool listed =
        c.rows ? std::count(c.rows->begin(), c.rows->end(), n) > 0 : !P.controller_traits(n).model_predictive;
    if (listed || (plan.mpc && P.controller_traits(n).model_predictive)) plan.controllers.push_back(n);
  }
  for (const auto& r : plan.experiment.references.value_or(std::vector<ExperimentReference>{})) {
    if (r.controller.empty()) continue;
    if (!known(r.controller)) fail(r.where, r.controller, "is not a named controller");
    if (std::count(plan.controllers.begin(), plan.controllers.end(), r.controller) > 0 ||
        std::count(plan.reference_controllers.begin(), plan.reference_controllers.end(), r.controller) > 0)
      fail(r.where, r.controller, "is a row already (a reference row is not also a controller row)");
    plan.reference_controllers.push_back(r.controller);
  }
}

/// Whether the experiment tunes `name` (a row with parameters): all, none or the listed ones.
bool declared_tuned(const ComparePlan& plan, const std::string& name) {
  const auto& c = plan.experiment.controllers;
  if (c.tune == ExperimentControllers::Tune::none) return false;
  if (c.tune == ExperimentControllers::Tune::all) return true;
  return std::count(c.tune_listed.begin(), c.tune_listed.end(), name) > 0;
}

/// A tuning's grid: --mpc-grid for a model-predictive controller, else the experiment's declared
/// grid for it, else (model-predictive) the default horizon:block pairs; empty: NLopt.
std::vector<optim::GridPoint> tuning_grid(const ComparePlan& plan, const std::string& name) {
  const bool mp = plan.problem->controller_traits(name).model_predictive;
  if (mp && !plan.options.mpc_grid.empty()) return mpc_grid(plan.options);
  for (const auto& g : plan.experiment.controllers.grids)
    if (g.controller == name) return plan.options.quick && !g.quick_points.empty() ? g.quick_points : g.points;
  return mp ? mpc_grid(plan.options) : std::vector<optim::GridPoint>{};
}

/// The named controllers that are rows and their tunings (those with parameters the experiment tunes).
void plan_controllers(ComparePlan& plan) {
  const auto& P = *plan.problem;
  const auto& o = plan.options;
  plan_controller_rows(plan);
  const auto& c = plan.experiment.controllers;
  for (const auto& n : c.tune_listed)
    if (std::count(plan.controllers.begin(), plan.controllers.end(), n) == 0 ||
        P.make_named_controller(n)->parameters().empty())
      throw ConfigError(fmt::format("{}: '{}' is not a row with parameters to tune (rows: {})", c.tune_where, n,
                                    fmt::join(plan.controllers, ", ")));
  const auto names = P.controller_names();
  for (const auto& g : c.grids)
    if (std::count(names.begin(), names.end(), g.controller) == 0)
      throw ConfigError(
          fmt::format("{}: '{}' is not a named controller ({})", g.where, g.controller, fmt::join(names, ", ")));
  if (!o.tune) return;
  for (const auto& n : plan.controllers)
    if (declared_tuned(plan, n) && !P.make_named_controller(n)->parameters().empty()) {  // (nothing to tune otherwise)
      plan.tunings.push_back({n, o.out / "tuned" / (n + ".yaml"), o.out / "tuned" / (n + ".cost.json"), {}});
      plan.tunings.back().grid = tuning_grid(plan, n);
      for (const auto& g : c.grids)
        if (g.controller == n) plan.tunings.back().grid_scenarios = g.train_scenarios;
    }
  std::sort(plan.tunings.begin(), plan.tunings.end(),  // the @tuned rows in name order, as they always were
            [](const TuneEntry& a, const TuneEntry& b) { return a.controller < b.controller; });
}

}  // namespace

std::shared_ptr<const Problem> load_checked(Context& ctx, const std::string& file,
                                            const std::vector<std::string>& sets) {
  std::vector<Override> ov;
  for (const auto& s : sets) ov.push_back(parse_override(s));
  auto p = Problem::load(file, ctx.registry, std::move(ov));
  check_overrides(*p);
  return p;
}

std::shared_ptr<const Problem> load_tuned_learner(Context& ctx, const ComparePlan& plan) {
  auto ov = optim::read_tuned_solver(plan.learner_tuning->file);  // (the first override of a key wins)
  for (const auto& s : plan.sets) ov.push_back(parse_override(s));
  return Problem::load(plan.options.problem_file, ctx.registry, std::move(ov));
}

std::string_view to_string(RowKind kind) {
  switch (kind) {
    case RowKind::learned:
      return "learned";
    case RowKind::learned_mean:
      return "learned_mean";
    case RowKind::controller:
      return "controller";
    case RowKind::tuned:
      return "tuned";
    case RowKind::parity:
      return "parity";
    case RowKind::oracle:
      return "oracle";
    case RowKind::imported:
      return "imported";
    case RowKind::reference:
      return "reference";
  }
  return "?";
}

std::string_view to_string(BenchItem::Kind kind) {
  switch (kind) {
    case BenchItem::Kind::learning:
      return "learning";
    case BenchItem::Kind::tuning:
      return "tuning";
    case BenchItem::Kind::oracle:
      return "oracle";
  }
  return "?";
}

ComparePlan make_plan(Context& ctx, const CompareOptions& o) {
  std::filesystem::create_directories(o.out);
  ComparePlan plan;
  plan.options = o;
  plan.experiment = load_experiment(o.problem_file, o.sets);
  auto& sets = plan.options.sets;  // (experiment.* overrides are the experiment's, read above)
  sets.erase(std::remove_if(sets.begin(), sets.end(), [](const auto& s) { return s.rfind("experiment.", 0) == 0; }),
             sets.end());
  apply_experiment(plan);
  plan.sets = sets;
  plan.problem = load_checked(ctx, o.problem_file, plan.sets);
  const long episodes = solver_episodes(*plan.problem);
  // Small budgets: at most 3000 episodes (the file's when fewer); a solver that reads no `episodes`
  // (a plugin's own budget keys) keeps its file's budget.
  if (o.quick && !has_set(plan.sets, "solver.episodes") && episodes > 3000) {
    put_set(plan.sets, "solver.episodes=3000");
    plan.problem = load_checked(ctx, o.problem_file, plan.sets);
  }
  quick_mpc_sets(ctx, plan);
  const auto& P = *plan.problem;
  write_atomic(o.out / "resolved.yaml", P.resolved_yaml());
  plan.threads = o.threads > 0 ? o.threads : hardware_threads();
  plan.tune_evals = plan.options.tune_evals;
  if (!P.solver_type().empty())
    plan.learners.push_back(make_learner("rl", plan.problem, o.out / "rl", plan.options.seeds));
  if (P.solver_type().empty() && (!o.solvers.empty() || !plan.experiment.studies.empty()))
    throw Error(fmt::format("{}: --solvers and experiment.studies need a 'solver' section", o.problem_file));
  plan_bench(ctx, plan);
  const bool tune_learner = o.tune && plan.experiment.learners.tune;
  if (tune_learner && !P.solver_search_space().empty()) plan_learner_tuning(plan);
  if (tune_learner && P.solver_search_space().empty())
    fmt::print(stderr, "compare: {} declares no solver.tune space: no rl@tuned rows (docs/tuning.md)\n",
               o.problem_file);
  plan.mpc = o.mpc || !plan.options.mismatch.empty();
  if (!o.mpc_grid.empty() && !plan.mpc) throw Error("--mpc-grid: needs --mpc (or --mismatch)");
  plan_controllers(plan);
  plan_plants(plan);
  plan_randomised_learner(ctx, plan);
  plan_references(plan);
  check_studies(ctx, plan);
  plan.imports = plan_imports(o);
  if (plan.options.front && !P.report().front)
    throw Error(fmt::format("--front: {} has no report.front section (the key to sweep and the two figures to plot)",
                            o.problem_file));
  return plan;
}

}  // namespace mdp::app
