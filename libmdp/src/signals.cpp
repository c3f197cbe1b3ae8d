// Exogenous signals: the strict CSV reader, interpolation, and the `signals:` section.
#include "mdp/signals.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "csv_cells.hpp"
#include "mdp/error.hpp"

namespace mdp {
namespace {

using csv::split_cells;
using csv::trim;

constexpr std::size_t kMaxRows = 10'000'000;  // bounds the memory a hostile file can take

/// The whole cell must be one finite number (from_chars accepts neither spaces nor "+").
bool parse_finite(std::string_view cell, double& out) {
  if (cell.empty()) return false;
  const auto* end = cell.data() + cell.size();
  const auto r = std::from_chars(cell.data(), end, out);
  return r.ec == std::errc() && r.ptr == end && std::isfinite(out);
}

}  // namespace

TimeSeries::TimeSeries(std::vector<double> times, std::vector<double> values, bool periodic)
    : times_(std::move(times)), values_(std::move(values)), periodic_(periodic) {
  if (times_.size() < 2 || times_.size() != values_.size())
    throw Error("a time series needs at least two samples, one value per time");
  for (std::size_t i = 1; i < times_.size(); ++i)
    if (!(times_[i] > times_[i - 1])) throw Error("a time series needs strictly increasing times");
  if (periodic_ && times_.front() != 0.0)
    throw Error("a periodic time series starts at time 0 (its period is its last time)");
  // Evenly spaced times (the drive cycles' 1 s samples) index directly; checked to rounding.
  const double h = (times_.back() - times_.front()) / static_cast<double>(times_.size() - 1);
  bool even = true;
  for (std::size_t i = 0; i < times_.size() && even; ++i)
    even = std::fabs(times_[i] - (times_.front() + h * static_cast<double>(i))) <= 1e-9 * h;
  step_ = even ? h : 0.0;
}

TimeSeries TimeSeries::read_csv(const std::filesystem::path& file, const Column& column, bool periodic) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Error(fmt::format("{}: cannot read the file", file.string()));
  const std::string name = file.string();
  std::string line;
  std::size_t line_no = 0, time_col = 0, value_col = 0, cells_per_row = 0;
  std::vector<double> times, values;
  std::size_t blank_line = 0;  // a blank line is allowed only after the last row
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::string_view view(line);
    if (line_no == 1 && view.substr(0, 3) == "\xEF\xBB\xBF") view.remove_prefix(3);
    if (trim(view).empty()) {
      if (line_no == 1) throw Error(fmt::format("{}:1: the header line is empty", name));
      if (!blank_line) blank_line = line_no;
      continue;
    }
    if (blank_line) throw Error(fmt::format("{}:{}: blank line inside the data", name, blank_line));
    const auto cells = split_cells(view);
    if (line_no == 1) {
      std::vector<std::string> header(cells.begin(), cells.end());
      auto find = [&](const std::string& col) {
        const auto it = std::find(header.begin(), header.end(), col);
        if (it == header.end())
          throw Error(fmt::format("{}:1: no column '{}' (the header has: {}){}", name, col, fmt::join(header, ", "),
                                  did_you_mean(col, header)));
        if (std::count(header.begin(), header.end(), col) > 1)
          throw Error(fmt::format("{}:1: column '{}' appears twice", name, col));
        return static_cast<std::size_t>(it - header.begin());
      };
      time_col = find(column.time);
      value_col = find(column.value);
      cells_per_row = header.size();
      continue;
    }
    if (cells.size() != cells_per_row)
      throw Error(fmt::format("{}:{}: {} cells, the header has {}", name, line_no, cells.size(), cells_per_row));
    double t = 0, v = 0;
    if (!parse_finite(cells[time_col], t))
      throw Error(fmt::format("{}:{}: {}: '{}' is not a finite number", name, line_no, column.time, cells[time_col]));
    if (!parse_finite(cells[value_col], v))
      throw Error(fmt::format("{}:{}: {}: '{}' is not a finite number", name, line_no, column.value, cells[value_col]));
    v *= column.scale;
    if (!times.empty() && t == times.back())
      throw Error(fmt::format("{}:{}: {}: time {} appears twice", name, line_no, column.time, t));
    if (!times.empty() && t < times.back())
      throw Error(fmt::format("{}:{}: {}: time {} is before the previous row's {} (times must increase)", name, line_no,
                              column.time, t, times.back()));
    if (v < column.min || v > column.max)
      throw Error(fmt::format("{}:{}: {}: {} is outside the declared bounds [{}, {}]", name, line_no, column.value, v,
                              column.min, column.max));
    if (times.size() >= kMaxRows) throw Error(fmt::format("{}:{}: more than {} rows", name, line_no, kMaxRows));
    times.push_back(t);
    values.push_back(v);
  }
  if (line_no == 0) throw Error(fmt::format("{}:1: the file is empty", name));
  if (times.size() < 2) throw Error(fmt::format("{}:{}: at least two rows are needed", name, line_no));
  if (periodic && times.front() != 0.0)
    throw Error(fmt::format("{}:2: a periodic signal's times start at 0 (its period is the last time), not {}", name,
                            times.front()));
  return TimeSeries(std::move(times), std::move(values), periodic);
}

double TimeSeries::at(double t) const noexcept {
  const std::size_t n = times_.size();
  if (periodic_) {
    t = std::fmod(t, times_.back());
    if (t < 0) t += times_.back();
  }
  if (t <= times_.front()) return values_.front();
  if (t >= times_.back()) return values_.back();
  std::size_t i;
  if (step_ > 0) {
    i = std::min(static_cast<std::size_t>((t - times_.front()) / step_), n - 2);
  } else {
    i = static_cast<std::size_t>(std::upper_bound(times_.begin(), times_.end(), t) - times_.begin()) - 1;
  }
  const double w = (t - times_[i]) / (times_[i + 1] - times_[i]);
  return values_[i] + w * (values_[i + 1] - values_[i]);
}

SignalSet SignalSet::read(const ConfigNode& section) {
  SignalSet s;
  for (const auto& name : section.keys()) {
    const auto n = section.child(name);
    n.choice("type", {"table"}, "table");
    Signal sig;
    TimeSeries::Column col;
    col.time = n.string("time");
    col.value = n.string("column");
    col.scale = n.number("scale", 1.0);
    sig.min = col.min = n.number("min");
    sig.max = col.max = n.number("max");
    if (!(sig.min <= sig.max)) n.fail("max", fmt::format("max {} is below min {}", sig.max, sig.min));
    n.string("unit", "");
    const bool periodic = n.boolean("periodic", false);
    sig.file_names = n.strings("files");
    if (sig.file_names.empty()) n.fail("files", "name at least one CSV file");
    for (const auto& f : sig.file_names) {
      std::filesystem::path p(f);
      if (p.is_relative()) p = section.document().base_dir / p;
      if (!std::filesystem::is_regular_file(p)) n.fail("files", fmt::format("no such file: {}", p.string()));
      try {
        sig.files.push_back(TimeSeries::read_csv(p, col, periodic));
      } catch (const Error& e) {
        n.fail("files", e.what());
      }
    }
    // offset: "period" (uniform over the drawn file's period), a number, or [min, max] in s.
    if (n.peek("offset") == std::optional<std::string>("period")) {
      if (!periodic) n.fail("offset", "'period' needs periodic: true");
      n.string("offset");
      sig.offset_over_period = true;
    } else if (n.has("offset") && !n.peek("offset")) {
      const auto r = n.numbers("offset");
      if (r.size() != 2 || !(r[0] <= r[1]))
        n.fail("offset", "expected [min, max] with min <= max, a number or 'period'");
      sig.offset_lo = r[0];
      sig.offset_hi = r[1];
    } else {
      sig.offset_lo = sig.offset_hi = n.number("offset", 0.0);
    }
    n.finish();
    s.names_.push_back(name);
    s.draw_names_.push_back(name + ".file");
    s.draw_names_.push_back(name + ".offset");
    s.signals_.push_back(std::move(sig));
  }
  section.finish();
  return s;
}

void SignalSet::draw(Rng& rng, std::span<double> draws) const {
  for (std::size_t i = 0; i < signals_.size(); ++i) {
    const auto& s = signals_[i];
    const auto f = s.files.size() == 1 ? 0 : rng.below(s.files.size());
    draws[2 * i] = static_cast<double>(f);
    draws[2 * i + 1] = s.offset_over_period         ? rng.uniform(0.0, s.files[f].period())
                       : s.offset_lo == s.offset_hi ? s.offset_lo
                                                    : rng.uniform(s.offset_lo, s.offset_hi);
  }
}

void SignalSet::default_draws(std::span<double> draws) const {
  for (std::size_t i = 0; i < signals_.size(); ++i) {
    draws[2 * i] = 0.0;
    draws[2 * i + 1] = signals_[i].offset_over_period ? 0.0 : signals_[i].offset_lo;
  }
}

void SignalSet::check_draws(std::span<const double> draws) const {
  if (draws.size() != draw_count())
    throw Error(fmt::format("{} signal draws given, the problem has {}", draws.size(), draw_count()));
  for (std::size_t i = 0; i < signals_.size(); ++i) {
    const double f = draws[2 * i], off = draws[2 * i + 1];
    if (!(f >= 0) || f != std::floor(f) || f >= static_cast<double>(signals_[i].files.size()))
      throw Error(fmt::format("{} = {} is not a file index below {}", draw_names_[2 * i], f, signals_[i].files.size()));
    if (!std::isfinite(off)) throw Error(fmt::format("{} = {} is not finite", draw_names_[2 * i + 1], off));
  }
}

void SignalSet::sample(std::span<const double> draws, double t, std::span<double> out) const noexcept {
  for (std::size_t i = 0; i < signals_.size(); ++i)
    out[i] = signals_[i].files[static_cast<std::size_t>(draws[2 * i])].at(draws[2 * i + 1] + t);
}

}  // namespace mdp
