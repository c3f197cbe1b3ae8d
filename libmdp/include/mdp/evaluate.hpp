#pragma once
// Runs any controller over a scenario set and reduces per-scenario figures to means with 95 %
// confidence intervals. Scenarios run in parallel; results do not depend on the thread count.
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "mdp/plugin.hpp"
#include "mdp/problem.hpp"

namespace mdp {

/// Figures of one episode, in EvalSummary::figure_names order.
struct EpisodeFigures {
  std::vector<double> values;
};

struct Aggregate {
  double mean = 0.0;
  double ci95 = 0.0;  ///< half-width of the two-sided 95 % Student-t interval
  double stddev = 0.0;
};

struct EvalSummary {
  std::string controller;
  std::vector<std::string> figure_names;  ///< mean_reward, return, steps, r_<term>..., metrics...
  std::vector<EpisodeFigures> scenarios;
  std::vector<Aggregate> aggregates;
  std::size_t index(std::string_view figure) const;  ///< throws if absent
  const Aggregate& at(std::string_view figure) const { return aggregates[index(figure)]; }
};

/// Called after each step with the episode (state, action, info, terms are current).
using StepObserver = std::function<void(const Episode& ep, const StepOutcome& out)>;

/// The names of the figures an evaluation of `p` reports.
std::vector<std::string> figure_names(const Problem& p);

/// One episode from x0 to the horizon or a terminal state. `max_steps` < 0: the horizon.
EpisodeFigures run_episode(const Problem& p, Controller& c, Episode& ep, std::span<const double> x0,
                           const StepObserver* observer = nullptr, int max_steps = -1);

/// Evaluates `prototype` (cloned per worker) on `scenarios`; threads <= 0: all cores.
EvalSummary evaluate(const Problem& p, const Controller& prototype, const std::string& name,
                     const std::vector<std::vector<double>>& scenarios, int threads = 0);

/// Scenario i runs on its own plant, *plants[i]: a perturbed load of the problem the controller
/// was built for (same spaces, sensors and metrics; plant_variation.hpp). The controller keeps
/// whatever model it was built with. Results do not depend on the thread count.
EvalSummary evaluate_on_plants(std::span<const std::shared_ptr<const Problem>> plants, const Controller& prototype,
                               const std::string& name, const std::vector<std::vector<double>>& scenarios,
                               int threads = 0);
/// A controller made for each scenario (one that is built on that scenario's plant, e.g. the DP
/// oracle re-solved on it). `make` is called from the worker threads.
using ScenarioController = std::function<std::unique_ptr<Controller>(std::size_t scenario)>;
EvalSummary evaluate_on_plants(std::span<const std::shared_ptr<const Problem>> plants, const ScenarioController& make,
                               const std::string& name, const std::vector<std::vector<double>>& scenarios,
                               int threads = 0);

/// Mean, sample standard deviation and 95 % CI half-width.
Aggregate aggregate(std::span<const double> values);

}  // namespace mdp
