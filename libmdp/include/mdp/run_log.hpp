#pragma once
// Logged runs of a real system (`mdp fit`): strict CSV files, one run each, and their replay
// through a problem's model with the logged inputs held between samples.
//
//   time,v_i,T_i,A_r,T_amb,T_c      <- header: `time` (s) and columns named by the problem
//   0,100,60,1,5,5.12
//   1,100,60,1,5,                   <- an empty cell is a missing value (an input: held)
//
// Columns: `time` (strictly increasing, not necessarily uniform), every action dimension (the
// inputs applied from that row's time to the next one's, within the dimension's declared values'
// bounds, not necessarily one of them), every exogenous signal the problem declares (held in the
// same way, within its declared bounds), and measured state variables or sensors. Lines starting
// with `#` are comments. Every bad cell, row or header is an mdp::Error naming FILE:LINE.
#include <cstddef>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mdp/fit_spec.hpp"
#include "mdp/plugin.hpp"

namespace mdp {

class Problem;

struct RunLog {
  struct Column {
    std::string name;
    bool is_state = true;  ///< else a sensor
    std::size_t index = 0;
    std::vector<double> values;  ///< one per row; NaN: missing
  };
  std::string file;  ///< as shown in messages
  int header_line = 1;
  std::vector<double> time;    ///< s, one per row
  std::vector<int> line;       ///< the file line of each row
  std::vector<double> inputs;  ///< rows x action dimensions, missing cells filled with the held value
  std::size_t input_dims = 0;
  std::vector<Column> measured;  ///< state-variable and sensor columns, in file order
  std::vector<double> signals;   ///< rows x the problem's signals (its order), held like the inputs
  std::size_t signal_dims = 0;

  std::size_t rows() const { return time.size(); }
  std::span<const double> inputs_at(std::size_t row) const { return {inputs.data() + row * input_dims, input_dims}; }
  std::span<const double> signals_at(std::size_t row) const {
    return {signals.data() + row * signal_dims, signal_dims};
  }
  const Column* column(std::string_view name) const;
  /// "FILE:LINE" of a row (row == rows(): the header).
  std::string where(std::size_t row) const;
};

RunLog read_run_log(const std::filesystem::path& file, const Problem& problem);
/// Same, from text (tests).
RunLog parse_run_log(const std::string& text, const std::string& display_name, const Problem& problem);

/// Whether `problem` can replay `log`: a transition without its own Replay steps only action-set
/// values over dt, so then every interval must be dt and every input row one of the actions
/// (FILE:LINE errors otherwise).
void check_replayable(const Problem& problem, const RunLog& log);

/// Simulates `log` from x0 with each row's inputs held until the next row's time and writes
/// `outputs` at every row into `predictions` (rows x outputs, row 0 read at x0); each interval
/// holds its first row's signals too. Sensors see the previous row's inputs as the last action and
/// the row's own signals. Returns false, leaving the rest NaN, where the state
/// stops being finite. `work` is resized once (reuse it across calls).
bool replay_log(const Problem& problem, Replay& replay, const RunLog& log, std::span<const double> x0,
                std::span<const FitOutput> outputs, std::span<double> predictions, std::vector<double>& work);

}  // namespace mdp
