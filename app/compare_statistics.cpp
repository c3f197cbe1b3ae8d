// Stage 4 of `mdp compare`, its statistics (docs/statistics.md): per row the mean, IQM, median and
// optimality gap of the normalised score over seeds and test scenarios, each with a stratified
// bootstrap interval; the probability of improvement between rows; performance profiles.
#include <fmt/format.h>

#include "compare_stages.hpp"
#include "mdp/parallel.hpp"

namespace mdp::app {
namespace {

/// Each run's value of the statistics' figure: the normalised score of its mean reward (linear in
/// R, so the mean of the scores is the table's normalised score), or the figure itself.
struct Normaliser {
  Score score;
  double operator()(double r) const { return score.defined ? score.of_reward(r) : r; }
};

/// One seed's per-scenario values of `figure`, normalised.
std::vector<double> seed_values(const EvalSummary& row, const std::string& figure, const Normaliser& norm) {
  const auto k = row.index(figure);
  std::vector<double> v;
  v.reserve(row.scenarios.size());
  for (const auto& s : row.scenarios) v.push_back(norm(s.values[k]));
  return v;
}

/// A row's runs: a learner's mean row pools its seed rows (NAME-seed<k>); any other row is one seed.
stats::Runs runs_of(const ComparePlan& plan, const CompareResults& res, std::size_t i, const std::string& figure,
                    const Normaliser& norm) {
  stats::Runs runs;
  if (res.info[i].kind == RowKind::learned_mean)
    for (const auto& l : plan.learners)
      if (l.name == res.rows[i].controller)
        for (std::size_t k = 0; k < l.dirs.size(); ++k)
          runs.push_back(seed_values(*res.find(fmt::format("{}-seed{}", l.name, k + 1)), figure, norm));
  if (runs.empty()) runs.push_back(seed_values(res.rows[i], figure, norm));
  return runs;
}

stats::BootstrapOptions stream(const stats::BootstrapOptions& o, std::uint64_t id) {
  auto s = o;
  s.seed = derive_seed(o.seed, id);
  return s;
}

void row_statistics(RowStatistics& r, const stats::BootstrapOptions& o, std::size_t i, bool normalised,
                    std::span<const double> taus) {
  using S = stats::Statistic;
  r.mean = stats::bootstrap(r.runs, S::mean, stream(o, 4 * i));
  r.median = stats::bootstrap(r.runs, S::median, stream(o, 4 * i + 1));
  r.iqm = stats::bootstrap(r.runs, S::iqm, stream(o, 4 * i + 2));
  if (normalised) {
    r.optimality_gap = stats::bootstrap(r.runs, S::optimality_gap, stream(o, 4 * i + 3));
    r.profile = stats::performance_profile(r.runs, taus, stream(o, (std::uint64_t{1} << 40) + i));
  }
}

/// rl@tuned's seed rows minus `rival`, scenario by scenario, on `figure`.
stats::Runs paired_differences(const ComparePlan& plan, const CompareResults& res, const std::string& name,
                               const EvalSummary& rival, const Objective& objective) {
  stats::Runs runs;
  const auto& figure = objective.figure;
  const auto f = rival.index(figure);
  for (const auto& l : plan.learners)
    if (l.name == name)
      for (std::size_t k = 0; k < l.dirs.size(); ++k) {
        const auto& seed = *res.find(fmt::format("{}-seed{}", name, k + 1));
        std::vector<double> d(rival.scenarios.size());
        for (std::size_t i = 0; i < d.size(); ++i)
          d[i] = objective.score(seed.scenarios[i].values[f]) - objective.score(rival.scenarios[i].values[f]);
        runs.push_back(std::move(d));
      }
  return runs;
}

void duel_tuned_rows(const ComparePlan& plan, const CompareResults& res, CompareStatistics& st) {
  const std::string name = "rl@tuned";
  for (std::size_t i = 0; i < res.rows.size(); ++i)
    if (res.rows[i].controller == name && res.info[i].kind == RowKind::learned_mean) st.tuned_learner = i;
  if (!st.tuned_learner) return;
  const auto& objective = plan.problem->objective();
  for (std::size_t b = 0; b < res.rows.size(); ++b) {
    if (res.info[b].kind != RowKind::tuned) continue;
    Duel d;
    d.rival = b;
    d.difference = stats::bootstrap(paired_differences(plan, res, name, res.rows[b], objective), stats::Statistic::mean,
                                    stream(st.bootstrap, (std::uint64_t{1} << 42) + b));
    d.won = d.difference.estimate > 0 && d.difference.lo > 0;
    st.duels.push_back(d);
  }
}

}  // namespace

CompareStatistics compute_statistics(const ComparePlan& plan, const CompareResults& res) {
  CompareStatistics st;
  const Normaliser norm{score_of(*plan.problem, res)};
  st.normalised = norm.score.defined;
  const auto& objective = plan.problem->objective();
  st.figure = st.normalised ? "normalised_score" : objective.figure;
  const auto& figure = objective.figure;  // (the normalised score is of the objective's mean reward)
  st.bootstrap = {plan.options.bootstrap_resamples, plan.options.bootstrap_seed, 0.95};
  if (st.normalised) st.taus = stats::linspace(0.0, 1.0, 101);
  const std::size_t n = res.rows.size();
  st.rows.resize(n);
  for (std::size_t i = 0; i < n; ++i) st.rows[i].runs = runs_of(plan, res, i, figure, norm);
  parallel_for(n, plan.threads,
               [&](std::size_t i, int) { row_statistics(st.rows[i], st.bootstrap, i, st.normalised, st.taus); });
  // Every ordered pair, paired per scenario (every row has the same test scenarios).
  st.improvement.assign(n, std::vector<stats::Interval>(n));
  const auto pairs_seed = derive_seed(st.bootstrap.seed, std::uint64_t{1} << 41);
  parallel_for(n * n, plan.threads, [&](std::size_t ij, int) {
    const std::size_t a = ij / n, b = ij % n;
    if (a == b) return;
    auto o = st.bootstrap;
    o.seed = derive_seed(pairs_seed, ij);
    // P(a better than b): for a minimised figure, that b's values are the higher.
    st.improvement[a][b] = objective.maximise
                               ? stats::probability_of_improvement(st.rows[a].runs, st.rows[b].runs, true, o)
                               : stats::probability_of_improvement(st.rows[b].runs, st.rows[a].runs, true, o);
  });
  duel_tuned_rows(plan, res, st);
  return st;
}

nlohmann::json interval_json(const stats::Interval& i) { return {{"estimate", i.estimate}, {"ci95", {i.lo, i.hi}}}; }

void add_statistics_json(nlohmann::json& j, const CompareResults& res, const CompareStatistics& st) {
  j["bootstrap"] = {{"resamples", st.bootstrap.resamples},
                    {"seed", st.bootstrap.seed},
                    {"confidence", st.bootstrap.confidence},
                    {"of", st.figure},
                    {"scheme", "stratified: seeds with replacement, then scenarios within each seed"}};
  for (std::size_t i = 0; i < st.rows.size(); ++i) {
    auto& c = j["controllers"][i];
    const auto& r = st.rows[i];
    c["statistics_seeds"] = r.runs.size();
    c["mean_interval"] = interval_json(r.mean);
    c["iqm"] = interval_json(r.iqm);
    c["median"] = interval_json(r.median);
    if (st.normalised) c["optimality_gap"] = interval_json(r.optimality_gap);
    auto poi = nlohmann::json::object();
    for (std::size_t b = 0; b < st.rows.size(); ++b)
      if (b != i) poi[res.rows[b].controller] = interval_json(st.improvement[i][b]);
    c["probability_of_improvement"] = poi;
  }
  if (!st.tuned_learner) return;
  auto duels = nlohmann::json::object();
  bool all = !st.duels.empty();
  for (const auto& d : st.duels) {
    duels[res.rows[d.rival].controller] = {{"difference", interval_json(d.difference)}, {"won", d.won}};
    all = all && d.won;
  }
  j["tuned_learner_against_tuned"] = {{"row", res.rows[*st.tuned_learner].controller},
                                      {"figure", j.value("rank_by", std::string(kMeanReward))},
                                      {"paired", "per scenario, rl@tuned's seed k minus the row"},
                                      {"rows", duels},
                                      {"won_all", all}};
}

}  // namespace mdp::app
