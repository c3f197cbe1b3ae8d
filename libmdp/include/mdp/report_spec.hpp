#pragma once
// What a report of a problem (`mdp compare`) shows: the KPI columns of the table, the figure the
// rows are ranked by, the learning-curve panels, trajectory plots (start states, signal, a shaded
// band), a trade-off front and groups of the test scenarios (per-season figures). Read from the
// problem file's optional `report:` section, so the generic program carries no problem's names;
// without a section the defaults suit any problem.
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace mdp {

class ConfigNode;
class Problem;

/// An evaluation figure (mean_reward, return, steps, r_<term> or a metric) with its label.
struct ReportFigure {
  std::string figure;
  std::string label;
  double scale = 1.0;  ///< shown value = scale × figure (e.g. 100 for a percentage)
  bool total = false;  ///< tables show the sum over the test scenarios (a count, for a 0/1 figure)
};

/// One trajectory plot: a signal against time from one start state, for each reported controller.
struct TrajectoryPlot {
  enum class TimeAxis { steps, seconds, minutes };
  std::string name;           ///< file name under plots/
  std::string title;          ///< "{VAR}" stands for the start value of state variable VAR
  std::vector<double> start;  ///< the whole start state; empty: the first test scenario
  std::string signal;         ///< state variable, action, info, reward info, r_<term> or reward
  std::string label;          ///< y axis
  TimeAxis time = TimeAxis::seconds;
  int steps = 0;  ///< steps shown (0 or more than the horizon: the horizon), e.g. the start of long episodes
  std::optional<std::array<double, 2>> band;  ///< shaded [low, high] (e.g. a comfort band)
};

/// Learners trained along one configuration key, plotted as two figures against each other with
/// the other rows as labelled points (the energy-comfort front of `mdp compare --front`).
struct FrontSpec {
  std::string key;             ///< the configuration key swept, e.g. reward.energy_weight
  std::vector<double> values;  ///< its values
  bool log_labels = false;     ///< label points 10^{log10 value} (values given by logspace)
  ReportFigure x, y;
  std::string title;
  std::string points_title;  ///< legend entry of the learners' points
};

/// The test scenarios split into named bins of one scenario value (a start-state variable or a
/// signal draw, e.g. the ambient temperature into seasons): reports give every row's figures per bin.
struct ScenarioGroups {
  struct Bin {
    std::string name;
    double low = 0, high = 0;  ///< [low, high); the highest bin includes its high end
  };
  std::string by;         ///< the scenario value's name
  std::size_t index = 0;  ///< its position in a scenario (Problem::scenario_size() values)
  std::vector<Bin> bins;  ///< in file order; their ranges do not overlap
  /// The bin of a scenario value (bins.size(): outside every bin).
  std::size_t bin_of(double value) const;
};

struct ReportSpec {
  /// The objective's figure (Problem::objective(), which reports and rankings read, with its
  /// direction); `report.rank_by` is the name files from before the `objective:` section use.
  std::string rank_by = "mean_reward";
  /// KPI columns of the results table; empty: every figure as mean ± CI in a text table.
  std::vector<ReportFigure> table;
  /// A paragraph under the table's heading (e.g. how the figures relate to a paper's).
  std::string note;
  /// Panels of the learning-curve plot (default: rank_by).
  std::vector<ReportFigure> learning_curve;
  /// Default: one plot of the first state variable from the first test scenario.
  std::vector<TrajectoryPlot> trajectories;
  std::optional<FrontSpec> front;
  std::optional<ScenarioGroups> groups;
};

/// Reads a `report:` section (an empty view when absent: the defaults) strictly: every name is
/// checked against `problem` (figures, state variables, signals), errors are FILE:LINE:COL. A band
/// may be given as numbers or as `band_from: key.path`, a pair of numbers the problem has already
/// read (e.g. reward.comfort_band), so a --set of that key moves the band too.
ReportSpec read_report_spec(const ConfigNode& section, const Problem& problem);

}  // namespace mdp
