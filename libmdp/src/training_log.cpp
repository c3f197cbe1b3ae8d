// A solver's learning curve and timings as data, and their CSV form (see training_log.hpp).
#include "mdp/training_log.hpp"

#include <charconv>

#include <fmt/format.h>

#include "csv_cells.hpp"
#include "mdp/error.hpp"
#include "mdp/evaluate.hpp"

namespace mdp {
namespace {

using csv::split_cells;

/// The lines of a text, without their ends; the last line may lack its newline.
std::vector<std::string_view> lines_of(std::string_view text) {
  std::vector<std::string_view> lines;
  while (!text.empty()) {
    const auto nl = text.find('\n');
    lines.push_back(text.substr(0, nl));
    if (nl == std::string_view::npos) break;
    text.remove_prefix(nl + 1);
  }
  return lines;
}

template <class T>
T number(std::string_view cell, const std::string& source, std::size_t line, std::string_view column) {
  T v{};
  const auto* end = cell.data() + cell.size();
  const auto r = std::from_chars(cell.data(), end, v);
  if (r.ec != std::errc{} || r.ptr != end)
    throw Error(fmt::format("{}:{}: {}: not a number: '{}'", source, line, column, cell));
  return v;
}

/// The cells of data line `i` (1-based line i + 1), checked against the header's count.
std::vector<std::string_view> row_cells(std::string_view line, std::size_t count, const std::string& source,
                                        std::size_t i) {
  auto cells = split_cells(line);
  if (cells.size() != count)
    throw Error(fmt::format("{}:{}: {} cells, the header has {}", source, i + 1, cells.size(), count));
  return cells;
}

constexpr std::string_view timing_header = "episode,env_steps,cpu_seconds,wall_seconds";

}  // namespace

LearningCurve::LearningCurve(std::vector<std::string> own_columns, const Problem& p)
    : columns_(std::move(own_columns)) {
  for (const auto& f : figure_names(p)) {
    columns_.push_back(f + "_mean");
    columns_.push_back(f + "_ci95");
  }
}

void LearningCurve::add(long episode, std::span<const double> own, const EvalSummary& evaluation) {
  std::vector<double> v(own.begin(), own.end());
  for (const auto& a : evaluation.aggregates) {
    v.push_back(a.mean);
    v.push_back(a.ci95);
  }
  add(episode, std::move(v));
}

void LearningCurve::add(long episode, std::vector<double> values) {
  if (values.size() != columns_.size())
    throw Error(fmt::format("learning curve: a row of {} values for {} columns", values.size(), columns_.size()));
  episodes_.push_back(episode);
  values_.push_back(std::move(values));
}

int LearningCurve::column(std::string_view name) const {
  for (std::size_t i = 0; i < columns_.size(); ++i)
    if (columns_[i] == name) return static_cast<int>(i);
  return -1;
}

std::string LearningCurve::csv() const {
  std::string s = "episode";
  for (const auto& c : columns_) s += "," + c;
  s += "\n";
  for (std::size_t r = 0; r < size(); ++r) {
    s += fmt::format("{}", episodes_[r]);
    for (double v : values_[r]) s += fmt::format(",{}", v);
    s += "\n";
  }
  return s;
}

LearningCurve LearningCurve::parse(std::string_view text, const std::string& source) {
  const auto lines = lines_of(text);
  if (lines.empty()) throw Error(fmt::format("{}: empty learning curve (no header)", source));
  const auto header = split_cells(lines[0]);
  if (header.front() != "episode") throw Error(fmt::format("{}:1: the first column must be 'episode'", source));
  LearningCurve c(std::vector<std::string>(header.begin() + 1, header.end()));
  for (std::size_t i = 1; i < lines.size(); ++i) {
    if (csv::trim(lines[i]).empty()) continue;
    const auto cells = row_cells(lines[i], header.size(), source, i);
    std::vector<double> v;
    for (std::size_t k = 1; k < cells.size(); ++k) v.push_back(number<double>(cells[k], source, i + 1, header[k]));
    c.add(number<long>(cells[0], source, i + 1, "episode"), std::move(v));
  }
  return c;
}

std::string timing_csv(std::span<const TimingRow> rows) {
  std::string s = fmt::format("{}\n", timing_header);
  for (const auto& r : rows)
    s += fmt::format("{},{},{:.6f},{:.6f}\n", r.episode, r.env_steps, r.cpu_seconds, r.wall_seconds);
  return s;
}

std::vector<TimingRow> parse_timing_csv(std::string_view text, const std::string& source) {
  const auto lines = lines_of(text);
  if (lines.empty() || csv::trim(lines[0]) != timing_header)
    throw Error(fmt::format("{}:1: expected the header '{}'", source, timing_header));
  std::vector<TimingRow> rows;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    if (csv::trim(lines[i]).empty()) continue;
    const auto c = row_cells(lines[i], 4, source, i);
    rows.push_back({number<long>(c[0], source, i + 1, "episode"), number<long>(c[1], source, i + 1, "env_steps"),
                    number<double>(c[2], source, i + 1, "cpu_seconds"),
                    number<double>(c[3], source, i + 1, "wall_seconds")});
  }
  return rows;
}

}  // namespace mdp
