#pragma once
// The `mpc` controller's settings, read strictly from its YAML section (docs/mpc.md).
#include <optional>
#include <string>

#include "mdp/config.hpp"
#include "mdp/problem.hpp"

namespace mdp::mpc {

/// Bounds of the tunable integers (also the YAML ranges); buffers are sized for these at most.
inline constexpr int kMaxHorizon = 200;
inline constexpr int kMaxBlock = 50;

struct MpcOptions {
  enum class Method {
    exact,       ///< depth-first search over every held-action sequence (branch-and-bound with a bound)
    relaxation,  ///< NLopt over continuous per-block action values, rounded to the listed values
  };
  int horizon = 30;         ///< look-ahead in steps (clipped to the steps left in the episode)
  int block = 15;           ///< steps each decision's action is held (move blocking)
  bool discounted = false;  ///< false: the undiscounted return (the KPI); true: problem.discount()
  int terminal_hold = 0;    ///< `terminal: {hold: N}`: the leaf's last action held N more steps
  /// `step_reward_bound`: an upper bound on one step's reward; enables branch-and-bound.
  std::optional<double> step_reward_bound;
  /// `reachable_bound: true`: also bound each step's reward over the box of states the model can
  /// reach by then (Problem::reward_bounds), whatever is done; needs a problem that bounds itself.
  bool reachable_bound = false;
  /// `fused_step: false`: step plans through Problem::step even where the problem offers its
  /// fused planning step (the same numbers, slower; for cross-checking a plugin's fused step).
  bool fused_step = true;
  Method method = Method::exact;
  /// What plans assume of the problem's exogenous signals (`forecast:`): `perfect`, the scenario's own
  /// future (a clairvoyant reference, from the observation's draws); `hold`, the values now held over
  /// the whole plan (causal). Problems without signals ignore it.
  enum class Forecast { perfect, hold };
  Forecast forecast = Forecast::perfect;
  std::string algorithm = "sbplx";  ///< relaxation: NLopt derivative-free algorithm
  int max_evaluations = 300;        ///< relaxation: objective evaluations per decision
};

/// Reads an `mpc` controller section. Throws ConfigError (FILE:LINE:COL) on bad input, e.g. a
/// block longer than the horizon. The caller (the registry) finish()es `node`.
MpcOptions read_options(const Problem& problem, const ConfigNode& node);

/// Number of decisions (held blocks) over `horizon` steps: ceil(horizon / block).
inline int decision_count(int horizon, int block) { return horizon <= 0 ? 0 : (horizon + block - 1) / block; }

}  // namespace mdp::mpc
