#include "mdp/evaluate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <boost/math/distributions/students_t.hpp>

#include "mdp/parallel.hpp"

namespace mdp {

std::vector<std::string> figure_names(const Problem& p) {
  std::vector<std::string> n{"mean_reward", "return", "steps"};
  for (const auto& t : p.term_names()) n.push_back("r_" + t);
  for (const auto& m : p.metrics()) n.push_back(m.name);
  return n;
}

std::size_t EvalSummary::index(std::string_view figure) const {
  for (std::size_t i = 0; i < figure_names.size(); ++i)
    if (figure_names[i] == figure) return i;
  throw Error(fmt::format("no figure '{}' in the evaluation of {}", figure, controller));
}

EpisodeFigures run_episode(const Problem& p, Controller& c, Episode& ep, std::span<const double> x0,
                           const StepObserver* observer, int max_steps) {
  using K = MetricSpec::Kind;
  const auto& metrics = p.metrics();
  const std::size_t nterms = p.term_names().size();
  // Accumulators live on the stack for small problems; a vector here is once per episode, not per step.
  std::vector<double> term_sum(nterms, 0.0), acc(metrics.size(), 0.0);
  std::vector<bool> seen(metrics.size(), false);
  for (std::size_t k = 0; k < metrics.size(); ++k) {
    if (metrics[k].kind == K::max) acc[k] = -std::numeric_limits<double>::infinity();
    if (metrics[k].kind == K::min) acc[k] = std::numeric_limits<double>::infinity();
  }
  p.reset(ep, x0);
  c.reset();
  const int limit = max_steps < 0 ? p.horizon() : max_steps;
  double ret = 0.0;
  int steps = 0;
  while (steps < limit && !ep.terminated) {
    const auto a = c.act(p.observe(ep));
    const auto out = p.step(ep, a);
    ++steps;
    ret += out.reward;
    for (std::size_t i = 0; i < nterms; ++i) term_sum[i] += ep.terms[i];
    for (std::size_t k = 0; k < metrics.size(); ++k) {
      const double v = p.signal(ep, metrics[k]);
      switch (metrics[k].kind) {
        case K::mean:
        case K::sum:
        case K::integral:
          acc[k] += v;
          break;
        case K::first_time:
          if (!seen[k] && v > 0.5) {
            seen[k] = true;
            acc[k] = steps * p.dt();
          }
          break;
        case K::never:
          seen[k] = seen[k] || v > 0.5;
          break;
        case K::final:
          acc[k] = v;
          break;
        case K::max:
          acc[k] = std::max(acc[k], v);
          break;
        case K::min:
          acc[k] = std::min(acc[k], v);
          break;
      }
    }
    if (observer) (*observer)(ep, out);
    if (out.truncated) break;
  }
  EpisodeFigures f;
  const double n = std::max(1, steps);
  f.values.push_back(ret / n);
  f.values.push_back(ret);
  f.values.push_back(steps);
  for (double s : term_sum) f.values.push_back(s / n);
  for (std::size_t k = 0; k < metrics.size(); ++k) {
    double v = acc[k];
    switch (metrics[k].kind) {
      case K::mean:
        v /= n;
        break;
      case K::integral:
        v *= p.dt();
        break;
      case K::first_time:
        if (!seen[k]) v = limit * p.dt();  // never reached: counts as the whole episode
        break;
      case K::never:
        v = seen[k] ? 0.0 : 1.0;
        break;
      default:
        break;
    }
    f.values.push_back(v * metrics[k].scale);
  }
  return f;
}

Aggregate aggregate(std::span<const double> v) {
  Aggregate a;
  if (v.empty()) return a;
  double s = 0;
  for (double x : v) s += x;
  a.mean = s / static_cast<double>(v.size());
  if (v.size() < 2) return a;
  double ss = 0;
  for (double x : v) ss += (x - a.mean) * (x - a.mean);
  a.stddev = std::sqrt(ss / static_cast<double>(v.size() - 1));
  boost::math::students_t t(static_cast<double>(v.size() - 1));
  a.ci95 =
      boost::math::quantile(boost::math::complement(t, 0.025)) * a.stddev / std::sqrt(static_cast<double>(v.size()));
  return a;
}

namespace {

/// Figures per scenario: `plant(i)` runs scenario i with the controller `controller(i, worker)`.
template <class PlantOf, class ControllerOf>
EvalSummary evaluate_with(const Problem& p, PlantOf plant, ControllerOf controller, const std::string& name,
                          const std::vector<std::vector<double>>& scenarios, int workers) {
  EvalSummary s;
  s.controller = name;
  s.figure_names = figure_names(p);
  s.scenarios.resize(scenarios.size());
  std::vector<Episode> eps;
  for (int w = 0; w < workers; ++w) eps.push_back(p.make_episode());
  parallel_for(scenarios.size(), workers, [&](std::size_t i, int w) {
    auto& ep = eps[static_cast<std::size_t>(w)];
    const Problem& q = plant(i);
    ep.rng.reseed(derive_seed(q.solver_seed(), 1'000'000 + i));  // per scenario, not per worker
    s.scenarios[i] = run_episode(q, controller(i, w), ep, scenarios[i]);
  });
  std::vector<double> col(scenarios.size());
  for (std::size_t f = 0; f < s.figure_names.size(); ++f) {
    for (std::size_t i = 0; i < scenarios.size(); ++i) col[i] = s.scenarios[i].values[f];
    s.aggregates.push_back(aggregate(col));
  }
  return s;
}

int worker_count(int threads, std::size_t scenarios) {
  if (threads <= 0) threads = hardware_threads();
  return std::max(1, std::min<int>(threads, static_cast<int>(scenarios)));
}

std::vector<std::unique_ptr<Controller>> clones(const Controller& prototype, int workers) {
  std::vector<std::unique_ptr<Controller>> c;
  for (int w = 0; w < workers; ++w) c.push_back(prototype.clone());
  return c;
}

void check_plants(std::span<const std::shared_ptr<const Problem>> plants, std::size_t scenarios) {
  if (plants.size() != scenarios || plants.empty())
    throw Error(fmt::format("evaluate_on_plants: {} plants for {} scenarios", plants.size(), scenarios));
  for (const auto& q : plants)
    if (!q || q->space_hash() != plants.front()->space_hash())
      throw Error("evaluate_on_plants: every plant must have the same state and action spaces");
}

}  // namespace

EvalSummary evaluate(const Problem& p, const Controller& prototype, const std::string& name,
                     const std::vector<std::vector<double>>& scenarios, int threads) {
  const int workers = worker_count(threads, scenarios.size());
  auto ctrl = clones(prototype, workers);
  return evaluate_with(
      p, [&](std::size_t) -> const Problem& { return p; },
      [&](std::size_t, int w) -> Controller& { return *ctrl[static_cast<std::size_t>(w)]; }, name, scenarios, workers);
}

EvalSummary evaluate_on_plants(std::span<const std::shared_ptr<const Problem>> plants, const Controller& prototype,
                               const std::string& name, const std::vector<std::vector<double>>& scenarios,
                               int threads) {
  check_plants(plants, scenarios.size());
  const int workers = worker_count(threads, scenarios.size());
  auto ctrl = clones(prototype, workers);
  return evaluate_with(
      *plants.front(), [&](std::size_t i) -> const Problem& { return *plants[i]; },
      [&](std::size_t, int w) -> Controller& { return *ctrl[static_cast<std::size_t>(w)]; }, name, scenarios, workers);
}

EvalSummary evaluate_on_plants(std::span<const std::shared_ptr<const Problem>> plants, const ScenarioController& make,
                               const std::string& name, const std::vector<std::vector<double>>& scenarios,
                               int threads) {
  check_plants(plants, scenarios.size());
  const int workers = worker_count(threads, scenarios.size());
  std::vector<std::unique_ptr<Controller>> ctrl(static_cast<std::size_t>(workers));
  return evaluate_with(
      *plants.front(), [&](std::size_t i) -> const Problem& { return *plants[i]; },
      [&](std::size_t i, int w) -> Controller& {
        auto& c = ctrl[static_cast<std::size_t>(w)];
        c = make(i);
        return *c;
      },
      name, scenarios, workers);
}

}  // namespace mdp
