#include "compare.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <set>
#include <sstream>

#include <fmt/format.h>

#include "compare_solvers.hpp"
#include "mdp/controllers.hpp"
#include "mdp/evaluate.hpp"
#include "mdp/io.hpp"
#include "mdp/optim/tune.hpp"
#include "mdp/parallel.hpp"
#include "mdp/plugins/dp.hpp"
#include "mdp/rl/learning_config.hpp"
#include "mdp/plugins/rl/train.hpp"
#include "mdp/progress.hpp"
#include "numeric_csv.hpp"
#include "plot.hpp"
#include "report.hpp"
#include "sweep.hpp"

namespace mdp::app {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

bool has_set(const std::vector<std::string>& sets, const std::string& key) {
  for (const auto& s : sets)
    if (s.rfind(key + "=", 0) == 0) return true;
  return false;
}

/// The family of a controller name: the law without its sensor ("bang-bang-avg" -> "bang-bang").
std::string family_of(const std::string& name) {
  const auto base = name.substr(0, name.find('@'));
  const auto dash = base.rfind('-');
  return dash == std::string::npos ? base : base.substr(0, dash);
}

/// Per-scenario mean over several evaluations of the same scenarios (the `rl` row).
EvalSummary mean_over(const std::vector<EvalSummary>& runs, const std::string& name) {
  EvalSummary s;
  s.controller = name;
  s.figure_names = runs.front().figure_names;
  s.scenarios.resize(runs.front().scenarios.size());
  for (std::size_t i = 0; i < s.scenarios.size(); ++i) {
    s.scenarios[i].values.assign(s.figure_names.size(), 0.0);
    for (const auto& r : runs)
      for (std::size_t f = 0; f < s.figure_names.size(); ++f)
        s.scenarios[i].values[f] += r.scenarios[i].values[f] / static_cast<double>(runs.size());
  }
  std::vector<double> col(s.scenarios.size());
  for (std::size_t f = 0; f < s.figure_names.size(); ++f) {
    for (std::size_t i = 0; i < col.size(); ++i) col[i] = s.scenarios[i].values[f];
    s.aggregates.push_back(aggregate(col));
  }
  return s;
}

/// State variables that move under a constant action (the ones a DP grid must cover); the rest
/// (e.g. ambient temperature) are constant over an episode.
std::vector<std::string> moving_variables(const Problem& p) {
  auto ep = p.make_episode();
  const auto& x0 = p.test_scenarios().front();
  p.reset(ep, x0);
  std::vector<bool> moved(x0.size(), false);
  for (int t = 0; t < std::min(p.horizon(), 50) && !ep.terminated; ++t) {
    p.step(ep, p.initial_action_index());
    for (std::size_t i = 0; i < x0.size(); ++i)
      if (ep.x[i] != x0[i]) moved[i] = true;
  }
  std::vector<std::string> out;
  for (std::size_t i = 0; i < x0.size(); ++i)
    if (moved[i]) out.push_back(p.state_space()[i].name);
  return out;
}

struct Trajectory {
  std::string name;
  std::vector<double> t, value;
};

Trajectory trace(const Problem& p, Controller& c, const std::string& name, std::span<const double> x0,
                 const std::string& signal) {
  Trajectory tr{name, {}, {}};
  int src = -1;
  std::size_t idx = 0;
  for (std::size_t i = 0; i < p.reward_info_names().size(); ++i)
    if (p.reward_info_names()[i] == signal) src = 3, idx = i;
  if (src < 0) throw Error(fmt::format("no reward info '{}' to plot", signal));
  StepObserver obs = [&](const Episode& ep, const StepOutcome&) {
    tr.t.push_back(ep.t * p.dt() / 60.0);
    tr.value.push_back(ep.reward_info[idx]);
  };
  auto ep = p.make_episode(derive_seed(p.solver_seed(), 1'000'000));
  run_episode(p, c, ep, x0, &obs);
  return tr;
}

std::string fmt_ci(const Aggregate& a, double scale = 1.0) {
  return fmt::format("{:.3g} ± {:.2g}", a.mean * scale, a.ci95 * scale);
}

}  // namespace

void run_compare(Context& ctx, const CompareOptions& o) {
  const auto t0 = Clock::now();
  std::filesystem::create_directories(o.out);
  auto sets = o.sets;
  if (o.quick && !has_set(sets, "solver.episodes")) put_set(sets, "solver.episodes=3000");
  std::vector<Override> ov;
  for (const auto& s : sets) ov.push_back(parse_override(s));
  auto P = Problem::load(o.problem_file, ctx.registry, std::move(ov));
  if (P->solver_type().empty())
    throw Error(fmt::format("{}: compare needs a 'solver' section to train RL", o.problem_file));
  P->make_solver();
  check_overrides(*P);
  write_atomic(o.out / "resolved.yaml", P->resolved_yaml());
  const int threads = o.threads > 0 ? o.threads : hardware_threads();
  const long tune_evals = o.tune_evals > 0 ? o.tune_evals : (o.quick ? 12 : 120);
  const auto names = P->controller_names();
  fmt::print(stderr, "compare: {} ({} test scenarios), {} RL seeds, {} controllers, {} threads\n", P->name(),
             P->test_scenarios().size(), o.seeds, names.size(), threads);

  // --- 0. The solver benchmark's solvers (--solvers), each checked before anything runs ----------
  struct BenchSolver {
    std::string name, kind;                   ///< kind: learning, tuning or oracle
    std::shared_ptr<const Problem> problem;   ///< learning: the problem with solver.type = name
    std::vector<std::filesystem::path> dirs;  ///< learning: one training folder per seed
    bool shares_rl = false;                   ///< the problem's own solver: the `rl` trainings serve
  };
  std::vector<BenchSolver> bench;
  std::map<std::string, std::vector<std::string>> solver_sets;  // --solver-set NAME:key=value
  for (const auto& a : o.solver_sets) {
    const auto colon = a.find(':');
    if (colon == std::string::npos || colon == 0 || a.find('=', colon) == std::string::npos)
      throw Error(fmt::format("--solver-set {}: expected SOLVER:key.path=value", a));
    const auto name = a.substr(0, colon);
    if (std::find(o.solvers.begin(), o.solvers.end(), name) == o.solvers.end())
      throw Error(fmt::format("--solver-set {}: '{}' is not listed in --solvers", a, name));
    if (name == "nlopt-tune" || name == "dynamic-programming")
      throw Error(fmt::format("--solver-set {}: only learning solvers take settings here", a));
    solver_sets[name].push_back(a.substr(colon + 1));
  }
  for (const auto& name : o.solvers) {
    for (const auto& b : bench)
      if (b.name == name) throw Error(fmt::format("--solvers: '{}' is listed twice", name));
    BenchSolver b{name, "learning", P, {}, false};
    if (name == "nlopt-tune") {
      if (!o.tune) throw Error("--solvers nlopt-tune: needs the tuned baselines (drop --no-tune)");
      b.kind = "tuning";
    } else if (name == "dynamic-programming") {
      if (!o.optimal || !P->registry().has_solver(name))
        throw Error("--solvers dynamic-programming: needs the oracle (drop --no-optimal)");
      b.kind = "oracle";
    } else if (!P->registry().has_solver(name)) {
      std::string known;
      const auto catalogue = P->registry().catalogue();  // (a named copy: iterating a temporary's member dangles)
      for (const auto& [n, d] : catalogue.at("solver")) known += (known.empty() ? "" : ", ") + n;
      throw Error(fmt::format("--solvers {}: unknown solver (registered: {})", name, known));
    } else {
      b.shares_rl = name == P->solver_type() && !solver_sets.count(name);
      if (!b.shares_rl) {
        // The same solver section (episodes, step sizes, tiles, ...) with another type: every
        // learner sees the same features and budget; --solver-set adjusts what one of them needs.
        auto s2 = sets;
        put_set(s2, "solver.type=" + name);
        for (const auto& a : solver_sets[name]) put_set(s2, a);
        std::vector<Override> ov2;
        for (const auto& s : s2) ov2.push_back(parse_override(s));
        auto Q = Problem::load(o.problem_file, ctx.registry, std::move(ov2));
        Q->make_solver();
        check_overrides(*Q);
        b.problem = Q;
      }
      for (int k = 0; k < o.seeds; ++k)
        b.dirs.push_back(b.shares_rl ? o.out / "rl" / fmt::format("seed{}", k + 1)
                                     : o.out / "solvers" / name / fmt::format("seed{}", k + 1));
    }
    bench.push_back(std::move(b));
  }

  // --- 1. RL trainings and controller tunings, one pool ---------------------------------------
  struct Work {
    std::string label;
    std::function<void(std::function<void(long, long)>)> run;
  };
  std::vector<Work> work;
  // One training of `prob`'s solver into `dir` (skipped when done); what it cost goes to
  // DIR/train_cost.json (this thread's CPU time: the training and its evaluations run on it).
  auto training = [&](const std::string& label, std::shared_ptr<const Problem> prob, std::filesystem::path dir, int k) {
    return Work{label, [&, prob, dir, k](std::function<void(long, long)> progress) {
                  if (std::filesystem::exists(dir / "done")) return;
                  rl::TrainOptions t;
                  t.seed = static_cast<std::uint64_t>(k + 1);
                  t.resume = true;
                  t.checkpoint_every = o.quick ? 0 : 10000;
                  if (o.quick) t.eval_every = 300;
                  t.threads = 1;
                  t.stop = &ctx.stop;
                  t.progress = [progress](long d, long n, const std::string&) { progress(d, n); };
                  const double cpu0 = thread_cpu_seconds();
                  auto r = rl::train_to_dir(*prob, dir, t);
                  if (r.interrupted) throw Error("interrupted: rerun the same command to resume");
                  RunCost c;
                  c.wall_seconds = r.seconds;
                  c.cpu_seconds = thread_cpu_seconds() - cpu0;
                  c.env_steps = static_cast<double>(r.env_steps);
                  c.episodes = static_cast<double>(r.episodes);
                  write_cost(dir / "train_cost.json", c);
                  write_atomic(dir / "done", fmt::format("{}\n", r.seconds));
                }};
  };
  std::vector<std::filesystem::path> policy(static_cast<std::size_t>(o.seeds));
  for (int k = 0; k < o.seeds; ++k) {
    const auto dir = o.out / "rl" / fmt::format("seed{}", k + 1);
    policy[static_cast<std::size_t>(k)] = dir / "policy.bin";
    work.push_back(training(fmt::format("rl-seed{}", k + 1), P, dir, k));
  }
  for (const auto& b : bench)
    if (b.kind == "learning" && !b.shares_rl)
      for (int k = 0; k < o.seeds; ++k)
        work.push_back(
            training(fmt::format("{}-seed{}", b.name, k + 1), b.problem, b.dirs[static_cast<std::size_t>(k)], k));
  std::map<std::string, std::filesystem::path> tuned;
  if (o.tune) {
    for (const auto& n : names) {
      if (P->make_named_controller(n)->parameters().empty()) continue;  // nothing to tune
      const auto file = o.out / "tuned" / (n + ".yaml");
      tuned[n] = file;
      work.push_back({n + "@tune", [&, n, file](std::function<void(long, long)> progress) {
                        if (std::filesystem::exists(file)) return;
                        optim::TuneOptions t;
                        t.max_evals = tune_evals;
                        t.seed = 1;
                        t.threads = 1;
                        t.stop = &ctx.stop;
                        if (o.quick) t.train_scenarios = 50;
                        t.progress = [progress, tune_evals](long e, long, double) { progress(e, tune_evals); };
                        const double cpu0 = thread_cpu_seconds();
                        auto r = optim::tune_controller(*P, n, t);
                        if (r.stopped_by == "interrupted") throw Error("interrupted: rerun the same command to resume");
                        RunCost c;  // beside the parameter file, which stays free of timings
                        c.wall_seconds = r.seconds;
                        c.cpu_seconds = thread_cpu_seconds() - cpu0;
                        c.env_steps = static_cast<double>(r.env_steps);
                        c.evaluations = static_cast<double>(r.evals);
                        write_cost(o.out / "tuned" / (n + ".cost.json"), c);
                        optim::write_tuned_file(file, r, t);
                      }});
    }
  }
  {
    // Progress: each job counts as one unit, split by its own done/total.
    std::vector<double> frac(work.size(), 0.0);
    std::mutex mu;
    Progress bar("train+tune", 1000);
    parallel_for(work.size(), threads, [&](std::size_t i, int) {
      work[i].run([&, i](long d, long n) {
        std::lock_guard lock(mu);
        frac[i] = n > 0 ? static_cast<double>(d) / static_cast<double>(n) : 0.0;
        double s = 0;
        for (double f : frac) s += f;
        bar.update(static_cast<long>(1000 * s / static_cast<double>(work.size())), work[i].label);
      });
      std::lock_guard lock(mu);
      frac[i] = 1.0;
    });
    bar.finish(fmt::format("{:.0f} s", seconds_since(t0)));
  }
  const double train_seconds = seconds_since(t0);

  // --- 2. Evaluate everything on the test set -------------------------------------------------
  std::vector<EvalSummary> seeds_eval, rows;
  for (int k = 0; k < o.seeds; ++k) {
    auto c = make_controller(*P, "policy:" + policy[static_cast<std::size_t>(k)].string());
    seeds_eval.push_back(evaluate(*P, *c.controller, fmt::format("rl-seed{}", k + 1), P->test_scenarios(), threads));
  }
  rows.push_back(mean_over(seeds_eval, "rl"));
  for (auto& s : seeds_eval) rows.push_back(s);
  std::set<std::string> learned{"rl"};  // rows of learning solvers (no hand-coded family)
  for (const auto& s : seeds_eval) learned.insert(s.controller);
  for (const auto& b : bench) {
    if (b.kind != "learning") continue;
    std::vector<EvalSummary> ev;
    for (int k = 0; k < o.seeds; ++k) {
      const auto label = fmt::format("{}-seed{}", b.name, k + 1);
      if (b.shares_rl) {  // the same trainings as `rl`: the same evaluations, under this name
        ev.push_back(seeds_eval[static_cast<std::size_t>(k)]);
        ev.back().controller = label;
        continue;
      }
      auto c = make_controller(*b.problem, "policy:" + (b.dirs[static_cast<std::size_t>(k)] / "policy.bin").string());
      ev.push_back(evaluate(*b.problem, *c.controller, label, b.problem->test_scenarios(), threads));
    }
    rows.push_back(mean_over(ev, b.name));
    learned.insert(b.name);
    for (auto& s : ev) {
      learned.insert(s.controller);
      rows.push_back(std::move(s));
    }
  }
  std::unique_ptr<Controller> optimal;
  double optimal_seconds = 0, optimal_cpu = std::nan(""), optimal_grid = std::nan("");
  if (o.optimal && P->registry().has_solver("dynamic-programming")) {
    dp::DpOptions d;
    for (const auto& v : moving_variables(*P)) d.grid.push_back({v, o.quick ? 26 : 51});
    d.hold = 10;
    fmt::print(stderr, "compare: solving the dynamic-programming oracle on {} ...\n", [&] {
      std::string s;
      for (const auto& a : d.grid) s += fmt::format("{}{}×{}", s.empty() ? "" : ", ", a.variable, a.points);
      return s;
    }());
    const double cpu0 = process_cpu_seconds();  // nothing else runs now: the oracle's threads
    auto r = dp::solve_optimal(*P, d, threads);
    optimal_cpu = process_cpu_seconds() - cpu0;
    optimal_seconds = r.seconds;
    optimal_grid = r.grid_estimate_mean.mean;
    r.rollout.controller = "optimal";
    rows.push_back(r.rollout);
    optimal = std::move(r.controller);
  }
  for (const auto& n : names) {
    auto c = make_controller(*P, n);
    rows.push_back(evaluate(*P, *c.controller, c.name, P->test_scenarios(), threads));
  }
  for (const auto& [n, file] : tuned) {
    auto c = make_controller(*P, n + "@" + file.string());
    rows.push_back(evaluate(*P, *c.controller, c.name, P->test_scenarios(), threads));
  }

  // --- 3. Tables and JSON ---------------------------------------------------------------------
  const double worst = P->reward().worst();
  const EvalSummary* opt_row = nullptr;
  for (const auto& r : rows)
    if (r.controller == "optimal") opt_row = &r;
  auto j = report_json(*P, rows, "test");
  if (opt_row) {
    const double ro = opt_row->at("mean_reward").mean;
    for (std::size_t i = 0; i < rows.size(); ++i)
      j["controllers"][i]["normalised_score"] = (rows[i].at("mean_reward").mean - worst) / (ro - worst);
    j["optimal_grid_estimate"] = optimal_grid;
  }
  j["worst_step_reward"] = worst;
  const double r_rl = rows.front().at("mean_reward").mean;
  std::map<std::string, std::pair<const EvalSummary*, const EvalSummary*>> best;  // family -> (untuned, tuned)
  for (const auto& r : rows) {
    if (r.controller.rfind("rl", 0) == 0 || r.controller == "optimal" || learned.count(r.controller)) continue;
    auto& slot = best[family_of(r.controller)];
    auto*& b = r.controller.find("@tuned") != std::string::npos ? slot.second : slot.first;
    if (!b || r.at("mean_reward").mean > b->at("mean_reward").mean) b = &r;
  }
  std::string improvement =
      "| family | best untuned | R_b | (R_rl − R_b)/|R_b| | best tuned | R_b | (R_rl − R_b)/|R_b| "
      "|\n|---|---|---|---|---|---|---|\n";
  nlohmann::json ij = nlohmann::json::object();
  for (const auto& [fam, b] : best) {
    auto cell = [&](const EvalSummary* e) -> std::pair<std::string, std::string> {
      if (!e) return {"—", "—"};
      const double rb = e->at("mean_reward").mean;
      ij[fam][e->controller.find("@tuned") != std::string::npos ? "tuned" : "untuned"] = {
          {"controller", e->controller}, {"mean_reward", rb}, {"rl_improvement", (r_rl - rb) / std::fabs(rb)}};
      return {fmt::format("{:.4f}", rb), fmt::format("{:+.1f} %", 100.0 * (r_rl - rb) / std::fabs(rb))};
    };
    auto [u1, u2] = cell(b.first);
    auto [t1, t2] = cell(b.second);
    improvement += fmt::format("| {} | {} | {} | {} | {} | {} | {} |\n", fam, b.first ? b.first->controller : "—", u1,
                               u2, b.second ? b.second->controller : "—", t1, t2);
  }
  j["rl_improvement"] = ij;
  j["timing_seconds"] = {{"train_and_tune", train_seconds}, {"optimal", optimal_seconds}};

  // The solver benchmark: one entry per --solvers name, from the rows above and the costs on disk.
  std::vector<BenchEntry> entries;
  for (const auto& b : bench) {
    BenchEntry e;
    e.name = b.name;
    e.kind = b.kind;
    auto row = [&](const std::string& name) -> const EvalSummary* {
      for (const auto& r : rows)
        if (r.controller == name) return &r;
      return nullptr;
    };
    if (b.kind == "learning") {
      e.row = b.name;
      e.summary = row(b.name);
      double n_cost = 0;
      e.cost.wall_seconds = e.cost.cpu_seconds = e.total.wall_seconds = e.total.cpu_seconds = 0;
      e.cost.env_steps = e.total.env_steps = e.cost.episodes = e.total.episodes = 0;
      for (int k = 0; k < o.seeds; ++k) {
        e.seed_rewards.push_back(row(fmt::format("{}-seed{}", b.name, k + 1))->at("mean_reward").mean);
        e.runs.push_back(read_training(b.dirs[static_cast<std::size_t>(k)]));
        const auto& t = e.runs.back().total;
        e.total.wall_seconds += t.wall_seconds;  // NaN when a seed's cost is unknown: the sum is unknown
        e.total.cpu_seconds += t.cpu_seconds;
        e.total.env_steps = t.env_steps >= 0 && e.total.env_steps >= 0 ? e.total.env_steps + t.env_steps : -1;
        e.total.episodes = t.episodes >= 0 && e.total.episodes >= 0 ? e.total.episodes + t.episodes : -1;
        n_cost += 1;
      }
      e.cost.wall_seconds = e.total.wall_seconds / n_cost;
      e.cost.cpu_seconds = e.total.cpu_seconds / n_cost;
      e.cost.env_steps = e.total.env_steps >= 0 ? e.total.env_steps / n_cost : -1;
      e.cost.episodes = e.total.episodes >= 0 ? e.total.episodes / n_cost : -1;
      e.reward = aggregate(e.seed_rewards);
      if (b.shares_rl)
        e.note = "the problem's own solver: the same trainings (rl/seed<k>) and figures as the `rl` rows.";
    } else if (b.kind == "tuning") {
      e.total.wall_seconds = e.total.cpu_seconds = 0;
      e.total.env_steps = e.total.evaluations = 0;
      for (const auto& r : rows) {
        const auto at = r.controller.find("@tuned");
        if (at == std::string::npos) continue;
        const auto c = read_cost(o.out / "tuned" / (r.controller.substr(0, at) + ".cost.json"));
        e.total.wall_seconds += c.wall_seconds;
        e.total.cpu_seconds += c.cpu_seconds;
        e.total.env_steps = c.env_steps >= 0 && e.total.env_steps >= 0 ? e.total.env_steps + c.env_steps : -1;
        e.total.evaluations = c.evaluations >= 0 && e.total.evaluations >= 0 ? e.total.evaluations + c.evaluations : -1;
        if (!e.summary || r.at("mean_reward").mean > e.summary->at("mean_reward").mean) {
          e.summary = &r;
          e.cost = c;
        }
      }
      if (e.summary) {
        e.row = e.summary->controller;
        e.reward = e.summary->at("mean_reward");
      } else {
        e.reward.mean = e.reward.ci95 = std::nan("");
        e.note = "no controller of this problem has parameters to tune.";
      }
    } else {
      e.row = "optimal";
      e.summary = opt_row;
      e.reward = opt_row->at("mean_reward");
      e.cost.wall_seconds = optimal_seconds;
      e.cost.cpu_seconds = optimal_cpu;
      e.total = e.cost;
      e.note = "the dynamic-programming oracle: a model-based solve on a grid, no environment episodes.";
    }
    e.score = opt_row ? (e.reward.mean - worst) / (opt_row->at("mean_reward").mean - worst) : std::nan("");
    entries.push_back(std::move(e));
  }
  if (!entries.empty()) {
    j["solvers"] = bench_json(entries);
    write_atomic(o.out / "solvers.md", bench_markdown(entries, P->name(), P->test_scenarios().size()));
  }
  write_json((o.out / "results.json").string(), j);
  write_atomic(o.out / "scenarios.csv", report_csv(*P, rows));

  std::vector<const EvalSummary*> sorted;
  for (const auto& r : rows) sorted.push_back(&r);
  std::stable_sort(sorted.begin(), sorted.end(), [](const EvalSummary* a, const EvalSummary* b) {
    return a->at("mean_reward").mean < b->at("mean_reward").mean;  // the paper sorts worst first
  });
  const bool cabin = [&] {
    try {
      rows.front().index("comfort_fraction");
      rows.front().index("mean_hvac_power_kw");
      return true;
    } catch (const Error&) {
      return false;
    }
  }();
  std::string md = fmt::format("# {} — results on the {} test scenarios\n\n", P->name(), P->test_scenarios().size());
  md +=
      "Mean ± 95 % confidence interval over the test scenarios (for `rl`: the per-scenario mean over seeds).\n"
      "Average reward is the mean per-step reward; the paper's column is on another scale (below −1), so compare\n"
      "with the paper through comfort, power and the ordering of the controllers.\n\n";
  if (cabin) {
    md +=
        fmt::format("| agent | average reward | % time in comfort | average HVAC power (kW) |{}\n|---|---|---|---|{}\n",
                    opt_row ? " normalised score |" : "", opt_row ? "---|" : "");
    for (const auto* r : sorted) {
      md += fmt::format("| {} | {} | {} | {} |", r->controller, fmt_ci(r->at("mean_reward")),
                        fmt_ci(r->at("comfort_fraction"), 100.0), fmt_ci(r->at("mean_hvac_power_kw")));
      if (opt_row)
        md += fmt::format(" {:.3f} |", (r->at("mean_reward").mean - worst) / (opt_row->at("mean_reward").mean - worst));
      md += "\n";
    }
  } else {
    md += "```\n" + report_table(*P, rows) + "```\n";
  }
  md += "\nRelative improvement of RL over the best controller of each family, `(R_rl − R_b)/|R_b|`:\n\n" + improvement;
  if (opt_row)
    md += fmt::format(
        "\n`optimal` is the dynamic-programming oracle's rollout (a lower bound on the optimum); its grid "
        "estimates {:.4f}. Normalised score: (R − R_worst)/(R_optimal − R_worst), R_worst = {:.4f}.\n",
        optimal_grid, worst);
  write_atomic(o.out / "table.md", md);

  // --- 4. Plots -------------------------------------------------------------------------------
  const auto plots = o.out / "plots";
  std::filesystem::create_directories(plots);
  {
    // 1. learning curve: per seed and mean, with a band of ±1.96 sd over seeds, the ε switch marked.
    std::vector<NumericCsv> curves;
    for (int k = 0; k < o.seeds; ++k)
      curves.push_back(read_numeric_csv(o.out / "rl" / fmt::format("seed{}", k + 1) / "learning_curve.csv"));
    const auto& c0 = curves.front();
    std::vector<std::pair<std::string, std::string>> panels{{"mean_reward_mean", "mean reward per step"}};
    if (c0.col("comfort_fraction_mean") >= 0)
      panels.emplace_back("comfort_fraction_mean", "time in comfort (fraction)");
    if (c0.col("mean_hvac_power_kw_mean") >= 0) panels.emplace_back("mean_hvac_power_kw_mean", "mean HVAC power (kW)");
    std::string dat = "# episode";
    for (const auto& [col, label] : panels) {
      for (int k = 0; k < o.seeds; ++k) dat += fmt::format(" {}_seed{}", col, k + 1);
      dat += fmt::format(" {}_mean {}_lo {}_hi", col, col, col);
    }
    dat += "\n";
    // The ε switch where the schedule puts it (the curve's rows only bracket it between two
    // evaluations); the last row before the change when the solver section does not say.
    double eps_switch = -1, eps_switch_row = -1;
    const int ecol = c0.col("epsilon");
    try {
      const auto sn = P->config().resolved["solver"];
      rl::LearningConfig sc;
      if (sn && sn["episodes"]) {
        sc.episodes = sn["episodes"].as<long>();
        if (sn["epsilon_until"]) sc.epsilon_until = sn["epsilon_until"].as<double>();
        if (sn["epsilon_until_episode"]) sc.epsilon_until_episode = sn["epsilon_until_episode"].as<long>();
        eps_switch = static_cast<double>(sc.epsilon_switch());
      }
    } catch (const std::exception&) {}
    for (std::size_t r = 0; r < c0.rows.size(); ++r) {
      if (ecol >= 0 && r > 0 && eps_switch_row < 0 && c0.rows[r][ecol] != c0.rows[r - 1][ecol]) {
        eps_switch_row = c0.rows[r - 1][0];
        // Drawn only where the curve shows the change, at the schedule's episode when it agrees.
        if (!(eps_switch >= eps_switch_row && eps_switch <= c0.rows[r][0])) eps_switch = eps_switch_row;
      }
      dat += fmt::format("{}", c0.rows[r][0]);
      for (const auto& [col, label] : panels) {
        std::vector<double> v;
        for (const auto& c : curves)
          if (r < c.rows.size()) v.push_back(c.rows[r][c.col(col)]);
        for (double x : v) dat += fmt::format(" {}", x);
        const auto a = aggregate(v);
        dat += fmt::format(" {} {} {}", a.mean, a.mean - 1.96 * a.stddev, a.mean + 1.96 * a.stddev);
      }
      dat += "\n";
    }
    if (eps_switch_row < 0) eps_switch = -1;  // no change of ε in the curve
    write_atomic(plots / "learning_curve.dat", dat);
    std::string body =
        fmt::format("set multiplot layout {},1 title 'Sarsa(λ) learning curve on the test scenarios ({} seeds)'\n",
                    panels.size(), o.seeds);
    const int per = o.seeds + 3;
    for (std::size_t pi = 0; pi < panels.size(); ++pi) {
      const int base = 2 + static_cast<int>(pi) * per;
      body += fmt::format("set xlabel 'episode'\nset ylabel {}\n", gp_quote(panels[pi].second));
      body += eps_switch > 0 ? fmt::format(
                                   "set arrow 1 from {0}, graph 0 to {0}, graph 1 nohead dt 2 lc rgb '#aa0000'\n"
                                   "set label 1 'ε → 0' at {0}, graph 0.92 offset 0.5,0 tc rgb '#aa0000'\n",
                                   eps_switch)
                             : std::string();
      body += fmt::format(
          "plot 'learning_curve.dat' using 1:{}:{} with filledcurves lc rgb '#c6dbef' title 'mean ± 1.96 sd'",
          base + o.seeds + 1, base + o.seeds + 2);
      for (int k = 0; k < o.seeds; ++k)
        body += fmt::format(", '' using 1:{} with lines lw 1 lc rgb '#9ecae1' dt {} title 'seed {}'", base + k, k + 2,
                            k + 1);
      body += fmt::format(", '' using 1:{} with lines lw 2.5 lc rgb '#08519c' title 'mean'\n", base + o.seeds);
      body += "unset arrow 1\nunset label 1\n";
    }
    body += "unset multiplot\n";
    render_plot(plots, "learning_curve", body, 1000, 300 * static_cast<int>(panels.size()) + 80);
  }
  // 2. cool-down and warm-up: T_e against time for RL, the best of each family and the oracle.
  const auto& S = P->state_space();
  const bool has_cabin_state = S.find("T_c") && S.find("T_m") && S.find("T_amb");
  const bool has_te =
      std::find(P->reward_info_names().begin(), P->reward_info_names().end(), "T_e") != P->reward_info_names().end();
  if (has_cabin_state && has_te) {
    std::vector<std::pair<std::string, std::vector<double>>> starts;
    std::vector<double> cool(S.size()), warm(S.size());
    for (std::size_t i = 0; i < S.size(); ++i) cool[i] = warm[i] = std::clamp(20.0, S[i].min, S[i].max);
    cool[*S.find("T_c")] = 45;
    cool[*S.find("T_m")] = 45;
    cool[*S.find("T_amb")] = 20;
    warm[*S.find("T_c")] = 5;
    warm[*S.find("T_m")] = 5;
    warm[*S.find("T_amb")] = 5;
    starts.emplace_back("cooldown", cool);
    starts.emplace_back("warmup", warm);
    std::size_t best_seed = 0;
    for (std::size_t k = 0; k < seeds_eval.size(); ++k)
      if (seeds_eval[k].at("mean_reward").mean > seeds_eval[best_seed].at("mean_reward").mean) best_seed = k;
    std::vector<std::pair<std::string, std::string>> who;  // label, spec
    who.emplace_back(fmt::format("rl (seed {})", best_seed + 1), "policy:" + policy[best_seed].string());
    for (const auto& [fam, b] : best) {
      const EvalSummary* e = b.first;
      if (b.second && (!e || b.second->at("mean_reward").mean > e->at("mean_reward").mean)) e = b.second;
      if (!e) continue;
      const auto base = e->controller.substr(0, e->controller.find('@'));
      who.emplace_back(e->controller,
                       e->controller.find("@tuned") != std::string::npos ? base + "@" + tuned[base].string() : base);
    }
    double lo = 23, hi = 25;
    try {
      auto band = P->config().resolved["reward"]["comfort_band"];
      if (band && band.IsSequence() && band.size() == 2) lo = band[0].as<double>(), hi = band[1].as<double>();
    } catch (const std::exception&) {}
    for (const auto& [label, x0] : starts) {
      std::vector<Trajectory> trs;
      for (const auto& [name, spec] : who) {
        auto c = make_controller(*P, spec);
        trs.push_back(trace(*P, *c.controller, name, x0, "T_e"));
      }
      if (optimal) trs.push_back(trace(*P, *optimal, "optimal (DP)", x0, "T_e"));
      std::string dat = "# minutes";
      for (const auto& t : trs) dat += " " + gp_quote(t.name);
      dat += "\n";
      for (std::size_t i = 0; i < trs.front().t.size(); ++i) {
        dat += fmt::format("{}", trs.front().t[i]);
        for (const auto& t : trs) dat += fmt::format(" {}", i < t.value.size() ? t.value[i] : std::nan(""));
        dat += "\n";
      }
      write_atomic(plots / (label + ".dat"), dat);
      std::string body = fmt::format(
          "set title {}\nset xlabel 'time (min)'\nset ylabel 'equivalent temperature T_e (°C)'\n"
          "set object 1 rect from graph 0, first {} to graph 1, first {} fc rgb '#d9f0d3' fs solid 0.6 noborder "
          "behind\n"
          "plot ",
          gp_quote(fmt::format("{}: cabin {:g} °C, interior {:g} °C, ambient {:g} °C (comfort band shaded)",
                               label == "cooldown" ? "Cool-down" : "Warm-up", x0[*S.find("T_c")], x0[*S.find("T_m")],
                               x0[*S.find("T_amb")])),
          lo, hi);
      for (std::size_t k = 0; k < trs.size(); ++k)
        body += fmt::format("{}'{}.dat' using 1:{} with lines lw {} title {} noenhanced", k ? ", " : "", label, k + 2,
                            k == 0 ? 2.5 : 1.5, gp_quote(trs[k].name));
      body += "\n";
      render_plot(plots, label, body);
    }
  }
  // 3. learning-rate sensitivity: mean test reward over episodes [E/2, E] of short runs against α.
  if (o.alpha) {
    const long E = o.quick ? 400 : 2000, every = o.quick ? 100 : 100;
    SweepSpec s;
    s.problem_file = o.problem_file;
    s.sets = o.sets;
    put_set(s.sets, fmt::format("solver.episodes={}", E));
    s.grid.push_back(parse_grid("solver.alpha=0.001,0.002,0.005,0.01,0.02,0.05,0.1"));
    s.seeds = o.quick ? 2 : o.seeds;
    s.eval_every = every;
    s.threads = threads;
    s.out = o.out / "alpha";
    auto res = run_sweep(ctx, s);
    std::map<std::string, std::vector<double>> per_alpha;
    for (const auto& r : res) {
      if (r.diverged) continue;
      auto c = read_numeric_csv(r.dir / "learning_curve.csv");
      const int col = c.col("mean_reward_mean");
      std::vector<double> v;
      for (const auto& row : c.rows)
        if (row[0] >= static_cast<double>(E / 2) && row[0] <= static_cast<double>(E)) v.push_back(row[col]);
      per_alpha[r.settings.at("solver.alpha")].push_back(aggregate(v).mean);
    }
    std::string dat = "# alpha mean ci95\n";
    nlohmann::json aj = nlohmann::json::array();
    for (const auto& a : s.grid.front().values) {
      if (per_alpha[a].empty()) {  // every seed diverged at this rate
        aj.push_back({{"alpha", std::stod(a)}, {"diverged", true}});
        continue;
      }
      const auto g = aggregate(per_alpha[a]);
      dat += fmt::format("{} {} {}\n", a, g.mean, g.ci95);
      aj.push_back(
          {{"alpha", std::stod(a)}, {"mean_reward", g.mean}, {"ci95", g.ci95}, {"seeds", per_alpha[a].size()}});
    }
    write_atomic(plots / "alpha.dat", dat);
    write_json((o.out / "alpha.json").string(), aj);
    render_plot(
        plots, "alpha",
        fmt::format("set title 'Learning-rate sensitivity: mean test reward over episodes {}–{} ({} seeds, 95 % CI)'\n"
                    "set logscale x\nset offsets graph 0.05, graph 0.05, 0, 0\nset xlabel 'learning rate α'\nset "
                    "ylabel 'mean reward per step'\nset key off\n"
                    "plot 'alpha.dat' using 1:2:3 with yerrorlines lw 2 pt 7 lc rgb '#08519c'\n",
                    E / 2, E, s.seeds));
  }
  // 4. energy-comfort front: RL for log10 w = 3 ... 4.5, controllers as labelled points.
  if (o.front && has_cabin_state) {
    SweepSpec s;
    s.problem_file = o.problem_file;
    s.sets = sets;
    std::string ws;
    for (int i = 0; i <= 15; ++i) ws += fmt::format("{}{:.6g}", i ? "," : "", std::pow(10.0, 3.0 + 0.1 * i));
    s.grid.push_back(parse_grid("reward.energy_weight=" + ws));
    s.seeds = 1;
    s.threads = threads;
    s.out = o.out / "front";
    auto pts = summarise(run_sweep(ctx, s));
    struct Pt {
      double power, comfort;
      std::string label;
    };
    std::vector<Pt> rl;
    for (const auto& p : pts)
      if (p.figures.count("comfort_fraction") && p.figures.count("mean_hvac_power_kw"))
        rl.push_back({p.figures.at("mean_hvac_power_kw").mean, 100 * p.figures.at("comfort_fraction").mean,
                      fmt::format("10^{{{:.1f}}}", std::log10(std::stod(p.settings.at("reward.energy_weight"))))});
    std::sort(rl.begin(), rl.end(), [](const Pt& a, const Pt& b) { return a.power < b.power; });
    std::string dat = "# RL: power_kw comfort_pct label\n";
    for (const auto& p : rl) dat += fmt::format("{} {} \"{}\"\n", p.power, p.comfort, p.label);
    dat += "\n\n# Pareto front\n";
    double best_c = -1;
    for (const auto& p : rl)
      if (p.comfort > best_c) {
        best_c = p.comfort;
        dat += fmt::format("{} {}\n", p.power, p.comfort);
      }
    dat += "\n\n# controllers\n";
    for (const auto& r : rows) {
      if (r.controller.rfind("rl", 0) == 0 || learned.count(r.controller)) continue;
      dat += fmt::format("{} {} \"{}\"\n", r.at("mean_hvac_power_kw").mean, 100 * r.at("comfort_fraction").mean,
                         r.controller);
    }
    write_atomic(plots / "front.dat", dat);
    render_plot(
        plots, "front",
        "set title 'Energy–comfort trade-off on the test scenarios'\nset xlabel 'mean HVAC power (kW)'\n"
        "set ylabel 'time in comfort (%)'\n"
        "plot 'front.dat' index 0 using 1:2 with points pt 7 ps 1.2 lc rgb '#08519c' title 'RL, log_{10} w = 3 … 4.5', "
        "'' index 0 using 1:2:3 with labels offset 0,1 font ',8' notitle, "
        "'' index 1 using 1:2 with lines lw 2 lc rgb 'black' title 'Pareto front (RL)', "
        "'' index 2 using 1:2 with points pt 5 ps 1 lc rgb '#cb181d' title 'hand-coded (untuned, @tuned)', "
        "'' index 2 using 1:2:3 with labels offset 0,-1 font ',7' tc rgb '#cb181d' noenhanced notitle\n",
        1100, 750);
  }

  // 5. solver benchmark: test reward against training CPU time and environment steps.
  if (!entries.empty()) bench_plot(plots, entries);

  fmt::print("{}", md);
  if (!entries.empty()) fmt::print("\n{}", read_file(o.out / "solvers.md"));
  fmt::print("\nwrote {}: results.json, scenarios.csv, table.md, {}resolved.yaml, plots/ ({:.0f} s)\n", o.out.string(),
             entries.empty() ? "" : "solvers.md, ", seconds_since(t0));
}

}  // namespace mdp::app
