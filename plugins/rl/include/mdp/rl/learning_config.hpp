#pragma once
// The settings of the tile-coded TD solvers (the `solver:` section of sarsa-lambda, q-lambda,
// expected-sarsa and true-online-sarsa): the learner's step parameters, the exploration schedule
// and the training budget, read strictly from the problem file.
#include <string>
#include <string_view>
#include <vector>

#include "mdp/params.hpp"
#include "mdp/plugin.hpp"
#include "mdp/problem.hpp"
#include "mdp/rl/tile_coder.hpp"

namespace mdp::rl {

/// Greedy selection during learning treats actions within tie_tolerance * (1 + |best|) of the best
/// value as tied and picks one uniformly at random.
inline constexpr double tie_tolerance = 1e-10;

/// What one TD update needs (the learner's part of the configuration).
struct TdSettings {
  double alpha = 0.1;  ///< step size applied to each weight (already divided by tilings if so configured)
  double gamma = 1.0;
  double lambda = 0.9;
  bool accumulating = false;  ///< accumulating traces (else replacing; true-online-sarsa: dutch)
  double max_abs = 1e9;       ///< |Q| or |w| beyond this (or non-finite) is divergence
  double init = 0.0;          ///< initial weight value
};

/// What differs between the solvers' `solver:` sections.
struct LearningKeys {
  bool traces = true;  ///< `traces: replacing | accumulating`; false: only `traces: dutch`
  double lambda_default = 0.9;
};

/// A tile-coded TD solver's whole `solver:` section.
struct LearningConfig {
  std::vector<TilingGroup> tiles;
  TdSettings settings;
  double alpha_raw = 0.1;         ///< alpha as written
  bool alpha_per_tiling = false;  ///< effective step = alpha / (number of tilings)
  long episodes = 1000;
  double epsilon = 0.1;
  double epsilon_until = 0.95;      ///< fraction of the episodes run with `epsilon`
  long epsilon_until_episode = -1;  ///< absolute alternative (>= 0 when given)
  double epsilon_after = 0.0;
  long eval_every = 0;  ///< 0: episodes / 50
  std::string traces = "replacing";

  /// Reads tiles, alpha, alpha_per_tiling, gamma, lambda, traces, the epsilon schedule, episodes,
  /// eval_every, divergence_bound and initial_weight; unknown keys are the caller's finish()'s.
  static LearningConfig read(const Problem& p, const ConfigNode& node, const LearningKeys& keys = {});
  /// Episodes [0, switch) use epsilon, the rest epsilon_after.
  long epsilon_switch() const;
  double epsilon_at(long episode) const { return episode < epsilon_switch() ? epsilon : epsilon_after; }
  /// The epsilon switch, when a training passes through one.
  std::vector<ScheduleEvent> schedule() const;
  /// The named settings with their valid ranges (tuning and sweeps set them by these names).
  ParameterSet parameters() const;
  std::string describe(std::string_view solver_name) const;
};

}  // namespace mdp::rl
