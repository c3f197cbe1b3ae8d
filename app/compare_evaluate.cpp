// Stage 3 of `mdp compare`: every row of the plan on the test scenarios, with what it is (its
// kind), its family and what its evaluation cost.
#include <chrono>

#include <fmt/format.h>

#include "compare_stages.hpp"
#include "mdp/controller_spec.hpp"

namespace mdp::app {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

/// The family of a controller name: the law without the sensor it names last ("bang-bang-avg" ->
/// "bang-bang" where `avg` is a sensor of the problem; "full-throttle" stays itself).
std::string family_of(const Problem& p, const std::string& name) {
  const auto base = name.substr(0, name.find('@'));
  const auto dash = base.rfind('-');
  if (dash == std::string::npos || !p.find_sensor(base.substr(dash + 1))) return base;
  return base.substr(0, dash);
}

/// Per-scenario mean over several evaluations of the same scenarios (a learner's mean row).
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

/// Evaluates a controller spec (NAME, NAME@FILE, policy:FILE) on `p`'s test scenarios, timed.
std::pair<EvalSummary, double> evaluate_spec(const Problem& p, const std::string& spec, const std::string& name,
                                             int threads) {
  const auto t0 = Clock::now();
  auto c = make_controller(p, spec);
  auto s = evaluate(p, *c.controller, name.empty() ? c.name : name, p.test_scenarios(), threads);
  return {std::move(s), seconds_since(t0)};
}

/// A learner's seed rows, then its mean row first: `rl`, rl-seed1, ... (the order the table had).
void add_learner(const ComparePlan& plan, const LearnerEntry& l, const Problem& problem,
                 const std::vector<EvalSummary>* shared, CompareResults& out) {
  std::vector<EvalSummary> seeds;
  std::vector<double> cost;
  for (std::size_t k = 0; k < l.dirs.size(); ++k) {
    const auto label = fmt::format("{}-seed{}", l.name, k + 1);
    if (shared) {  // the same trainings as `rl`: the same evaluations, under this name
      seeds.push_back((*shared)[k]);
      seeds.back().controller = label;
      cost.push_back(0);
      continue;
    }
    auto [s, secs] = evaluate_spec(problem, "policy:" + (l.dirs[k] / "policy.bin").string(), label, plan.threads);
    seeds.push_back(std::move(s));
    cost.push_back(secs);
  }
  double total = 0;
  for (double c : cost) total += c;
  out.add(mean_over(seeds, l.name), {RowKind::learned_mean, {}, {}, total});
  for (std::size_t k = 0; k < seeds.size(); ++k) out.add(std::move(seeds[k]), {RowKind::learned, {}, {}, cost[k]});
}

CompareResults evaluate_nominal(const ComparePlan& plan, const RunOutputs& run) {
  const auto& P = *plan.problem;
  CompareResults out;
  add_learner(plan, plan.learners.front(), P, nullptr, out);
  std::vector<EvalSummary> rl_seeds(out.rows.begin() + 1, out.rows.end());
  for (std::size_t i = 1; i < plan.learners.size(); ++i) {
    const auto& l = plan.learners[i];
    const Problem& lp = l.source == LearnerEntry::Source::tuned ? *run.tuned_learner : *l.problem;
    add_learner(plan, l, lp, l.trains ? nullptr : &rl_seeds, out);
  }
  if (run.oracle) out.add(run.oracle->rollout, {RowKind::oracle, {}, {}, run.oracle->wall_seconds});
  for (const auto& n : plan.controllers) {
    auto [s, secs] = evaluate_spec(P, n, {}, plan.threads);
    out.add(std::move(s), {RowKind::controller, family_of(P, n), {}, secs});
  }
  for (const auto& t : plan.tunings) {
    auto [s, secs] = evaluate_spec(P, t.controller + "@" + t.file.string(), {}, plan.threads);
    out.add(std::move(s), {RowKind::tuned, family_of(P, t.controller), {}, secs});
  }
  for (const auto& p : run.parity) {
    auto [s, secs] =
        evaluate_spec(P, p.tune.controller + "@" + p.tune.file.string(), p.tune.controller + "@parity", plan.threads);
    out.add(std::move(s), {RowKind::parity, family_of(P, p.tune.controller), {}, secs});
  }
  for (const auto& e : plan.imports)
    for (auto& s : read_included_rows(plan, e)) {
      if (out.find(s.controller))
        throw Error(
            fmt::format("--include {}: row '{}' is already a row of this run", e.results.string(), s.controller));
      out.add(std::move(s), {RowKind::imported, {}, e.results.string(), 0});
    }
  return out;
}

}  // namespace

const EvalSummary* CompareResults::find(const std::string& name) const {
  for (const auto& r : rows)
    if (r.controller == name) return &r;
  return nullptr;
}

void CompareResults::add(EvalSummary row, RowInfo row_info) {
  rows.push_back(std::move(row));
  info.push_back(std::move(row_info));
}

std::vector<CompareResults> evaluate_plan(const ComparePlan& plan, const RunOutputs& run) {
  std::vector<CompareResults> out;
  for (const auto& plant : plan.plants) {
    if (plant.mismatch != 0.0)
      throw Error(
          fmt::format("evaluation on a perturbed plant (mismatch {}) is not built yet (issue 18)", plant.mismatch));
    out.push_back(evaluate_nominal(plan, run));
  }
  return out;
}

}  // namespace mdp::app
