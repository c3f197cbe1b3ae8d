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

/// Loads the problem with `sets` and checks every override named a key the problem read.
std::shared_ptr<const Problem> load_checked(Context& ctx, const std::string& file,
                                            const std::vector<std::string>& sets) {
  std::vector<Override> ov;
  for (const auto& s : sets) ov.push_back(parse_override(s));
  auto p = Problem::load(file, ctx.registry, std::move(ov));
  if (p->solver_type().empty()) throw Error(fmt::format("{}: compare needs a 'solver' section to train RL", file));
  check_overrides(*p);
  return p;
}

/// The episodes the problem's solver section asks for (-1 when it does not say), read through a
/// const view of the resolved configuration (a non-const YAML::Node lookup would write into it).
long solver_episodes(const Problem& p) {
  const YAML::Node& resolved = p.config().resolved;
  const YAML::Node solver = resolved["solver"];
  if (!solver.IsMap()) return -1;
  const YAML::Node episodes = solver["episodes"];  // (undefined for a solver without that key)
  return episodes.IsDefined() && episodes.IsScalar() ? episodes.as<long>() : -1;
}

/// State variables that move under a constant action (the ones a DP grid must cover); the rest
/// (e.g. ambient temperature) are constant over an episode.
std::vector<std::string> moving_variables(const Problem& p) {
  auto ep = p.make_episode();
  const auto& x0 = p.test_scenarios().front();
  p.reset(ep, x0);
  const std::size_t n = p.state_space().size();  // a scenario may carry signal draws after the state
  std::vector<bool> moved(n, false);
  for (int t = 0; t < std::min(p.horizon(), 50) && !ep.terminated; ++t) {
    p.step(ep, p.initial_action_index());
    for (std::size_t i = 0; i < n; ++i)
      if (ep.x[i] != x0[i]) moved[i] = true;
  }
  std::vector<std::string> out;
  for (std::size_t i = 0; i < n; ++i)
    if (moved[i]) out.push_back(p.state_space()[i].name);
  return out;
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
  if (o.quick) {
    so.first_rung = 9;
    so.rungs = 3;
    so.train_scenarios = 20;
  }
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
/// an exact search visits (actions)^(H/B) sequences, 3,600 for the cabin's 60 actions at two.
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

/// The named controllers that are rows (an `mpc` one only with --mpc), and their tunings.
void plan_controllers(ComparePlan& plan) {
  const auto& P = *plan.problem;
  const auto& o = plan.options;
  for (const auto& n : P.controller_names())
    if (plan.mpc || !P.controller_traits(n).model_predictive) plan.controllers.push_back(n);
  if (!o.tune) return;
  const auto grid = plan.mpc ? mpc_grid(o) : std::vector<optim::GridPoint>{};
  for (const auto& n : plan.controllers)
    if (!P.make_named_controller(n)->parameters().empty()) {  // (nothing to tune otherwise)
      plan.tunings.push_back({n, o.out / "tuned" / (n + ".yaml"), o.out / "tuned" / (n + ".cost.json"), {}});
      if (P.controller_traits(n).model_predictive) plan.tunings.back().grid = grid;
    }
  std::sort(plan.tunings.begin(), plan.tunings.end(),  // the @tuned rows in name order, as they always were
            [](const TuneEntry& a, const TuneEntry& b) { return a.controller < b.controller; });
}

/// The DP oracle on every moving variable (26 points each with --quick, else 51), unless its grid
/// times the actions is past what a compare should spend on a reference: then a stated reason.
void plan_oracle(ComparePlan& plan) {
  const auto& P = *plan.problem;
  const auto& o = plan.options;
  if (!o.optimal) return;
  if (!P.registry().has_solver("dynamic-programming")) {
    plan.no_oracle = "no dynamic-programming solver is registered";
    return;
  }
  const int points = o.quick ? 26 : 51;
  double cells = static_cast<double>(P.actions().size());
  std::vector<std::string> axes, grid;
  for (const auto& v : moving_variables(P)) {
    grid.push_back(fmt::format("{}: {}", v, points));
    cells *= static_cast<double>(points);
    axes.push_back(fmt::format("{}×{}", v, points));
  }
  const double budget = o.quick ? 2e5 : 2e6;  // the paper cabin's: 4.1e4 quick, 1.6e5 full
  if (cells > budget) {
    plan.no_oracle = fmt::format(
        "the dynamic-programming oracle's grid ({}, × {} actions = {:.3g} point-actions per stage) is past compare's "
        "budget for a reference ({:.0e}{})",
        fmt::join(axes, " × "), P.actions().size(), cells, budget, o.quick ? " with --quick" : "");
    fmt::print(stderr, "compare: no optimal row: {}\n", plan.no_oracle);
    return;
  }
  plan.oracle = OracleSpec{fmt::format("{{type: dynamic-programming, hold: 10, grid: {{{}}}}}", fmt::join(grid, ", ")),
                           fmt::format("{}", fmt::join(axes, ", "))};
  (void)P.registry().make_solver(P, plan.oracle->node());  // its options checked now, before any training
}

}  // namespace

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
  plan.sets = o.sets;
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
  plan.tune_evals = o.tune_evals > 0 ? o.tune_evals : (o.quick ? 12 : 120);
  plan.learners.push_back(make_learner("rl", plan.problem, o.out / "rl", o.seeds));
  plan_bench(ctx, plan);
  if (o.tune && !P.solver_search_space().empty()) plan_learner_tuning(plan);
  if (o.tune && P.solver_search_space().empty())
    fmt::print(stderr, "compare: {} declares no solver.tune space: no rl@tuned rows (docs/tuning.md)\n",
               o.problem_file);
  plan.mpc = o.mpc || !o.mismatch.empty();
  if (!o.mpc_grid.empty() && !plan.mpc) throw Error("--mpc-grid: needs --mpc (or --mismatch)");
  plan_controllers(plan);
  plan_plants(plan);
  plan_randomised_learner(ctx, plan);
  plan_oracle(plan);
  plan.imports = plan_imports(o);
  if (o.front && !P.report().front)
    throw Error(fmt::format("--front: {} has no report.front section (the key to sweep and the two figures to plot)",
                            o.problem_file));
  return plan;
}

}  // namespace mdp::app
