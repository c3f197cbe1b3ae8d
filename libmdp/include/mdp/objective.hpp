#pragma once
// The one figure an experiment optimises and ranks by: controller and learner tuning, budget
// parity, the best row of each family, the statistics and the solver benchmark all read it. Read
// from the problem file's optional top-level `objective: {figure, direction}`; the default is the
// mean reward per step, maximised. (A file from before the section with `report.rank_by` gets that
// figure, maximised.)
#include <string>
#include <string_view>

namespace mdp {

class ConfigNode;
class Problem;

/// The figure a normalised score (R − R_worst)/(R_optimal − R_worst) is defined on: the mean reward
/// per step, which the reward's worst step value bounds.
inline constexpr const char* kMeanReward = "mean_reward";

struct Objective {
  std::string figure = kMeanReward;  ///< an evaluation figure: mean_reward, return, steps, r_<term> or a metric
  bool maximise = true;

  /// Whether the normalised score measures this objective (the mean reward, maximised).
  bool normalisable() const { return maximise && figure == kMeanReward; }

  /// `value` oriented so that higher is better (a minimised figure negated): what optimisers and
  /// rankings compare.
  double score(double value) const { return maximise ? value : -value; }
  /// Whether `a` is strictly better than `b`.
  bool better(double a, double b) const { return score(a) > score(b); }
  std::string_view direction() const { return maximise ? "max" : "min"; }
};

/// Reads an `objective:` section (an empty view when absent: the defaults) strictly; the figure is
/// checked against what an evaluation of `problem` reports (FILE:LINE:COL errors).
Objective read_objective(const ConfigNode& section, const Problem& problem);

}  // namespace mdp
