// Stage 3 of `mdp compare`: every row of the plan on the test scenarios, with what it is (its
// kind), its family and what its evaluation cost.
#include <atomic>
#include <chrono>

#include <fmt/format.h>

#include "compare_stages.hpp"
#include "mdp/controller_spec.hpp"
#include "mdp/evaluate.hpp"
#include "mdp/registry.hpp"

namespace mdp::app {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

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

/// Measures a controller's own compute time per decision (an MPC's: BOPTEST's time ratio is this
/// over the control step). Clones share the totals.
class TimedController final : public Controller {
 public:
  struct Totals {
    std::atomic<long long> nanoseconds{0}, decisions{0};
  };
  TimedController(std::unique_ptr<Controller> inner, std::shared_ptr<Totals> totals)
      : inner_(std::move(inner)), totals_(std::move(totals)) {}
  std::size_t act(const Observation& obs) override {
    const auto t0 = Clock::now();
    const auto a = inner_->act(obs);
    totals_->nanoseconds += std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - t0).count();
    ++totals_->decisions;
    return a;
  }
  void reset() override { inner_->reset(); }
  std::unique_ptr<Controller> clone() const override {
    return std::make_unique<TimedController>(inner_->clone(), totals_);
  }

 private:
  std::unique_ptr<Controller> inner_;
  std::shared_ptr<Totals> totals_;
};

/// Where the rows run: the nominal model, or each test scenario on its own perturbed plant.
struct RowEvaluator {
  const ComparePlan& plan;
  const PlantEntry& plant;

  /// A controller spec (NAME, NAME@FILE, policy:FILE) built on `p` (the nominal model: what the
  /// controller knows), on the test scenarios; timed, and per decision for a model-predictive one.
  EvalSummary run(const Problem& p, const std::string& spec, const std::string& name, RowInfo& info) const {
    const auto t0 = Clock::now();
    auto c = make_controller(p, spec);
    const auto base = spec.substr(0, spec.find('@'));
    const bool timed = spec.rfind("policy:", 0) != 0 && p.controller_traits(base).model_predictive;
    return run(p, std::move(c), name, info, timed, t0);
  }

  /// The same for a built controller (a learner's policy); `timed`: per decision too.
  EvalSummary run(const Problem& p, NamedController c, const std::string& name, RowInfo& info, bool timed = false,
                  Clock::time_point t0 = Clock::now()) const {
    std::shared_ptr<TimedController::Totals> totals;
    if (timed) {
      totals = std::make_shared<TimedController::Totals>();
      c.controller = std::make_unique<TimedController>(std::move(c.controller), totals);
    }
    auto s = plant.mismatch
                 ? evaluate_on_plants(plant.problems, *c.controller, name.empty() ? c.name : name, p.test_scenarios(),
                                      plan.threads)
                 : evaluate(p, *c.controller, name.empty() ? c.name : name, p.test_scenarios(), plan.threads);
    info.eval_seconds = seconds_since(t0);
    if (totals && totals->decisions > 0)
      info.decision_seconds = 1e-9 * static_cast<double>(totals->nanoseconds) / static_cast<double>(totals->decisions);
    return s;
  }

  /// The oracle's row: solved on the nominal model in the run stage, or re-solved on each plant.
  void add_oracle(const RunOutputs& run, CompareResults& out) const {
    if (!run.oracle) return;
    if (!plant.mismatch) {
      out.add(run.oracle->rollout, {RowKind::oracle, {}, {}, run.oracle->wall_seconds});
      return;
    }
    const auto t0 = Clock::now();
    const auto& plants = plant.problems;
    const ScenarioController solve_on_plant = [&](std::size_t i) {
      return plants[i]->registry().make_controller(*plants[i], plan.oracle->node());
    };
    auto s = evaluate_on_plants(plants, solve_on_plant, "optimal", plan.problem->test_scenarios(), plan.threads);
    out.add(std::move(s), {RowKind::oracle, {}, {}, seconds_since(t0)});
  }
};

/// A learner's seed rows, then its mean row first: `rl`, rl-seed1, ... (the order the table had).
void add_learner(const RowEvaluator& ev, const RunOutputs& run, const LearnerEntry& l, const Problem& problem,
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
    RowInfo info;
    seeds.push_back(ev.run(problem, run.policy_of(problem, l.dirs[k]), label, info));
    cost.push_back(info.eval_seconds);
  }
  double total = 0;
  for (double c : cost) total += c;
  out.add(mean_over(seeds, l.name), {RowKind::learned_mean, {}, {}, total});
  for (std::size_t k = 0; k < seeds.size(); ++k) out.add(std::move(seeds[k]), {RowKind::learned, {}, {}, cost[k]});
}

/// Every row of the plan on one plant entry (imported rows: on the nominal model only).
CompareResults evaluate_rows(const ComparePlan& plan, const RunOutputs& run, const PlantEntry& plant) {
  const auto& P = *plan.problem;
  const RowEvaluator ev{plan, plant};
  CompareResults out;
  if (!plan.learners.empty()) add_learner(ev, run, plan.learners.front(), P, nullptr, out);
  std::vector<EvalSummary> rl_seeds(out.rows.begin() + (out.rows.empty() ? 0 : 1), out.rows.end());
  for (std::size_t i = 1; i < plan.learners.size(); ++i) {
    const auto& l = plan.learners[i];
    const Problem& lp = l.source == LearnerEntry::Source::tuned ? *run.tuned_learner : *l.problem;
    add_learner(ev, run, l, lp, l.trains ? nullptr : &rl_seeds, out);
  }
  ev.add_oracle(run, out);
  const auto add = [&](const std::string& spec, const std::string& name, RowKind kind, const std::string& family) {
    RowInfo info{kind, P.controller_family(family), {}, 0, 0};
    auto s = ev.run(P, spec, name, info);
    out.add(std::move(s), info);
  };
  for (const auto& n : plan.reference_controllers) add(n, {}, RowKind::reference, n);
  for (const auto& n : plan.controllers) add(n, {}, RowKind::controller, n);
  for (const auto& t : plan.tunings) add(t.controller + "@" + t.file.string(), {}, RowKind::tuned, t.controller);
  for (const auto& p : run.parity)
    add(p.tune.controller + "@" + p.tune.file.string(), p.tune.controller + "@parity", RowKind::parity,
        p.tune.controller);
  if (plant.mismatch) return out;
  for (const auto& e : plan.imports)
    for (auto& s : read_included_rows(plan, e)) {
      if (out.find(s.controller))
        throw Error(
            fmt::format("--include {}: row '{}' is already a row of this run", e.results.string(), s.controller));
      out.add(std::move(s), {RowKind::imported, {}, e.results.string(), 0, 0});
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
    if (plant.mismatch)
      fmt::print(stderr, "compare: evaluating every row on the plants at mismatch {} ...\n", *plant.mismatch);
    out.push_back(evaluate_rows(plan, run, plant));
  }
  return out;
}

}  // namespace mdp::app
