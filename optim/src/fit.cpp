// Model calibration by weighted least squares (fit.hpp).
#include "mdp/optim/fit.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>

#include <fmt/format.h>
#include <nlopt.h>
#include <Eigen/Dense>

#include "mdp/parallel.hpp"
#include "mdp/resolved_value.hpp"
#include "mdp/rng.hpp"

namespace mdp::optim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
/// The score of a simulation that diverged or could not be built: worse than any real fit, finite
/// so that the local searches' models stay finite.
constexpr double kWorst = 1e100;

/// One search coordinate: a parameter within its bounds, searched on [0, 1] in its scale.
struct Coord {
  std::string key, log;
  bool log_scale = false;
  double min = 0, max = 1;
  double lo() const { return log_scale ? std::log(min) : min; }  ///< bounds in its scale
  double hi() const { return log_scale ? std::log(max) : max; }
  double natural(double scaled) const { return log_scale ? std::exp(scaled) : scaled; }
  double scaled(double natural) const { return log_scale ? std::log(natural) : natural; }
  double from_unit(double u) const { return natural(lo() + u * (hi() - lo())); }
  double to_unit(double v) const { return (scaled(v) - lo()) / (hi() - lo()); }
};

Coord coord_of(const SearchDim& d, std::string key, std::string log) {
  return {std::move(key), std::move(log), d.scale == SearchDim::Scale::log, d.min, d.max};
}

Override make_override(const std::string& key, double v) { return parse_override(fmt::format("{}={}", key, v)); }

/// One measured value the loss compares.
struct Residual {
  std::size_t row, output;
  double measured, root_weight;
};

/// A log prepared for simulation: its start state (estimated entries filled per evaluation),
/// the values it compares, and buffers of its own (logs run side by side).
struct PreparedLog {
  const RunLog* log = nullptr;
  std::vector<double> x0;
  std::vector<std::pair<std::size_t, std::size_t>> estimated;  ///< (state index, coordinate)
  std::vector<Residual> residuals;
  std::vector<double> predictions, work;
  std::size_t offset = 0;  ///< of its residuals in the full vector
};

double first_value(const RunLog::Column& c) {
  for (double v : c.values)
    if (!std::isnan(v)) return v;
  return kNaN;
}

class Objective {
 public:
  Objective(const Problem& problem, const std::vector<RunLog>& logs, const FitOptions& options)
      : problem_(problem), spec_(*problem.fit()), options_(options) {
    if (options.model)
      for (const auto& d : spec_.parameters) coords_.push_back(coord_of(d, d.key, ""));
    model_dims_ = coords_.size();
    transition_only_ = std::all_of(coords_.begin(), coords_.end(),
                                   [](const Coord& c) { return c.key.rfind("transition.", 0) == 0; }) &&
                       std::all_of(options.fixed.begin(), options.fixed.end(),
                                   [](const Override& o) { return o.path.rfind("transition.", 0) == 0; });
    for (const auto& l : logs) prepare(l);
    if (!options.model) fixed_plant_ = options.fixed.empty() ? nullptr : problem.with_overrides(options.fixed);
  }

  std::size_t dims() const { return coords_.size(); }
  std::size_t model_dims() const { return model_dims_; }
  const std::vector<Coord>& coords() const { return coords_; }
  std::size_t residual_count() const { return residual_count_; }
  const std::vector<PreparedLog>& logs() const { return logs_; }

  /// The file's values (model parameters, within bounds) and the middle of each start state's range.
  std::vector<double> start_point() const {
    std::vector<double> u(dims(), 0.5);
    if (options_.start.size() == dims()) {  // (a bootstrap refit: from the estimate)
      for (std::size_t j = 0; j < dims(); ++j) u[j] = std::clamp(coords_[j].to_unit(options_.start[j]), 0.0, 1.0);
      return u;
    }
    for (std::size_t j = 0; j < model_dims_; ++j)
      if (auto v = resolved_number(problem_.config(), coords_[j].key);
          v && *v >= coords_[j].min && *v <= coords_[j].max)
        u[j] = std::clamp(coords_[j].to_unit(*v), 0.0, 1.0);
    return u;
  }

  /// The plant these values give: a rebuilt problem, or only a rebuilt transition when every
  /// fitted key is the transition's (the rest of the problem does not change, and rebuilding it
  /// would cost most of an evaluation). Null members: the base problem's.
  struct Plant {
    std::shared_ptr<const Problem> problem;
    std::unique_ptr<Transition> transition;
  };
  Plant plant(std::span<const double> natural) const {
    if (!options_.model) return {fixed_plant_, nullptr};
    std::vector<Override> ov = options_.fixed;
    for (std::size_t j = 0; j < model_dims_; ++j) ov.push_back(make_override(coords_[j].key, natural[j]));
    if (ov.empty()) return {};
    if (transition_only_) return {nullptr, problem_.make_transition(ov)};
    return {problem_.with_overrides(ov), nullptr};
  }

  /// Fills `r` with the weighted residuals at `natural`; false when the simulation failed.
  bool residuals(std::span<const double> natural, std::vector<double>& r) {
    r.assign(residual_count_, 0.0);
    Plant built;
    try {
      built = plant(natural);
    } catch (const Error&) {
      return false;  // e.g. a network these values make invalid: scored worst
    }
    const Problem& p = built.problem ? *built.problem : problem_;
    const Transition& t = built.transition ? *built.transition : p.transition();
    std::vector<char> ok(logs_.size(), 1);
    parallel_for(logs_.size(), std::min<int>(threads(), static_cast<int>(logs_.size())),
                 [&](std::size_t i, int) { ok[i] = simulate(p, t, logs_[i], natural, r) ? 1 : 0; });
    return std::all_of(ok.begin(), ok.end(), [](char c) { return c != 0; });
  }

  double cost(std::span<const double> natural) {
    if (!residuals(natural, buffer_)) return kWorst;
    double c = 0;
    for (double v : buffer_) c += v * v;
    return std::isfinite(c) ? c : kWorst;
  }

 private:
  int threads() const { return options_.threads <= 0 ? hardware_threads() : options_.threads; }

  void prepare(const RunLog& log) {
    check_replayable(problem_, log);
    PreparedLog p;
    p.log = &log;
    const auto& state = problem_.state_space();
    p.x0.assign(state.size(), kNaN);
    std::vector<bool> own_start(state.size(), false);  // started from its own first value
    for (const auto& rule : spec_.initial) {
      if (rule.rule == FitInitial::Rule::fixed) p.x0[rule.index] = rule.value;
      if (rule.rule == FitInitial::Rule::from_column) {
        const auto* c = log.column(rule.column);
        const double v = c ? first_value(*c) : kNaN;
        if (std::isnan(v))
          throw Error(fmt::format("{}: fit.initial.{} starts from the column '{}', which this log {}",
                                  log.where(log.rows()), rule.variable, rule.column, c ? "never measures" : "lacks"));
        p.x0[rule.index] = v;
      }
      if (rule.rule == FitInitial::Rule::estimate) {
        p.estimated.emplace_back(rule.index, coords_.size());
        coords_.push_back(coord_of(rule.range, "initial." + rule.variable, log.file));
      }
    }
    for (std::size_t i = 0; i < state.size(); ++i) {
      const bool ruled =
          std::any_of(spec_.initial.begin(), spec_.initial.end(), [&](const FitInitial& f) { return f.index == i; });
      if (ruled) continue;
      const auto* c = log.column(state[i].name);
      if (!c || std::isnan(c->values[0]))
        throw Error(fmt::format("{}: no start value for '{}': the first row {} and fit.initial has no rule for it",
                                log.where(c ? 0 : log.rows()), state[i].name,
                                c ? "leaves it empty" : "has no such column"));
      p.x0[i] = c->values[0];
      own_start[i] = true;
    }
    for (std::size_t k = 0; k < spec_.outputs.size(); ++k) {
      const auto& o = spec_.outputs[k];
      const auto* c = log.column(o.name);
      if (!c)
        throw Error(fmt::format("{}: no column for the output '{}' (fit.outputs)", log.where(log.rows()), o.name));
      const bool skip_first = o.source == FitOutput::Source::state && own_start[o.index];
      const double rw = std::sqrt(o.weight);
      for (std::size_t r = skip_first ? 1 : 0; r < log.rows(); ++r)
        if (!std::isnan(c->values[r])) p.residuals.push_back({r, k, c->values[r], rw});
      if (std::none_of(p.residuals.begin(), p.residuals.end(), [&](const Residual& x) { return x.output == k; }))
        throw Error(fmt::format("{}: every value of the output '{}' is missing{}", log.where(log.rows()), o.name,
                                skip_first ? " (after the first row, which starts the simulation)" : ""));
    }
    p.predictions.resize(log.rows() * spec_.outputs.size());
    p.offset = residual_count_;
    residual_count_ += p.residuals.size();
    logs_.push_back(std::move(p));
  }

  bool simulate(const Problem& plant, const Transition& t, PreparedLog& p, std::span<const double> natural,
                std::vector<double>& r) const {
    for (const auto& [i, j] : p.estimated) p.x0[i] = natural[j];
    const auto replay = plant.make_replay(t);  // (its cache belongs to this plant)
    const bool finite = replay_log(plant, *replay, *p.log, p.x0, spec_.outputs, p.predictions, p.work);
    if (!finite) return false;
    const std::size_t no = spec_.outputs.size();
    for (std::size_t k = 0; k < p.residuals.size(); ++k) {
      const Residual& e = p.residuals[k];
      r[p.offset + k] = e.root_weight * (p.predictions[e.row * no + e.output] - e.measured);
    }
    return true;
  }

  const Problem& problem_;
  const FitSpec& spec_;
  const FitOptions& options_;
  std::vector<Coord> coords_;
  std::size_t model_dims_ = 0;
  std::vector<PreparedLog> logs_;
  std::size_t residual_count_ = 0;
  std::shared_ptr<const Problem> fixed_plant_;
  bool transition_only_ = false;
  std::vector<double> buffer_;
};

/// The NLopt stages over unit coordinates.
class Search {
 public:
  Search(Objective& f, const FitOptions& o, FitResult& result) : f_(f), o_(o), result_(result) {}

  std::vector<double> natural(std::span<const double> u) const {
    std::vector<double> v(u.size());
    for (std::size_t j = 0; j < u.size(); ++j) v[j] = f_.coords()[j].from_unit(std::clamp(u[j], 0.0, 1.0));
    return v;
  }

  double evaluate(std::span<const double> u) {
    const double c = f_.cost(natural(u));
    ++result_.evals;
    if (c >= kWorst) ++result_.failed_evals;
    if (c < best_) {
      best_ = c;
      best_u_.assign(u.begin(), u.end());
    }
    result_.cost_history.push_back(best_);
    if (o_.progress) o_.progress(result_.evals, o_.max_evals, best_);
    return c;
  }

  static double objective(unsigned n, const double* x, double*, void* data) {
    auto& s = *static_cast<Search*>(data);
    if (s.o_.stop() || s.result_.evals >= s.o_.max_evals) {
      nlopt_force_stop(s.current_);
      return kWorst;
    }
    return s.evaluate(std::span<const double>(x, n));
  }

  /// One local search from u within `budget` evaluations; `tol`: its step tolerance in unit coordinates.
  void local(std::vector<double> u, long budget, double tol, nlopt_algorithm algo) {
    const unsigned n = static_cast<unsigned>(u.size());
    budget = std::min(budget, o_.max_evals - result_.evals);
    if (budget <= 0 || n == 0) return;
    nlopt_opt opt = nlopt_create(algo, n);
    current_ = opt;
    const std::vector<double> zero(n, 0.0), one(n, 1.0), step(n, 0.1);
    nlopt_set_lower_bounds(opt, zero.data());
    nlopt_set_upper_bounds(opt, one.data());
    nlopt_set_min_objective(opt, &Search::objective, this);
    nlopt_set_maxeval(opt, static_cast<int>(budget));
    nlopt_set_xtol_abs1(opt, tol);
    nlopt_set_ftol_rel(opt, 1e-14);
    nlopt_set_initial_step(opt, step.data());
    if (o_.stop.has_deadline()) nlopt_set_maxtime(opt, std::max(1e-3, o_.stop.seconds_left()));
    double fv = 0;
    const nlopt_result res = nlopt_optimize(opt, u.data(), &fv);
    nlopt_destroy(opt);
    current_ = nullptr;
    if (res < 0 && res != NLOPT_FORCED_STOP && res != NLOPT_ROUNDOFF_LIMITED)
      throw Error(fmt::format("NLopt {} failed: {}", nlopt_algorithm_to_string(algo), nlopt_result_to_string(res)));
  }

  const std::vector<double>& best_u() const { return best_u_; }
  double best() const { return best_; }

 private:
  Objective& f_;
  const FitOptions& o_;
  FitResult& result_;
  nlopt_opt current_ = nullptr;
  double best_ = std::numeric_limits<double>::infinity();
  std::vector<double> best_u_;
};

nlopt_algorithm local_algorithm(const std::string& name) {
  const nlopt_algorithm a = nlopt_algorithm_from_string(name.c_str());
  if (name.rfind("LN_", 0) != 0 || static_cast<int>(a) < 0)
    throw Error(
        fmt::format("unknown local algorithm '{}' (one of {})", name, fmt::join(local_algorithm_names(), ", ")));
  return a;
}

/// Central differences of the residuals in each coordinate's scale (one-sided at a bound).
Eigen::MatrixXd jacobian(Objective& f, const std::vector<double>& natural, long& evals) {
  const auto& coords = f.coords();
  Eigen::MatrixXd J(static_cast<Eigen::Index>(f.residual_count()), static_cast<Eigen::Index>(coords.size()));
  std::vector<double> rp, rm, x = natural;
  for (std::size_t j = 0; j < coords.size(); ++j) {
    const Coord& c = coords[j];
    const double s = c.scaled(natural[j]), h = 1e-5 * (c.hi() - c.lo());
    const double up = std::min(s + h, c.hi()), down = std::max(s - h, c.lo());
    x[j] = c.natural(up);
    const bool a = f.residuals(x, rp);
    x[j] = c.natural(down);
    const bool b = f.residuals(x, rm);
    x[j] = natural[j];
    evals += 2;
    if (!a || !b) throw Error(fmt::format("the simulation fails next to the estimate of {}: no covariance", c.key));
    for (std::size_t i = 0; i < f.residual_count(); ++i)
      J(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = (rp[i] - rm[i]) / (up - down);
  }
  return J;
}

std::string label(const FitParameter& p) { return p.log.empty() ? p.key : fmt::format("{} ({})", p.key, p.log); }

/// Marks parameters the outputs do not determine, then fills intervals and correlations from
/// s^2 (J^T J)^-1 over the determined ones.
void uncertainty(const Eigen::MatrixXd& J, FitResult& res) {
  const auto p = static_cast<Eigen::Index>(res.parameters.size());
  Eigen::VectorXd norm = J.colwise().norm().transpose();
  const double top = p > 0 ? norm.maxCoeff() : 0.0;
  std::vector<Eigen::Index> det;
  for (Eigen::Index j = 0; j < p; ++j)
    if (norm(j) > 1e-12 * top && norm(j) > 0) det.push_back(j);
  // Directions along which the residuals do not change (exactly confounded parameters).
  for (int pass = 0; pass < 2 && !det.empty(); ++pass) {
    const auto m = static_cast<Eigen::Index>(det.size());
    Eigen::MatrixXd Js(J.rows(), m);
    for (Eigen::Index a = 0; a < m; ++a) Js.col(a) = J.col(det[a]) / norm(det[a]);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Js.transpose() * Js);
    const double lmax = eig.eigenvalues().maxCoeff();
    std::vector<bool> null_part(static_cast<std::size_t>(m), false);
    bool any = false;
    for (Eigen::Index e = 0; e < m; ++e) {
      if (eig.eigenvalues()(e) > 1e-10 * lmax) continue;
      std::vector<std::string> names;
      for (Eigen::Index a = 0; a < m; ++a)
        if (std::pow(eig.eigenvectors()(a, e), 2) > 0.05) {
          null_part[static_cast<std::size_t>(a)] = true, any = true;
          names.push_back(label(res.parameters[static_cast<std::size_t>(det[a])]));
        }
      res.warnings.push_back(fmt::format("{}: not separable from these runs (only a combination is determined)",
                                         fmt::join(names, " and ")));
    }
    if (!any) break;
    std::vector<Eigen::Index> keep;
    for (Eigen::Index a = 0; a < m; ++a)
      if (!null_part[static_cast<std::size_t>(a)]) keep.push_back(det[a]);
    det = keep;
  }
  for (auto& q : res.parameters) q.determined = false;
  const long dof = res.residuals - static_cast<long>(det.size());
  res.residual_variance = dof > 0 ? res.cost / static_cast<double>(dof) : kNaN;
  res.correlation.assign(static_cast<std::size_t>(p), std::vector<double>(static_cast<std::size_t>(p), kNaN));
  for (auto& q : res.parameters) q.sd = q.ci_lo = q.ci_hi = kNaN;
  if (det.empty() || dof <= 0) return;
  const auto m = static_cast<Eigen::Index>(det.size());
  Eigen::MatrixXd Jd(J.rows(), m);
  for (Eigen::Index a = 0; a < m; ++a) Jd.col(a) = J.col(det[a]);
  const Eigen::MatrixXd cov = res.residual_variance * (Jd.transpose() * Jd).inverse();
  for (Eigen::Index a = 0; a < m; ++a) {
    auto& q = res.parameters[static_cast<std::size_t>(det[a])];
    q.determined = std::isfinite(cov(a, a)) && cov(a, a) >= 0;
    if (!q.determined) continue;
    q.sd = std::sqrt(cov(a, a));
    const double s = q.log_scale ? std::log(q.estimate) : q.estimate;
    q.ci_lo = q.log_scale ? std::exp(s - 1.959963984540054 * q.sd) : s - 1.959963984540054 * q.sd;
    q.ci_hi = q.log_scale ? std::exp(s + 1.959963984540054 * q.sd) : s + 1.959963984540054 * q.sd;
  }
  for (Eigen::Index a = 0; a < m; ++a)
    for (Eigen::Index b = 0; b < m; ++b) {
      const double rho = cov(a, b) / std::sqrt(cov(a, a) * cov(b, b));
      res.correlation[static_cast<std::size_t>(det[a])][static_cast<std::size_t>(det[b])] = rho;
      if (b > a && std::fabs(rho) > 0.95)
        res.warnings.push_back(fmt::format("{} and {}: correlation {:.3f}: not separable from these runs",
                                           label(res.parameters[static_cast<std::size_t>(det[a])]),
                                           label(res.parameters[static_cast<std::size_t>(det[b])]), rho));
    }
}

void output_errors(const Objective& f, const Problem& problem, FitResult& res) {
  const auto& outs = problem.fit()->outputs;
  for (const auto& p : f.logs())
    for (std::size_t k = 0; k < outs.size(); ++k) {
      OutputError e{p.log->file, outs[k].name, 0, 0.0, 0.0};
      double ss = 0;
      for (const auto& r : p.residuals) {
        if (r.output != k) continue;
        const double d = p.predictions[r.row * outs.size() + k] - r.measured;
        ss += d * d;
        e.max_abs = std::max(e.max_abs, std::fabs(d));
        ++e.count;
      }
      e.rmse = e.count > 0 ? std::sqrt(ss / static_cast<double>(e.count)) : kNaN;
      res.errors.push_back(e);
    }
}

}  // namespace

std::vector<Override> FitResult::overrides() const {
  std::vector<Override> out;
  for (const auto& p : parameters)
    if (p.log.empty()) out.push_back(make_override(p.key, p.estimate));
  return out;
}

std::vector<std::string> local_algorithm_names() {
  std::vector<std::string> out;
  for (int a = 0; a < NLOPT_NUM_ALGORITHMS; ++a) {
    const char* s = nlopt_algorithm_to_string(static_cast<nlopt_algorithm>(a));
    if (s && std::string(s).rfind("LN_", 0) == 0) out.emplace_back(s);
  }
  return out;
}

FitResult fit_logs(const Problem& problem, const std::vector<RunLog>& logs, const FitOptions& options) {
  if (!problem.fit()) throw Error(fmt::format("{}: the problem has no fit: section", problem.config().file));
  if (logs.empty()) throw Error("mdp fit: no logs to fit");
  const auto t0 = std::chrono::steady_clock::now();
  const nlopt_algorithm algo = local_algorithm(options.local);
  Objective f(problem, logs, options);
  FitResult res;
  if (f.dims() == 0 && options.model)
    throw Error("mdp fit: nothing to estimate (no model parameters and no estimated start states)");
  if (f.dims() == 0) {  // a validation run with nothing per log to estimate: the errors only
    res.cost = f.cost({});
    if (res.cost >= kWorst) throw Error("mdp fit: the simulation of the held-out logs is not finite");
    res.residuals = static_cast<long>(f.residual_count());
    output_errors(f, problem, res);
    res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return res;
  }
  Search search(f, options, res);
  // The first evaluation, at the file's values, must work: a failure there is the user's to see.
  const auto start = f.start_point();
  {
    std::vector<double> r;
    const auto x = search.natural(start);
    if (!f.residuals(x, r)) {
      const auto plant = f.plant(x);  // rethrows a build error with its message
      throw Error(fmt::format("{}: the simulation at the file's values is not finite", problem.config().file));
    }
  }
  // Global stage: short local searches from the file's values and from seeded random points.
  Rng rng(derive_seed(options.seed, 17));
  const int starts = std::max(1, options.starts);
  const long per_start = std::max<long>(2 * static_cast<long>(f.dims()) + 2,
                                        static_cast<long>(options.global_share * options.max_evals) / starts);
  for (int s = 0; s < starts && !options.stop(); ++s) {
    std::vector<double> u = start;
    if (s > 0)
      for (auto& v : u) v = rng.uniform();
    search.local(u, per_start, 1e-3, algo);
  }
  // Local stage: from the best point, to convergence.
  if (!options.stop()) search.local(search.best_u(), options.max_evals, 1e-10, algo);
  res.status = options.stop() ? options.stop.status() : SolveStatus::completed;
  if (res.evals >= options.max_evals) res.status = SolveStatus::evaluation_budget;

  const auto best = search.natural(search.best_u());
  res.cost = f.cost(best);  // (leaves each log's predictions at the estimate)
  res.residuals = static_cast<long>(f.residual_count());
  for (std::size_t j = 0; j < f.dims(); ++j) {
    const Coord& c = f.coords()[j];
    FitParameter q;
    q.key = c.key;
    q.log = c.log;
    q.log_scale = c.log_scale;
    q.estimate = best[j];
    q.min = c.min;
    q.max = c.max;
    const double u = search.best_u()[j];
    q.at_bound = u < 1e-6 || u > 1 - 1e-6;
    if (q.at_bound)
      res.warnings.push_back(fmt::format("{}: the estimate {} is on its bound [{}, {}]: widen the range", label(q),
                                         q.estimate, q.min, q.max));
    res.parameters.push_back(q);
  }
  long jac_evals = 0;
  const Eigen::MatrixXd J = jacobian(f, best, jac_evals);
  uncertainty(J, res);
  f.cost(best);  // predictions at the estimate again (the Jacobian moved them)
  output_errors(f, problem, res);
  if (options.bootstrap > 0 && options.model && !options.stop()) bootstrap_intervals(problem, logs, options, res);
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

LogTrace trace_log(const Problem& problem, const RunLog& log, const std::vector<FitParameter>& start) {
  const auto& spec = *problem.fit();
  std::vector<double> x0(problem.state_space().size(), kNaN);
  for (const auto& rule : spec.initial) {
    if (rule.rule == FitInitial::Rule::fixed) x0[rule.index] = rule.value;
    if (rule.rule == FitInitial::Rule::from_column) x0[rule.index] = first_value(*log.column(rule.column));
    if (rule.rule == FitInitial::Rule::estimate)
      for (const auto& p : start)
        if (p.log == log.file && p.key == "initial." + rule.variable) x0[rule.index] = p.estimate;
  }
  for (std::size_t i = 0; i < x0.size(); ++i)
    if (std::isnan(x0[i]))
      if (const auto* c = log.column(problem.state_space()[i].name)) x0[i] = c->values[0];
  LogTrace t;
  t.time = log.time;
  const std::size_t no = spec.outputs.size();
  t.simulated.resize(log.rows() * no);
  t.measured.assign(log.rows() * no, kNaN);
  std::vector<double> work;
  const auto replay = problem.make_replay();
  replay_log(problem, *replay, log, x0, spec.outputs, t.simulated, work);
  for (std::size_t k = 0; k < no; ++k)
    if (const auto* c = log.column(spec.outputs[k].name))
      for (std::size_t r = 0; r < log.rows(); ++r) t.measured[r * no + k] = c->values[r];
  return t;
}

}  // namespace mdp::optim
