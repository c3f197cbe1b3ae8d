// Stage 4 of `mdp compare`, its tables: results.json, scenarios.csv, table.md and the solver
// benchmark's solvers.md. Which KPIs the table shows and which figure ranks the rows come from the
// problem's report spec.
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include <fmt/format.h>

#include "compare_groups.hpp"
#include "compare_solvers.hpp"
#include "compare_stages.hpp"
#include "mdp/io.hpp"
#include "report.hpp"

namespace mdp::app {
namespace {

std::string fmt_ci(const Aggregate& a, double scale = 1.0) {
  return fmt::format("{:.3g} ± {:.2g}", a.mean * scale, a.ci95 * scale);
}

/// A KPI cell: mean ± CI, or for a `total` column the sum over the scenarios.
std::string table_cell(const EvalSummary& row, const ReportFigure& column) {
  const auto& a = row.at(column.figure);
  if (!column.total) return fmt_ci(a, column.scale);
  return fmt::format("{:.4g}", a.mean * column.scale * static_cast<double>(row.scenarios.size()));
}

/// The relative improvement of RL over each family's best rows: a markdown table and its JSON.
std::pair<std::string, nlohmann::json> improvement(const ComparePlan& plan, const CompareResults& res) {
  if (plan.learners.empty()) return {"", nlohmann::json::object()};  // (no learner: nothing to compare)
  const auto& objective = plan.problem->objective();
  const auto& by = objective.figure;
  const double r_rl = res.rows.front().at(by).mean;
  // (oriented: positive when rl is better, for a minimised figure too)
  const auto gain = [&](double rb) { return (objective.score(r_rl) - objective.score(rb)) / std::fabs(rb); };
  std::string md =
      "| family | best untuned | R_b | (R_rl − R_b)/|R_b| | best tuned | R_b | (R_rl − R_b)/|R_b| "
      "|\n|---|---|---|---|---|---|---|\n";
  nlohmann::json j = nlohmann::json::object();
  for (const auto& b : family_bests(plan, res)) {
    auto cell = [&](const EvalSummary* e, const char* key) -> std::array<std::string, 3> {
      if (!e) return {"—", "—", "—"};
      const double rb = e->at(by).mean;
      j[b.family][key] = {{"controller", e->controller}, {by, rb}, {"rl_improvement", gain(rb)}};
      return {e->controller, fmt::format("{:.4f}", rb), fmt::format("{:+.1f} %", 100.0 * gain(rb))};
    };
    const auto u = cell(b.untuned, "untuned"), t = cell(b.tuned, "tuned");
    md += fmt::format("| {} | {} | {} | {} | {} | {} | {} |\n", b.family, u[0], u[1], u[2], t[0], t[1], t[2]);
  }
  return {md, j};
}

/// What a perturbed level's rows ran on: the relative width and the keys with their families.
nlohmann::json plant_json(const Problem& p, double level) {
  nlohmann::json keys = nlohmann::json::array();
  static const char* const families[] = {"uniform", "normal", "fitted"};
  for (const auto& v : p.plant_variation()) {
    keys.push_back(
        {{"key", "transition." + v.key}, {"family", families[static_cast<int>(v.family)]}, {"nominal", v.nominal}});
    if (v.family == PlantVariation::Family::fitted) keys.back()["sd"] = v.sd();
  }
  return {{"mismatch", level},
          {"level", plant_level_text(p.plant_variation(), level)},
          {"plants", "one per test scenario, drawn from the scenario's seed"},
          {"variation", keys},
          {"oracle", "re-solved on each plant"}};
}

nlohmann::json results_json(const ComparePlan& plan, const RunOutputs& run, const CompareResults& res,
                            const Score& score) {
  auto j = report_json(*plan.problem, res.rows, "test");
  for (std::size_t i = 0; i < res.rows.size(); ++i) {
    auto& c = j["controllers"][i];
    c["kind"] = to_string(res.info[i].kind);
    if (!res.info[i].source.empty()) c["source"] = res.info[i].source;
    if (score.defined) c["normalised_score"] = score.of(res.rows[i]);
  }
  if (run.oracle && !plan.plant_level) j["optimal_grid_estimate"] = run.oracle->grid_estimate;
  if (!plan.no_oracle.empty()) j["optimal_missing"] = plan.no_oracle;
  j["worst_step_reward"] = score.worst;
  const auto& objective = plan.problem->objective();
  j["rank_by"] = objective.figure;
  j["objective"] = {{"figure", objective.figure}, {"direction", objective.direction()}};
  j["rl_improvement"] = improvement(plan, res).second;
  nlohmann::json eval = nlohmann::json::object();
  for (std::size_t i = 0; i < res.rows.size(); ++i)
    if (res.info[i].kind != RowKind::imported) eval[res.rows[i].controller] = res.info[i].eval_seconds;
  j["timing_seconds"] = {{"train_and_tune", run.train_seconds},
                         {"optimal", run.oracle ? run.oracle->wall_seconds : 0.0},
                         {"evaluation", eval}};
  // Model-predictive rows: compute per decision, and BOPTEST's time ratio (it over the control step).
  for (std::size_t i = 0; i < res.rows.size(); ++i)
    if (res.info[i].decision_seconds > 0)
      j["timing_seconds"]["decision"][res.rows[i].controller] = {
          {"per_decision", res.info[i].decision_seconds},
          {"time_ratio", res.info[i].decision_seconds / plan.problem->dt()}};
  if (plan.plant_level) j["plant"] = plant_json(*plan.problem, *plan.plant_level);
  return j;
}

/// The results table: the report spec's KPI columns, rows worst first by rank_by.
std::string table_md(const ComparePlan& plan, const RunOutputs& run, const CompareResults& res, const Score& score) {
  const auto& P = *plan.problem;
  const auto& spec = P.report();
  std::string md = fmt::format("# {} — results on the {} test scenarios\n\n", P.name(), P.test_scenarios().size());
  md += "Mean ± 95 % confidence interval over the test scenarios (for `rl`: the per-scenario mean over seeds).\n";
  if (!spec.note.empty()) md += spec.note + "\n";
  md += "\n";
  if (spec.table.empty()) {
    md += "```\n" + report_table(P, res.rows) + "```\n";
  } else {
    std::vector<const EvalSummary*> sorted;
    for (const auto& r : res.rows) sorted.push_back(&r);
    std::stable_sort(sorted.begin(), sorted.end(), [&](const EvalSummary* a, const EvalSummary* b) {
      const auto& o = P.objective();  // (the paper sorts worst first)
      return o.score(a->at(o.figure).mean) < o.score(b->at(o.figure).mean);
    });
    std::string head = "| agent |", rule = "|---|";
    for (const auto& c : spec.table) head += fmt::format(" {} |", c.label), rule += "---|";
    if (score.defined) head += " normalised score |", rule += "---|";
    md += head + "\n" + rule + "\n";
    for (const auto* r : sorted) {
      // (fmt::format, not "literal" + string: GCC 12 warns falsely (-Wrestrict) on that)
      md += fmt::format("| {} |", r->controller);
      for (const auto& c : spec.table) md += fmt::format(" {} |", table_cell(*r, c));
      if (score.defined) md += fmt::format(" {:.3f} |", score.of(*r));
      md += "\n";
    }
  }
  if (!plan.learners.empty()) {
    md += "\nRelative improvement of RL over the best controller of each family, `(R_rl − R_b)/|R_b|`";
    if (P.objective().figure != kMeanReward) md += fmt::format(" (R: {})", P.objective().figure);
    md += ":\n\n" + improvement(plan, res).first;
  }
  if (run.oracle && plan.plant_level) {
    md += fmt::format(
        "\nEvery row ran on perturbed plants ({}, one per test scenario); `optimal` is the dynamic-programming "
        "oracle re-solved on each scenario's plant.",
        plant_level_text(plan.problem->plant_variation(), *plan.plant_level));
    if (score.defined)
      md += fmt::format(" Normalised score: (R − R_worst)/(R_optimal − R_worst), R_worst = {:.4f}.", score.worst);
    md += "\n";
  } else if (run.oracle) {
    md += fmt::format(
        "\n`optimal` is the dynamic-programming oracle's rollout (a lower bound on the optimum); its grid "
        "estimates {:.4f}.",
        run.oracle->grid_estimate);
    if (score.defined)
      md += fmt::format(" Normalised score: (R − R_worst)/(R_optimal − R_worst), R_worst = {:.4f}.", score.worst);
    md += "\n";
  } else if (!plan.no_oracle.empty()) {
    md += fmt::format("\nNo `optimal` row: {}.\n", plan.no_oracle);
  }
  return md;
}

bool is_time_key(const std::string& k) { return k.size() > 8 && k.compare(k.size() - 8, 8, "_seconds") == 0; }

void hoist_times(nlohmann::json& node, const nlohmann::json::json_pointer& at, nlohmann::json& timing) {
  if (node.is_object()) {
    for (auto it = node.begin(); it != node.end();) {
      if (is_time_key(it.key())) {
        timing[at / it.key()] = *it;
        it = node.erase(it);
      } else {
        hoist_times(*it, at / it.key(), timing);
        ++it;
      }
    }
  } else if (node.is_array()) {
    for (std::size_t i = 0; i < node.size(); ++i) hoist_times(node[i], at / i, timing);
  }
}

/// Moves every `*_seconds` entry outside `timing_seconds` to the same path under it, so two runs with
/// the same seeds write equal JSON apart from that one key.
nlohmann::json timings_under_one_key(nlohmann::json j) {
  auto timing = j["timing_seconds"];
  j.erase("timing_seconds");
  hoist_times(j, nlohmann::json::json_pointer(), timing);
  j["timing_seconds"] = timing;
  return j;
}

std::string interval_md(const stats::Interval& i) {
  return fmt::format("{:.3f} [{:.3f}, {:.3f}]", i.estimate, i.lo, i.hi);
}

/// rl@tuned against every tuned row: the paired difference and whether it wins.
std::string duels_md(const CompareResults& res, const CompareStatistics& st, const std::string& figure) {
  if (!st.tuned_learner || st.duels.empty()) return "";
  int won = 0;
  for (const auto& d : st.duels) won += d.won ? 1 : 0;
  std::string md = fmt::format(
      "\n`rl@tuned` against every tuned row: the paired per-scenario difference of the {} (rl@tuned's seed k minus "
      "the row), estimate [95 % stratified bootstrap interval]; it wins where the whole interval is above 0. "
      "**It wins {} of {}.**\n\n| row | difference | wins |\n|---|---|---|\n",
      figure, won, st.duels.size());
  for (const auto& d : st.duels)
    md += fmt::format("| {} | {:+.4f} [{:+.4f}, {:+.4f}] | {} |\n", res.rows[d.rival].controller, d.difference.estimate,
                      d.difference.lo, d.difference.hi, d.won ? "yes" : "no");
  return md;
}

/// table.md's statistics: every row's mean, IQM, median and optimality gap with intervals, and
/// P(learner > each family's best tuned row).
std::string statistics_md(const ComparePlan& plan, const CompareResults& res, const CompareStatistics& st) {
  std::string md = fmt::format(
      "\nStatistics of the {} over seeds × test scenarios: estimate [95 % stratified bootstrap interval, {} "
      "resamples, seed {}] (docs/statistics.md).\n\n| row | seeds | mean | IQM | median |{}\n|---|---|---|---|---|{}\n",
      st.figure, st.bootstrap.resamples, st.bootstrap.seed, st.normalised ? " optimality gap |" : "",
      st.normalised ? "---|" : "");
  for (std::size_t i = 0; i < res.rows.size(); ++i) {
    const auto& r = st.rows[i];
    md += fmt::format("| {} | {} | {} | {} | {} |", res.rows[i].controller, r.runs.size(), interval_md(r.mean),
                      interval_md(r.iqm), interval_md(r.median));
    md += st.normalised ? fmt::format(" {} |\n", interval_md(r.optimality_gap)) : std::string("\n");
  }
  md += duels_md(res, st, plan.problem->objective().figure);
  std::vector<std::size_t> tuned;  // each family's best tuned row
  for (const auto& b : family_bests(plan, res))
    if (b.tuned) tuned.push_back(static_cast<std::size_t>(b.tuned - res.rows.data()));
  if (tuned.empty()) return md;
  md +=
      "\nProbability of improvement P(learner > row), paired per scenario (ties count ½), against each family's "
      "best tuned row:\n\n| learner |";
  std::string rule = "|---|";
  for (auto b : tuned) md += fmt::format(" {} |", res.rows[b].controller), rule += "---|";
  md += "\n" + rule + "\n";
  for (std::size_t a = 0; a < res.rows.size(); ++a) {
    if (res.info[a].kind != RowKind::learned_mean) continue;
    md += fmt::format("| {} |", res.rows[a].controller);
    for (auto b : tuned) md += fmt::format(" {} |", interval_md(st.improvement[a][b]));
    md += "\n";
  }
  return md;
}

/// Sums costs, where an unknown (negative) count makes the sum unknown.
double add_count(double sum, double c) { return c >= 0 && sum >= 0 ? sum + c : -1; }

BenchEntry learning_entry(const LearnerEntry& l, const RunOutputs& run, const CompareResults& res,
                          const std::string& figure) {
  BenchEntry e;
  e.row = l.name;
  e.summary = res.find(l.name);
  e.cost.wall_seconds = e.cost.cpu_seconds = e.total.wall_seconds = e.total.cpu_seconds = 0;
  e.cost.env_steps = e.total.env_steps = e.cost.episodes = e.total.episodes = 0;
  for (std::size_t k = 0; k < l.dirs.size(); ++k) {
    e.seed_rewards.push_back(res.find(fmt::format("{}-seed{}", l.name, k + 1))->at(figure).mean);
    e.runs.push_back(read_training(run.training(l.dirs[k]).log, read_cost(l.dirs[k] / "train_cost.json"), figure));
    const auto& t = e.runs.back().total;
    e.total.wall_seconds += t.wall_seconds;  // NaN when a seed's cost is unknown: the sum is unknown
    e.total.cpu_seconds += t.cpu_seconds;
    e.total.env_steps = add_count(e.total.env_steps, t.env_steps);
    e.total.episodes = add_count(e.total.episodes, t.episodes);
  }
  const double n = static_cast<double>(l.dirs.size());
  e.cost.wall_seconds = e.total.wall_seconds / n;
  e.cost.cpu_seconds = e.total.cpu_seconds / n;
  e.cost.env_steps = e.total.env_steps >= 0 ? e.total.env_steps / n : -1;
  e.cost.episodes = e.total.episodes >= 0 ? e.total.episodes / n : -1;
  e.reward = aggregate(e.seed_rewards);
  if (!l.trains) e.note = "the problem's own solver: the same trainings (rl/seed<k>) and figures as the `rl` rows.";
  return e;
}

BenchEntry tuning_entry(const ComparePlan& plan, const CompareResults& res) {
  const auto& objective = plan.problem->objective();
  BenchEntry e;
  e.total.wall_seconds = e.total.cpu_seconds = 0;
  e.total.env_steps = e.total.evaluations = 0;
  for (const auto& t : plan.tunings) {
    const auto* r = res.find(t.controller + "@tuned");
    const auto c = read_cost(t.cost_file);
    e.total.wall_seconds += c.wall_seconds;
    e.total.cpu_seconds += c.cpu_seconds;
    e.total.env_steps = add_count(e.total.env_steps, c.env_steps);
    e.total.evaluations = add_count(e.total.evaluations, c.evaluations);
    if (!e.summary || objective.better(r->at(objective.figure).mean, e.summary->at(objective.figure).mean)) {
      e.summary = r;
      e.cost = c;
    }
  }
  if (e.summary) {
    e.row = e.summary->controller;
    e.reward = e.summary->at(objective.figure);
  } else {
    e.reward.mean = e.reward.ci95 = std::nan("");
    e.note = "no controller of this problem has parameters to tune.";
  }
  return e;
}

std::vector<BenchEntry> bench_entries(const ComparePlan& plan, const RunOutputs& run, const CompareResults& res,
                                      const Score& score) {
  std::vector<BenchEntry> out;
  for (const auto& b : plan.bench) {
    BenchEntry e;
    if (b.kind == BenchItem::Kind::learning) {
      e = learning_entry(plan.learners[b.learner], run, res, plan.problem->objective().figure);
    } else if (b.kind == BenchItem::Kind::tuning) {
      e = tuning_entry(plan, res);
    } else {
      e.row = "optimal";
      e.summary = res.find("optimal");  // (the oracle's row, not another reference)
      e.reward = e.summary->at(plan.problem->objective().figure);
      e.cost.wall_seconds = run.oracle->wall_seconds;
      e.cost.cpu_seconds = run.oracle->cpu_seconds;
      e.total = e.cost;
      e.note = "the dynamic-programming oracle: a model-based solve on a grid, no environment episodes.";
    }
    e.name = b.name;
    e.kind = std::string(to_string(b.kind));
    e.score = score.defined ? score.of_reward(e.reward.mean) : std::nan("");
    out.push_back(std::move(e));
  }
  return out;
}

/// The benchmark's objective (labelled as the learning curve labels it) and the table's other columns.
BenchFigures bench_figures(const Problem& p) {
  BenchFigures f{p.objective().figure, p.objective().figure, {}};
  for (const auto& c : p.report().learning_curve)
    if (c.figure == f.objective) f.label = c.label;
  for (const auto& c : p.report().table)
    if (c.figure != f.objective) f.columns.push_back(c);
  return f;
}

/// One tuned row's tuning cost: what it searched with and what that cost.
struct TuningCost {
  std::string row, kind, method;
  RunCost cost;
  double trainings = -1;                ///< learner: trainings run
  const ParityEntry* parity = nullptr;  ///< parity: its budget
};

double trainings_of(const std::filesystem::path& cost_file) {
  std::error_code ec;
  if (!std::filesystem::exists(cost_file, ec)) return -1;
  const auto j = nlohmann::json::parse(read_file(cost_file), nullptr, false);
  return j.is_object() && j.contains("trainings") && j["trainings"].is_number() ? j["trainings"].get<double>() : -1;
}

std::vector<TuningCost> tuning_costs(const ComparePlan& plan, const RunOutputs& run) {
  std::vector<TuningCost> out;
  if (const auto& lt = plan.learner_tuning) {
    const auto& o = lt->options;
    out.push_back(
        {"rl@tuned", "learner",
         fmt::format("successive halving: {} settings, eta {}, {} rungs to {} episodes, {} training scenarios",
                     o.first_rung, o.eta, o.rungs, o.max_episodes, o.train_scenarios),
         read_cost(lt->cost_file), trainings_of(lt->cost_file)});
  }
  for (const auto& t : plan.tunings)
    out.push_back({t.controller + "@tuned", "controller", fmt::format("NLopt, {} evaluations", plan.tune_evals),
                   read_cost(t.cost_file)});
  for (const auto& p : run.parity) {
    const bool steps = p.unit == "env_steps";
    TuningCost c{p.tune.controller + "@parity", "parity",
                 fmt::format("NLopt, {} evaluations (the learner tuning's {} at this controller's {} per evaluation)",
                             p.evals, steps ? "environment steps" : "CPU seconds", steps ? "steps" : "CPU"),
                 read_cost(p.tune.cost_file)};
    c.parity = &p;
    out.push_back(std::move(c));
  }
  return out;
}

nlohmann::json tuning_costs_json(const std::vector<TuningCost>& costs) {
  auto j = nlohmann::json::object();
  for (const auto& c : costs) {
    auto e = cost_json(c.cost);
    e["kind"] = c.kind;
    e["method"] = c.method;
    if (c.trainings >= 0) e["trainings"] = static_cast<long long>(c.trainings);
    if (c.parity) {  // (a `*_seconds` budget moves under timing_seconds with every time figure)
      e["budget_unit"] = c.parity->unit;
      e["budget_" + c.parity->unit] = c.parity->unit == "env_steps" ? nlohmann::json(std::llround(c.parity->budget))
                                                                    : nlohmann::json(c.parity->budget);
      e["budget_per_evaluation_" + c.parity->unit] = c.parity->per_evaluation;
      e["budget_evaluations"] = c.parity->evals;
    }
    j[c.row] = e;
  }
  return j;
}

std::string tuning_costs_md(const std::vector<TuningCost>& costs) {
  std::string md =
      "\n## Tuning costs\n\nEvery tuned row's search, side by side (on the training scenarios only; CPU seconds of "
      "the tuning threads). `@parity` rows re-tune the best tuned controllers with `rl@tuned`'s tuning budget "
      "(environment steps, or CPU seconds with --parity-budget cpu).\n\n| row | kind | method | CPU (s) | wall (s) | "
      "env steps |\n|---|---|---|---|---|---|\n";
  for (const auto& c : costs)
    md += fmt::format("| {} | {} | {} | {} | {} | {} |\n", c.row, c.kind, c.method,
                      std::isfinite(c.cost.cpu_seconds) ? fmt::format("{:.1f}", c.cost.cpu_seconds) : "—",
                      std::isfinite(c.cost.wall_seconds) ? fmt::format("{:.1f}", c.cost.wall_seconds) : "—",
                      c.cost.env_steps >= 0 ? fmt::format("{:.0f}", c.cost.env_steps) : "—");
  return md;
}

}  // namespace

Score score_of(const Problem& p, const CompareResults& res) {
  Score s;
  s.worst = p.reward().worst();
  for (std::size_t i = 0; i < res.rows.size(); ++i) {  // the best reference row by the mean reward
    const auto kind = res.info[i].kind;
    if ((kind == RowKind::oracle || kind == RowKind::reference) &&
        (!s.optimal || res.rows[i].at(kMeanReward).mean > s.optimal->at(kMeanReward).mean))
      s.optimal = &res.rows[i];
  }
  if (s.optimal && p.objective().normalisable()) {
    const double d = s.optimal->at(kMeanReward).mean - s.worst;
    s.defined = std::isfinite(d) && d != 0;
  }
  return s;
}

std::vector<FamilyBest> family_bests(const ComparePlan& plan, const CompareResults& res) {
  const auto& objective = plan.problem->objective();
  const auto& by = objective.figure;
  std::map<std::string, FamilyBest> best;
  for (std::size_t i = 0; i < res.rows.size(); ++i) {
    const auto kind = res.info[i].kind;
    if (kind != RowKind::controller && kind != RowKind::tuned) continue;
    auto& slot = best[res.info[i].family];
    slot.family = res.info[i].family;
    auto*& b = kind == RowKind::tuned ? slot.tuned : slot.untuned;
    if (!b || objective.better(res.rows[i].at(by).mean, b->at(by).mean)) b = &res.rows[i];
  }
  std::vector<FamilyBest> out;
  for (auto& [f, b] : best) out.push_back(b);
  return out;
}

std::string write_tables(const ComparePlan& plan, const RunOutputs& run, const CompareResults& res,
                         const CompareStatistics& st) {
  const auto& out = plan.options.out;
  const auto& P = *plan.problem;
  const auto score = score_of(P, res);
  auto j = results_json(plan, run, res, score);
  add_statistics_json(j, res, st);
  const auto entries = bench_entries(plan, run, res, score);
  const auto costs = tuning_costs(plan, run);
  std::string solvers_md;
  if (!entries.empty()) {
    const auto figures = bench_figures(P);
    j["solvers"] = bench_json(entries, figures);
    solvers_md = bench_markdown(entries, P.name(), P.test_scenarios().size(), figures);
    std::filesystem::create_directories(out / "plots");
    bench_plot(out / "plots", entries, figures);  // (its data are these entries)
  }
  if (!costs.empty()) {
    j["tuning_cost"] = tuning_costs_json(costs);
    if (solvers_md.empty()) solvers_md = fmt::format("# {} — tuning costs\n", P.name());
    solvers_md += tuning_costs_md(costs);
  }
  if (!solvers_md.empty() && !plan.plant_level) write_atomic(out / "solvers.md", solvers_md);
  if (P.report().groups) j["groups"] = groups_json(P, res.rows);
  write_json((out / "results.json").string(), timings_under_one_key(j));
  write_atomic(out / "scenarios.csv", report_csv(P, res.rows));
  const auto md = table_md(plan, run, res, score) + statistics_md(plan, res, st) + groups_md(P, res.rows);
  write_atomic(out / "table.md", md);
  return md;
}

}  // namespace mdp::app
