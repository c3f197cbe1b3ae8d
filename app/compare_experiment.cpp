// The plan stage's reading of the problem's declared experiment (mdp/experiment.hpp): its values
// where no flag overrides them, its references checked against the problem (grid variables, what
// is held constant, the grid's size against its limit) and its studies' keys, all before any run.
#include <algorithm>

#include <fmt/format.h>

#include "compare_stages.hpp"
#include "mdp/registry.hpp"

namespace mdp::app {
namespace {

/// State variables that move under a constant action from test scenario 0 within 50 steps: the
/// default reference's grid when the problem declares none (the others held constant).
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

/// The default reference (a file without `experiment.references`): the registry's default
/// reference solver on every moving variable, 51 points (26 with --quick), hold 10, unless its grid
/// is past the default limit: then no reference row, and one line saying why.
void plan_default_reference(ComparePlan& plan) {
  const auto& P = *plan.problem;
  const bool quick = plan.options.quick;
  const auto type = default_reference_type();
  if (!P.registry().has_solver(type)) {
    plan.no_oracle = fmt::format("no {} solver is registered", type);
    return;
  }
  ExperimentReference r;
  r.type = type;
  r.hold = 10;
  for (const auto& v : moving_variables(P)) r.grid.emplace_back(v, 51);
  if (r.grid.empty()) {
    plan.no_oracle = "no state variable moves under the initial action: no grid for a reference";
    return;
  }
  std::vector<std::string> axes;
  for (const auto& [v, n] : r.grid_for(quick)) axes.push_back(fmt::format("{}×{}", v, n));
  const double cells = r.point_actions(quick, P.actions().size());
  const double budget = quick ? r.quick_point_actions_limit : r.point_actions_limit;
  if (cells > budget) {
    plan.no_oracle = fmt::format(
        "the {} oracle's grid ({}, × {} actions = {:.3g} point-actions per stage) is past compare's budget for a "
        "reference ({:.0e}{})",
        type, fmt::join(axes, " × "), P.actions().size(), cells, budget, quick ? " with --quick" : "");
    fmt::print(stderr, "compare: no optimal row: {}\n", plan.no_oracle);
    return;
  }
  plan.oracle = OracleSpec{r.section(quick), fmt::format("{}", fmt::join(axes, ", "))};
  (void)P.registry().make_solver(P, plan.oracle->node());  // its options checked now, before any training
}

bool gridded(const ExperimentReference& r, const std::string& v) {
  return std::any_of(r.grid.begin(), r.grid.end(), [&](const auto& a) { return a.first == v; });
}

/// A declared solver reference: its type registered, each state variable either gridded or declared
/// constant (never both), its grid within its declared limit, its section accepted by its solver.
OracleSpec checked_reference(const Problem& P, const ExperimentReference& r, bool quick) {
  if (!P.registry().has_solver(r.type))
    throw ConfigError(fmt::format("{}: type: no solver '{}' is registered", r.where, r.type));
  for (const auto& [v, n] : r.grid)
    if (!P.state_space().find(v))
      throw ConfigError(fmt::format("{}: '{}' is not a state variable (state: {})", r.grid_where, v,
                                    fmt::join(P.state_space().names(), ", ")));
  for (const auto& v : r.constant)
    if (!P.state_space().find(v) || gridded(r, v))
      throw ConfigError(fmt::format("{}: constant: '{}' is {}", r.where, v,
                                    gridded(r, v) ? "gridded already" : "not a state variable"));
  for (const auto& v : P.state_space().names())
    if (!gridded(r, v) && std::find(r.constant.begin(), r.constant.end(), v) == r.constant.end())
      throw ConfigError(
          fmt::format("{}: '{}' is neither gridded nor declared constant over an episode (grid: or constant: [{}])",
                      r.where, v, v));
  std::vector<std::string> axes;
  for (const auto& [v, n] : r.grid_for(quick)) axes.push_back(fmt::format("{}×{}", v, n));
  const double cells = r.point_actions(quick, P.actions().size());
  const double limit = quick ? r.quick_point_actions_limit : r.point_actions_limit;
  if (cells > limit)
    throw ConfigError(
        fmt::format("{}: the reference's grid ({} × {} actions = {:.3g} point-actions per stage) is past "
                    "its limit ({:.3g}, limit.{}: fewer points, or a larger limit)",
                    quick && !r.quick_grid.empty() ? r.quick_grid_where : r.grid_where, fmt::join(axes, " × "),
                    P.actions().size(), cells, limit, quick ? "quick_point_actions" : "point_actions"));
  OracleSpec o{r.section(quick), fmt::format("{}", fmt::join(axes, ", "))};
  try {
    (void)P.registry().make_solver(P, o.node());
  } catch (const Error& e) {
    throw ConfigError(fmt::format("{}: {}", r.where, e.what()));
  }
  return o;
}

}  // namespace

void apply_experiment(ComparePlan& plan) {
  auto& o = plan.options;
  auto& e = plan.experiment;
  if (!o.was_given("--seeds")) o.seeds = e.learners.seeds;
  if (!o.was_given("--tune-evals"))
    o.tune_evals = o.quick ? e.controllers.quick_evaluations : e.controllers.evaluations;
  if (!o.was_given("--tune-episodes")) o.tune_episodes = e.learners.max_episodes;
  if (!o.was_given("--parity")) o.parity = e.parity.rows;
  if (!o.was_given("--parity-budget")) o.parity_budget = e.parity.budget;
  if (!o.was_given("--mismatch")) o.mismatch = e.mismatch;
  if (e.front) o.front = true;
  if (!o.alpha) e.studies.clear();                                    // --no-alpha: no studies
  if (!o.optimal) e.references = std::vector<ExperimentReference>{};  // --no-optimal: no references
}

void plan_references(ComparePlan& plan) {
  const auto& P = *plan.problem;
  const auto& e = plan.experiment;
  if (!e.references) return plan_default_reference(plan);
  const ExperimentReference* solver = nullptr;
  for (const auto& r : *e.references) {
    if (!r.controller.empty()) continue;  // (a named controller: a row, planned with the controllers)
    if (solver)
      throw ConfigError(fmt::format("{}: a second solver reference (its row is `optimal`: give one)", r.where));
    solver = &r;
  }
  if (solver) plan.oracle = checked_reference(P, *solver, plan.options.quick);
}

void check_studies(Context& ctx, const ComparePlan& plan) {
  for (const auto& s : plan.experiment.studies)
    for (const auto& v : s.values) {
      auto sets = plan.options.sets;
      put_set(sets, fmt::format("{}={}", s.key, v));
      try {
        (void)load_checked(ctx, plan.options.problem_file, sets);
      } catch (const Error& e) {
        throw ConfigError(
            fmt::format("{}: study '{}': {} = {} is refused: {}", s.key_where, s.name, s.key, v, e.what()));
      }
    }
}

}  // namespace mdp::app
