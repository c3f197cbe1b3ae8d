#pragma once
// Exogenous signals: inputs the controller does not choose and the state does not hold (a drive
// cycle's vehicle speed). A problem declares them in its `signals:` section; each scenario draws
// what picks a signal's trajectory (which file, a start offset), and an episode samples every signal
// at each step's start and holds it over the step (Episode::signals). Transitions, rewards, sensors
// and metrics read them by name (BuildContext::signals gives the order).
#include <cstddef>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "mdp/config.hpp"
#include "mdp/rng.hpp"

namespace mdp {

/// A time series from one CSV column: strictly increasing times, linear between samples, held at
/// the ends or wrapped with period equal to the last time (which then must start at 0).
class TimeSeries {
 public:
  struct Column {
    std::string time;                  ///< name of the time column (s)
    std::string value;                 ///< name of the value column
    double min = -1e300, max = 1e300;  ///< declared bounds of the value (inclusive)
    double scale = 1.0;                ///< applied to every value before the bound check
  };
  /// Strict reader: a missing column, a missing or non-numeric (NaN, inf, empty) cell, a row with
  /// the wrong number of cells, a time not above the previous one, a value outside the bounds, or
  /// fewer than two rows is an Error "FILE:LINE: ...". A UTF-8 BOM and CRLF line ends are accepted.
  static TimeSeries read_csv(const std::filesystem::path& file, const Column& column, bool periodic);
  TimeSeries() = default;
  TimeSeries(std::vector<double> times, std::vector<double> values, bool periodic);

  /// The value at time t (s): linear interpolation; periodic: t wrapped into [0, period).
  [[nodiscard]] double at(double t) const noexcept;
  [[nodiscard]] double period() const noexcept { return times_.back(); }
  [[nodiscard]] bool periodic() const noexcept { return periodic_; }
  [[nodiscard]] const std::vector<double>& times() const noexcept { return times_; }
  [[nodiscard]] const std::vector<double>& values() const noexcept { return values_; }

 private:
  std::vector<double> times_, values_;
  bool periodic_ = false;
  double step_ = 0.0;  ///< > 0 when the times are evenly spaced (direct indexing)
};

/// The problem's `signals:` section: signal names in file order, the per-scenario draws behind
/// them, and the sampling of every signal at a time from those draws. Immutable after loading.
class SignalSet {
 public:
  SignalSet() = default;
  /// Reads `signals:` (absent: no signals). Errors name FILE:LINE:COL and the key.
  static SignalSet read(const ConfigNode& section);

  [[nodiscard]] bool empty() const noexcept { return signals_.empty(); }
  [[nodiscard]] std::size_t size() const noexcept { return signals_.size(); }
  [[nodiscard]] const std::vector<std::string>& names() const noexcept { return names_; }
  /// Names of the per-scenario draws ("v_car.file", "v_car.offset"), in scenario order.
  [[nodiscard]] const std::vector<std::string>& draw_names() const noexcept { return draw_names_; }
  [[nodiscard]] std::size_t draw_count() const noexcept { return draw_names_.size(); }
  /// The declared bounds of signal i.
  [[nodiscard]] double min(std::size_t i) const noexcept { return signals_[i].min; }
  [[nodiscard]] double max(std::size_t i) const noexcept { return signals_[i].max; }
  /// The time series of signal i's file f (for tests and documentation).
  [[nodiscard]] const TimeSeries& series(std::size_t i, std::size_t f) const { return signals_[i].files.at(f); }

  /// Draws one scenario's values (draw_count() of them).
  void draw(Rng& rng, std::span<double> draws) const;
  /// The draws used when a start state comes without them (mdp simulate --start): each signal's
  /// first file at its lowest offset.
  void default_draws(std::span<double> draws) const;
  /// Checks draws given with a start state; throws Error naming the bad one.
  void check_draws(std::span<const double> draws) const;
  /// Every signal at time t (s from the episode's start), from a scenario's draws. Allocation-free.
  void sample(std::span<const double> draws, double t, std::span<double> out) const noexcept;

 private:
  struct Signal {
    std::vector<TimeSeries> files;
    std::vector<std::string> file_names;
    double offset_lo = 0.0, offset_hi = 0.0;
    bool offset_over_period = false;  ///< offset uniform over [0, period of the drawn file)
    double min = 0.0, max = 0.0;
  };
  std::vector<Signal> signals_;
  std::vector<std::string> names_, draw_names_;
};

}  // namespace mdp
