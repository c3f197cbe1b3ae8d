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
#include "mdp/rl/features.hpp"
#include "mdp/rl/schedule.hpp"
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
///
/// `epsilon` and `alpha` are each a number or a schedule map (schedule.hpp), evaluated at the start of
/// every episode. The old keys `epsilon_until` / `epsilon_until_episode` / `epsilon_after` beside a
/// plain `epsilon` are the step schedule [epsilon, epsilon_after] at that point (and may not be mixed
/// with an epsilon map). New keys (schedule maps, `features`, `tiles[k].alpha_scale`) are read only
/// when present, so a file without them resolves, describes and fingerprints exactly as before.
struct LearningConfig {
  std::vector<FeatureSpec> features;  ///< derived features the tiles may name (features.hpp)
  std::vector<TilingGroup> tiles;
  TdSettings settings;            ///< settings.alpha: the step per weight of episode 0
  double alpha_raw = 0.1;         ///< alpha as written (a schedule's first value)
  bool alpha_per_tiling = false;  ///< effective step = alpha / (number of tilings)
  Schedule alpha = Schedule::constant(0.1);
  long episodes = 1000;
  double epsilon = 0.1;             ///< the rate of episode 0 (the old key's value)
  double epsilon_until = 0.95;      ///< old keys: fraction of the episodes run with `epsilon`
  long epsilon_until_episode = -1;  ///< absolute alternative (>= 0 when given)
  double epsilon_after = 0.0;
  bool epsilon_old_keys = true;  ///< epsilon was a number (with the old switch keys or their defaults)
  Schedule epsilon_schedule;     ///< an epsilon map (epsilon_old_keys false)
  long eval_every = 0;           ///< 0: episodes / 50
  std::string traces = "replacing";
  /// Domain randomisation (`plant_variation: {level: 0.2, plants: 32}`): each training episode
  /// runs on one of `plants` perturbed plants of the problem's plant_variation at this width
  /// (0 plants: the nominal model only).
  double plant_level = 0;
  long plant_count = 0;

  /// Reads features, tiles, alpha, alpha_per_tiling, gamma, lambda, traces, the epsilon schedule,
  /// episodes, eval_every, divergence_bound, initial_weight and plant_variation; unknown keys are the caller's
  /// finish()'s.
  static LearningConfig read(const Problem& p, const ConfigNode& node, const LearningKeys& keys = {});
  /// Old keys: episodes [0, switch) use epsilon, the rest epsilon_after. Else the schedule's first switch
  /// (step) or the end of its decay.
  long epsilon_switch() const;
  double epsilon_at(long episode) const {
    if (epsilon_old_keys) return episode < epsilon_switch() ? epsilon : epsilon_after;
    return epsilon_schedule.at_episode_value(episode, episodes);
  }
  /// The epsilon schedule: the map, or the old keys' fields as the step schedule [epsilon, epsilon_after].
  Schedule epsilon_steps() const;
  /// The step per weight of an episode (alpha's schedule, divided by the tilings if so configured).
  double alpha_at(long episode) const;
  /// The epsilon switches (and the ends of decays) a training passes through, then alpha's.
  std::vector<ScheduleEvent> schedule() const;
  /// The named settings with their valid ranges (tuning and sweeps set them by these names).
  ParameterSet parameters() const;
  std::string describe(std::string_view solver_name) const;
  /// The tile coder of these tiles and features.
  TileCoder coder(const Problem& p) const;
};

}  // namespace mdp::rl
