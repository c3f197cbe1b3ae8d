// Logged runs: the strict CSV reader and the replay (run_log.hpp).
#include "mdp/run_log.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <sstream>

#include <fmt/format.h>

#include "csv_cells.hpp"
#include "mdp/io.hpp"
#include "mdp/problem.hpp"

namespace mdp {
namespace {

using csv::split_cells;
using csv::trim;

constexpr double kMissing = std::numeric_limits<double>::quiet_NaN();

/// What a header column names.
struct Binding {
  enum class Kind { time, input, signal, measured } kind = Kind::time;
  std::size_t index = 0;  ///< action dimension, signal, or position in RunLog::measured
};

struct Reader {
  const Problem& problem;
  RunLog log;
  std::vector<Binding> columns;
  std::vector<std::string> names;

  [[noreturn]] void fail(int line, const std::string& msg) const {
    throw Error(fmt::format("{}:{}: {}", log.file, line, msg));
  }

  void header(std::string_view text, int line) {
    const auto& actions = problem.actions();
    const auto& signals = problem.signals().names();
    log.input_dims = actions.dim_count();
    log.signal_dims = signals.size();
    std::vector<bool> have_input(actions.dim_count(), false), have_signal(signals.size(), false);
    bool have_time = false;
    std::vector<std::string> known{"time"};
    for (const auto& n : actions.names()) known.push_back(n);
    for (const auto& n : signals) known.push_back(n);
    for (const auto& n : problem.state_space().names()) known.push_back(n);
    for (const auto& n : problem.sensor_names()) known.push_back(n);
    for (const auto cell : split_cells(text)) {
      const std::string name(cell);
      if (name.empty()) fail(line, fmt::format("column {}: an empty column name", names.size() + 1));
      if (std::find(names.begin(), names.end(), name) != names.end())
        fail(line, fmt::format("column '{}' appears twice", name));
      names.push_back(name);
      Binding b;
      if (name == "time") {
        have_time = true;
      } else if (auto d = actions.find_dim(name)) {
        b = {Binding::Kind::input, *d};
        have_input[*d] = true;
      } else if (auto g = std::find(signals.begin(), signals.end(), name); g != signals.end()) {
        b = {Binding::Kind::signal, static_cast<std::size_t>(g - signals.begin())};  // (before a sensor of its name)
        have_signal[b.index] = true;
      } else if (auto s = problem.state_space().find(name)) {
        b = {Binding::Kind::measured, log.measured.size()};
        log.measured.push_back({name, true, *s, {}});
      } else if (auto z = problem.find_sensor(name)) {
        b = {Binding::Kind::measured, log.measured.size()};
        log.measured.push_back({name, false, *z, {}});
      } else {
        fail(line, fmt::format("column '{}' names nothing in the problem (time, an action dimension, a signal, a "
                               "state variable or a sensor){}",
                               name, did_you_mean(name, known)));
      }
      columns.push_back(b);
    }
    if (!have_time) fail(line, "no 'time' column (s)");
    for (std::size_t d = 0; d < have_input.size(); ++d)
      if (!have_input[d])
        fail(line, fmt::format("no column for the input '{}' (every action dimension is logged)", actions.dim(d).name));
    for (std::size_t g = 0; g < have_signal.size(); ++g)
      if (!have_signal[g])
        fail(line, fmt::format("no column for the exogenous signal '{}' (every signal the problem declares is logged)",
                               signals[g]));
  }

  double number(std::string_view cell, std::size_t c, int line) const {
    double v = 0;
    const auto* end = cell.data() + cell.size();
    const auto [ptr, ec] = std::from_chars(cell.data(), end, v);
    if (ec != std::errc() || ptr != end || !std::isfinite(v))
      fail(line, fmt::format("column '{}': '{}' is not a finite number", names[c], cell));
    return v;
  }

  void row(std::string_view text, int line) {
    const auto cells = split_cells(text);
    if (cells.size() != columns.size())
      fail(line, fmt::format("{} cells, the header has {} columns", cells.size(), columns.size()));
    const std::size_t r = log.time.size();
    log.line.push_back(line);
    log.inputs.resize((r + 1) * log.input_dims, kMissing);
    log.signals.resize((r + 1) * log.signal_dims, kMissing);
    for (auto& m : log.measured) m.values.push_back(kMissing);
    bool have_time = false;
    for (std::size_t c = 0; c < cells.size(); ++c) {
      if (cells[c].empty()) continue;
      const double v = number(cells[c], c, line);
      const Binding& b = columns[c];
      if (b.kind == Binding::Kind::time) {
        if (r > 0 && !(v > log.time.back()))
          fail(line, fmt::format("time {} s is not after the previous row's {} s (times must increase strictly: "
                                 "unsorted or duplicate)",
                                 v, log.time.back()));
        log.time.push_back(v);
        have_time = true;
      } else if (b.kind == Binding::Kind::input) {
        const auto& vals = problem.actions().dim(b.index).values;
        const auto [lo, hi] = std::minmax_element(vals.begin(), vals.end());
        if (v < *lo || v > *hi)
          fail(line,
               fmt::format("column '{}': {} is outside the problem's declared bounds [{}, {}]", names[c], v, *lo, *hi));
        log.inputs[r * log.input_dims + b.index] = v;
      } else if (b.kind == Binding::Kind::signal) {
        const auto& set = problem.signals();
        if (v < set.min(b.index) || v > set.max(b.index))
          fail(line, fmt::format("column '{}': {} is outside the signal's declared bounds [{}, {}]", names[c], v,
                                 set.min(b.index), set.max(b.index)));
        log.signals[r * log.signal_dims + b.index] = v;
      } else {
        log.measured[b.index].values.back() = v;
      }
    }
    if (!have_time) fail(line, "the time is missing");
    for (std::size_t d = 0; d < log.input_dims; ++d) {
      double& v = log.inputs[r * log.input_dims + d];
      if (!std::isnan(v)) continue;
      if (r == 0)
        fail(line, fmt::format("column '{}': the first row needs a value (later empty inputs are held)",
                               problem.actions().dim(d).name));
      v = log.inputs[(r - 1) * log.input_dims + d];  // held, as a logger holds its last sample
    }
    for (std::size_t g = 0; g < log.signal_dims; ++g) {
      double& v = log.signals[r * log.signal_dims + g];
      if (!std::isnan(v)) continue;
      if (r == 0)
        fail(line, fmt::format("column '{}': the first row needs a value (later empty signals are held)",
                               problem.signals().names()[g]));
      v = log.signals[(r - 1) * log.signal_dims + g];
    }
  }
};

}  // namespace

const RunLog::Column* RunLog::column(std::string_view name) const {
  for (const auto& c : measured)
    if (c.name == name) return &c;
  return nullptr;
}

std::string RunLog::where(std::size_t row) const {
  return fmt::format("{}:{}", file, row < line.size() ? line[row] : header_line);
}

RunLog parse_run_log(const std::string& text, const std::string& display_name, const Problem& problem) {
  Reader rd{problem, {}, {}, {}};
  rd.log.file = display_name;
  std::istringstream in(text);
  std::string line;
  int n = 0;
  bool seen_header = false;
  while (std::getline(in, line)) {
    ++n;
    const auto t = trim(line);
    if (t.empty() || t.front() == '#') continue;
    if (!seen_header) {
      rd.header(t, n);
      rd.log.header_line = n;
      seen_header = true;
    } else {
      rd.row(t, n);
    }
  }
  if (!seen_header) rd.fail(std::max(n, 1), "no header line (time and the problem's columns)");
  if (rd.log.rows() < 2) rd.fail(n, fmt::format("{} data rows: a run needs at least two", rd.log.rows()));
  return rd.log;
}

RunLog read_run_log(const std::filesystem::path& file, const Problem& problem) {
  return parse_run_log(read_file(file), file.string(), problem);
}

void check_replayable(const Problem& problem, const RunLog& log) {
  if (problem.transition().make_replay()) return;
  for (std::size_t r = 0; r < log.rows(); ++r) {
    if (!problem.actions().find(log.inputs_at(r)))
      throw Error(
          fmt::format("{}: the inputs are not one of the actions, and this problem's transition replays only "
                      "its action set",
                      log.where(r)));
    if (r + 1 < log.rows() && std::fabs(log.time[r + 1] - log.time[r] - problem.dt()) > 1e-9 * problem.dt())
      throw Error(fmt::format("{}: an interval of {} s, and this problem's transition steps only dt = {} s",
                              log.where(r), log.time[r + 1] - log.time[r], problem.dt()));
  }
}

bool replay_log(const Problem& problem, Replay& replay, const RunLog& log, std::span<const double> x0,
                std::span<const FitOutput> outputs, std::span<double> predictions, std::vector<double>& work) {
  const std::size_t n = problem.state_space().size(), no = outputs.size();
  work.resize(2 * n);
  double* x = work.data();
  double* next = work.data() + n;
  std::copy(x0.begin(), x0.end(), x);
  std::fill(predictions.begin(), predictions.end(), kMissing);
  for (std::size_t r = 0; r < log.rows(); ++r) {
    if (r > 0) {
      replay.advance_with_signals(std::span<const double>(x, n), log.inputs_at(r - 1), log.signals_at(r - 1),
                                  log.time[r] - log.time[r - 1], std::span<double>(next, n));
      std::swap(x, next);
    }
    const auto last = log.inputs_at(r > 0 ? r - 1 : 0);
    bool finite = true;
    for (std::size_t k = 0; k < no; ++k) {
      const auto& o = outputs[k];
      const double v = o.source == FitOutput::Source::state
                           ? x[o.index]
                           : problem.sensor(o.index).read_with_signals({x, n}, last, log.signals_at(r));
      predictions[r * no + k] = v;
      finite = finite && std::isfinite(v);
    }
    for (std::size_t i = 0; i < n; ++i) finite = finite && std::isfinite(x[i]);
    if (!finite) {
      std::fill(predictions.begin() + static_cast<std::ptrdiff_t>(r * no), predictions.end(), kMissing);
      return false;
    }
  }
  return true;
}

}  // namespace mdp
