#pragma once
// The `dynamic-programming` solver: finite-horizon backward induction on a grid over a few
// continuous state variables (multilinear interpolation), discrete actions, the exact model.
// Its rollout in the simulator is a lower bound on the optimum; V_0 on the grid is the grid's
// own estimate of it. See docs/dp.md for the method, its options and its convergence.
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "mdp/config.hpp"
#include "mdp/evaluate.hpp"
#include "mdp/plugin.hpp"
#include "mdp/problem.hpp"
#include "mdp/registry.hpp"

namespace mdp::dp {

struct DpOptions {
  struct Axis {
    std::string variable;  ///< a state variable
    int points = 0;        ///< grid points, uniform over the variable's bounds (>= 2)
  };
  /// How the state variables that are not gridded (constant over an episode, e.g. T_amb) are handled.
  enum class Constants {
    episode,  ///< solved for each episode's exact values when it starts (exact; the default)
    grid,     ///< solved once on `constant_grid`, value interpolated between those values
  };
  std::vector<Axis> grid;   ///< gridded variables, in state order
  int hold = 2;             ///< steps an action is held (one DP stage)
  bool discounted = false;  ///< false: the undiscounted return (the KPI); true: problem.discount()
  bool replan = false;      ///< true: re-decide every step (lookahead to the next stage boundary)
  Constants constants = Constants::episode;
  std::vector<Axis> constant_grid;  ///< constants: grid -- points per non-gridded variable
  /// Value and transition tables past this many GiB are refused when the solver is built, before
  /// anything solves (an experiment's reference declares it as limit.memory_gib).
  double max_memory_gib = 12;
};

/// Reads the solver section (strict; `--set solver.grid.T_c=51` works for every state variable).
DpOptions read_options(const Problem& problem, const ConfigNode& node);
/// The options as the YAML map read_options() accepts (for files and logs).
std::string options_yaml(const DpOptions& options);

/// The DP policy as a controller (clone() is cheap: solved tables are shared and immutable).
/// In `episode` mode a controller solves the episode's slice at its first act() (about a second
/// for the paper's cabin), then reuses it while the constants stay the same.
/// The Problem must outlive every controller made for it.
std::unique_ptr<Controller> make_policy(const Problem& problem, const DpOptions& options, int threads = 0);

/// The `optimal` yardstick: the DP policy rolled out with mdp::evaluate, and the grid's estimate.
struct OptimalResult {
  std::unique_ptr<Controller> controller;  ///< the DP policy (for trajectories and plots)
  EvalSummary rollout;                     ///< evaluate() of it on the scenarios, controller name "optimal"
  std::vector<double> grid_value;          ///< per scenario: V_0(x0), the grid's estimate of the return
  std::vector<double> grid_estimate;       ///< per scenario: V_0(x0) / horizon (estimate of mean_reward)
  Aggregate grid_estimate_mean;            ///< over the scenarios
  double seconds = 0.0;                    ///< wall time of solve + rollout
};

/// Solves and rolls out on `scenarios` (each episode's slice solved exactly in `episode` mode);
/// threads <= 0: all cores. Deterministic for any thread count.
OptimalResult solve_optimal(const Problem& problem, const DpOptions& options,
                            const std::vector<std::vector<double>>& scenarios, int threads = 0);
/// The same on the problem's test scenarios.
OptimalResult solve_optimal(const Problem& problem, const DpOptions& options, int threads = 0);

/// Registers the `dynamic-programming` solver and its policy-file loader.
void register_plugins(Registry& registry);

}  // namespace mdp::dp
