#pragma once
// What a learning solver measures of itself while it runs, as data: its learning curve (one row per
// evaluation: the episode, the solver's own columns such as its exploration rate, then each figure's
// mean and 95 % half-width over the evaluation scenarios) and its timings. Solvers return it in
// SolveResult::log and report it as it grows through SolveHooks::on_evaluation; the front ends
// write it (learning_curve.csv, timing.csv: runs::train_to_dir) and read it back, so a solver of
// any plugin gets the same files and plots without writing a file itself.
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace mdp {

class Problem;
struct EvalSummary;

/// The learning curve: `episode` (the x axis: episodes, or evaluations for a search), then columns.
class LearningCurve {
 public:
  LearningCurve() = default;
  /// Any columns after `episode`.
  explicit LearningCurve(std::vector<std::string> columns) : columns_(std::move(columns)) {}
  /// The solver's own columns, then FIGURE_mean and FIGURE_ci95 for each figure of `p` (figure_names).
  LearningCurve(std::vector<std::string> own_columns, const Problem& p);

  /// A row: the solver's own values, then the evaluation's aggregates (in its figure order).
  void add(long episode, std::span<const double> own, const EvalSummary& evaluation);
  /// A row of every column's value. Throws mdp::Error when the count is not the columns'.
  void add(long episode, std::vector<double> values);

  const std::vector<std::string>& columns() const { return columns_; }
  /// Index of a column (not counting `episode`), -1 when absent.
  int column(std::string_view name) const;
  std::size_t size() const { return episodes_.size(); }
  bool empty() const { return episodes_.empty(); }
  long episode(std::size_t row) const { return episodes_[row]; }
  double value(std::size_t row, std::size_t column) const { return values_[row][column]; }

  /// learning_curve.csv: `episode,COLUMNS...` then one line per row (numbers in shortest
  /// round-trip form, so parse(csv()) gives the same curve and the same text).
  std::string csv() const;
  /// Reads csv()'s text; `source` names it in errors (mdp::Error: FILE:LINE).
  static LearningCurve parse(std::string_view text, const std::string& source);

 private:
  std::vector<std::string> columns_;
  std::vector<long> episodes_;
  std::vector<std::vector<double>> values_;
};

/// What the run had cost when a curve row was taken: the solver's training-thread CPU and wall
/// seconds, summed over resumed segments, the row's evaluation included.
struct TimingRow {
  long episode = 0;
  long env_steps = 0;
  double cpu_seconds = 0, wall_seconds = 0;
};

struct TrainingLog {
  LearningCurve curve;
  std::vector<TimingRow> timing;  ///< empty: the solver did not time itself
  bool empty() const { return curve.empty() && timing.empty(); }
};

/// timing.csv: `episode,env_steps,cpu_seconds,wall_seconds` (seconds to the microsecond).
std::string timing_csv(std::span<const TimingRow> rows);
/// Reads timing_csv()'s text (mdp::Error naming `source` and the line).
std::vector<TimingRow> parse_timing_csv(std::string_view text, const std::string& source);

}  // namespace mdp
