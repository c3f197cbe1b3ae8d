#include "mdp/optim/tune.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <optional>

#include <fmt/format.h>
#include <nlopt.h>

#include "mdp/controller_spec.hpp"
#include "mdp/evaluate.hpp"

namespace mdp::optim {
namespace {

using Clock = std::chrono::steady_clock;

bool derivative_free(const std::string& n, const char* prefix) {
  // MLSL and AUGLAG need a sub-optimiser; we run the two stages ourselves instead.
  return n.rfind(prefix, 0) == 0 && n.find("MLSL") == std::string::npos && n.find("AUGLAG") == std::string::npos;
}

nlopt_algorithm parse_algorithm(const std::string& name, const char* prefix, const char* what) {
  const nlopt_algorithm a = nlopt_algorithm_from_string(name.c_str());
  if (static_cast<int>(a) < 0 || !derivative_free(name, prefix)) {
    std::vector<std::string> ok;
    for (const auto& n : algorithm_names())
      if (n.rfind(prefix, 0) == 0) ok.push_back(n);
    throw Error(fmt::format("{} algorithm '{}' is not a derivative-free NLopt algorithm (use one of: {}, none)", what,
                            name, fmt::join(ok, ", ")));
  }
  return a;
}

/// One tuning run: the objective and the best point seen.
struct Run {
  Run(const Problem& p, std::unique_ptr<Controller> c, std::string n, const TuneOptions& o)
      : problem(p), proto(std::move(c)), name(std::move(n)), opt(o), start(Clock::now()) {}
  const Problem& problem;
  std::unique_ptr<Controller> proto;
  std::string name;
  const TuneOptions& opt;
  std::vector<std::vector<double>> scenarios;
  std::vector<std::size_t> free;  ///< indices of tuned parameters
  std::vector<double> values;     ///< full parameter vector being evaluated
  std::vector<double> lo, hi;     ///< bounds of the free parameters
  std::vector<bool> integer;
  Clock::time_point start;
  long evals = 0, env_steps = 0;
  double best = -std::numeric_limits<double>::infinity();
  std::vector<double> best_values, best_unit;
  std::exception_ptr error;
  std::optional<SolveStatus> stopped;  ///< set when a budget or the stop condition ended a stage
  bool stage_budget_spent = false;
  nlopt_opt current = nullptr;

  double seconds() const { return std::chrono::duration<double>(Clock::now() - start).count(); }
  bool out_of_budget() {
    if (opt.stop.interrupted())
      stopped = SolveStatus::interrupted;
    else if (evals >= opt.max_evals)
      stopped = SolveStatus::evaluation_budget;
    else if (opt.stop.timed_out())
      stopped = SolveStatus::time_budget;
    else
      return false;
    return true;
  }

  /// The problem's objective over the training scenarios at unit-cube point u (free parameters
  /// only), oriented so that NLopt maximises it (Objective::score).
  double eval(const double* u) {
    for (std::size_t k = 0; k < free.size(); ++k) {
      double v = lo[k] + std::min(1.0, std::max(0.0, u[k])) * (hi[k] - lo[k]);
      if (integer[k]) v = std::round(v);
      values[free[k]] = v;
    }
    return eval_values(u);
  }

  /// The same at the full parameter vector `values` (u: its unit-cube point, for the best seen).
  double eval_values(const double* u) {
    proto->set_parameters(values);
    const auto s = evaluate(problem, *proto, name, scenarios, opt.threads);
    ++evals;
    const std::size_t steps = s.index("steps");
    for (const auto& sc : s.scenarios) env_steps += static_cast<long>(sc.values[steps]);
    const auto& objective = problem.objective();
    const double f = objective.score(s.at(objective.figure).mean);
    if (f > best) {  // strict: ties keep the earlier point (the defaults first)
      best = f;
      best_values = proto->parameters().values();
      best_unit.assign(u, u + free.size());
    }
    if (opt.progress) opt.progress(evals, opt.max_evals, objective.score(best));
    return f;
  }

  static double objective(unsigned, const double* u, double*, void* data) {
    auto& r = *static_cast<Run*>(data);
    if (r.out_of_budget()) {
      nlopt_force_stop(r.current);
      return -HUGE_VAL;
    }
    try {
      return r.eval(u);
    } catch (...) {
      r.error = std::current_exception();
      nlopt_force_stop(r.current);
      return -HUGE_VAL;
    }
  }

  /// Runs one NLopt stage from the best point with at most `budget` evaluations.
  void stage(nlopt_algorithm algo, long budget, bool local) {
    if (budget <= 0 || free.empty() || out_of_budget()) return;
    stopped.reset();
    stage_budget_spent = false;
    const unsigned n = static_cast<unsigned>(free.size());
    nlopt_opt o = nlopt_create(algo, n);
    if (!o) throw Error("NLopt: cannot create the optimiser");
    current = o;
    std::vector<double> zero(n, 0.0), one(n, 1.0), x = best_unit;
    nlopt_set_lower_bounds(o, zero.data());
    nlopt_set_upper_bounds(o, one.data());
    nlopt_set_max_objective(o, &Run::objective, this);
    nlopt_set_maxeval(o, static_cast<int>(std::min<long>(budget, opt.max_evals - evals)));
    if (opt.stop.has_deadline()) nlopt_set_maxtime(o, std::max(1e-3, opt.stop.seconds_left()));
    if (!local && budget < 30L * (n + 1)) {
      // Population methods default to 10-20 (n + 1) members, more than a small budget can even
      // draw once (CRS2 would be pure random search): use a third of the stage's budget.
      nlopt_set_population(o, static_cast<unsigned>(std::max<long>(n + 2, budget / 3)));
    }
    if (local) {
      // The objective is piecewise constant (outputs snap to the action set): small steps see flat
      // plateaus, so start with a step of a tenth of each range and stop when steps shrink to 1e-4.
      std::vector<double> step(n, opt.local_step);
      nlopt_set_initial_step(o, step.data());
      nlopt_set_xtol_abs1(o, 1e-4);
    }
    nlopt_srand(opt.seed);  // thread-local generator, seeded in the thread that runs the stage
    double f = 0;
    const nlopt_result res = nlopt_optimize(o, x.data(), &f);
    nlopt_destroy(o);
    current = nullptr;
    if (error) std::rethrow_exception(error);
    if (res < 0 && res != NLOPT_FORCED_STOP && res != NLOPT_ROUNDOFF_LIMITED)
      throw Error(fmt::format("NLopt {} failed: {}", nlopt_algorithm_to_string(algo), nlopt_result_to_string(res)));
    if (!stopped) {
      if (res == NLOPT_MAXEVAL_REACHED && evals < opt.max_evals)
        stage_budget_spent = true;  // the next stage may go on
      else if (res == NLOPT_MAXEVAL_REACHED)
        stopped = SolveStatus::evaluation_budget;
      else if (res == NLOPT_MAXTIME_REACHED)
        stopped = SolveStatus::time_budget;
      else
        stopped = SolveStatus::converged;
    }
  }
};

/// Evaluates every grid point in order (within the evaluation budget and the stop condition).
void grid_search(Run& r, const ParameterSet& params, const std::string& name) {
  const auto start = r.values;
  for (const auto& point : r.opt.grid) {
    if (r.out_of_budget()) return;
    r.values = start;
    for (const auto& [key, v] : point) {
      const auto i = params.find(key);
      if (!i)
        throw Error(fmt::format("tuning {}: the grid names '{}', which is not a parameter (parameters: {})", name, key,
                                fmt::join(params.names(), ", ")));
      if (!params[*i].contains(v))
        throw Error(fmt::format("tuning {}: grid value {} = {} is outside its range ({})", name, key, v,
                                params[*i].describe_range()));
      r.values[*i] = v;
    }
    std::vector<double> u(r.free.size(), 0.0);
    r.eval_values(u.data());
  }
  r.stopped = SolveStatus::converged;  // (every point seen)
}

/// The result of a finished run: the best point seen, applied, and the costs.
TuneResult finish(Run& r, TuneResult& out) {
  r.proto->set_parameters(r.best_values);
  out.best = r.proto->parameters();
  out.train_after = r.problem.objective().score(r.best);  // (score is its own inverse: the figure's value)
  out.evals = r.evals;
  out.env_steps = r.env_steps;
  out.seconds = r.seconds();
  out.status = *r.stopped;
  return out;
}

}  // namespace

std::vector<std::string> algorithm_names() {
  std::vector<std::string> out;
  for (int a = 0; a < NLOPT_NUM_ALGORITHMS; ++a) {
    const char* s = nlopt_algorithm_to_string(static_cast<nlopt_algorithm>(a));
    if (!s) continue;
    const std::string n(s);
    if (derivative_free(n, "GN_") || derivative_free(n, "LN_")) out.push_back(n);
  }
  return out;
}

TuneResult tune_controller(const Problem& problem, const std::string& name, const TuneOptions& options) {
  auto c = problem.make_named_controller(name);
  return tune_controller(problem, *c, name, options);
}

TuneResult tune_controller(const Problem& problem, const Controller& prototype, const std::string& name,
                           const TuneOptions& options) {
  if (options.max_evals < 1) throw Error(fmt::format("tuning {}: the evaluation budget must be at least 1", name));
  if (!(options.global_share >= 0 && options.global_share <= 1))
    throw Error(fmt::format("tuning {}: global_share must be in [0, 1]", name));
  if (!(options.local_step > 0 && options.local_step <= 1))
    throw Error(fmt::format("tuning {}: local_step must be in (0, 1]", name));
  const bool use_global = options.global != "none", use_local = options.local != "none";
  const nlopt_algorithm g = use_global ? parse_algorithm(options.global, "GN_", "global") : NLOPT_GN_DIRECT_L;
  const nlopt_algorithm l = use_local ? parse_algorithm(options.local, "LN_", "local") : NLOPT_LN_SBPLX;

  Run r(problem, prototype.clone(), name, options);
  const auto params = r.proto->parameters();
  if (params.empty()) throw Error(fmt::format("controller '{}' has no tunable parameters", name));
  for (const auto& f : options.fixed)
    if (!params.find(f)) {
      std::vector<std::string> names;
      for (const auto& p : params) names.push_back(p.name);
      throw Error(
          fmt::format("tuning {}: no parameter '{}' to hold fixed (parameters: {})", name, f, fmt::join(names, ", ")));
    }
  r.values = params.values();
  for (std::size_t i = 0; i < params.size(); ++i) {
    const auto& p = params[i];
    if (std::find(options.fixed.begin(), options.fixed.end(), p.name) != options.fixed.end() || !(p.min < p.max))
      continue;
    r.free.push_back(i);
    r.lo.push_back(p.min);
    r.hi.push_back(p.max);
    r.integer.push_back(p.integer);
  }
  const auto& train = problem.train_scenarios();
  const std::size_t n =
      options.train_scenarios > 0 ? std::min<std::size_t>(train.size(), options.train_scenarios) : train.size();
  r.scenarios.assign(train.begin(), train.begin() + static_cast<std::ptrdiff_t>(n));

  // The defaults first: the result can only be as good or better on the training set.
  std::vector<double> u0(r.free.size());
  for (std::size_t k = 0; k < r.free.size(); ++k) u0[k] = (r.values[r.free[k]] - r.lo[k]) / (r.hi[k] - r.lo[k]);
  r.eval(u0.data());
  TuneResult out;
  out.controller = name;
  out.defaults = params;
  out.train_scenarios = static_cast<long>(n);
  out.figure = problem.objective().figure;
  out.train_before = problem.objective().score(r.best);

  if (!options.grid.empty()) {
    grid_search(r, params, name);
    return finish(r, out);
  }
  const long rest = options.max_evals - 1;
  const long g_budget = !use_global  ? 0
                        : !use_local ? rest
                                     : static_cast<long>(std::floor(options.global_share * rest));
  if (r.free.empty())
    r.stopped = SolveStatus::nothing_to_do;
  else if (rest == 0)
    r.stopped = SolveStatus::evaluation_budget;
  r.stage(g, g_budget, false);
  if (use_local) r.stage(l, options.max_evals - r.evals, true);
  if (!r.stopped) r.stopped = r.evals >= options.max_evals ? SolveStatus::evaluation_budget : SolveStatus::converged;
  return finish(r, out);
}

void write_tuned_file(const std::filesystem::path& file, const TuneResult& r, const TuneOptions& o) {
  const auto method = o.grid.empty() ? fmt::format("NLopt {} then {}, seed {}", o.global, o.local, o.seed)
                                     : fmt::format("a grid of {} points", o.grid.size());
  const auto comment = fmt::format(
      "tuned by {}, {} evaluations (stopped by {}); {} on {} training scenarios "
      "{:.9g} -> {:.9g}",
      method, r.evals, to_string(r.status), r.figure, r.train_scenarios, r.train_before, r.train_after);
  write_parameter_file(file, r.controller, r.best, comment);
}

}  // namespace mdp::optim
