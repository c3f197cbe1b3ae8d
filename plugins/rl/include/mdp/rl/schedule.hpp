#pragma once
// A per-episode schedule for a learner's rate (epsilon, alpha), evaluated at the start of each
// episode e of a training of N episodes:
//   constant     v
//   linear       start + (end - start) * e / n for e < n, then end; n = round(over * N)
//   exponential  start * (end / start)^(e / n) for e < n, then end (start, end > 0)
//   step         values[k] for e in [s_k, s_{k+1}), s_0 = 0, s_k = round(at[k-1] * N) (or episodes given
//                as such, for the old `epsilon_until_episode` key)
// Rounding is std::lround (halves away from zero), as the old `epsilon_until` key.
#include <string>
#include <string_view>
#include <vector>

#include "mdp/config.hpp"
#include "mdp/params.hpp"
#include "mdp/plugin.hpp"

namespace mdp::rl {

struct Schedule {
  enum class Kind { constant, linear, exponential, step };
  Kind kind = Kind::constant;
  double start = 0.0;  ///< constant: the value
  double end = 0.0;
  double over = 1.0;             ///< linear, exponential: fraction of the episodes
  std::vector<double> values;    ///< step: one more than the switch points
  std::vector<double> at;        ///< step: switch points as fractions of the episodes ...
  std::vector<long> at_episode;  ///< ... or as episodes (when given: the old absolute key)

  static Schedule constant(double v) { return Schedule{Kind::constant, v, v, 1.0, {}, {}, {}}; }
  /// The value of episode `e` (0-based) of a training of `episodes` episodes.
  double at_episode_value(long e, long episodes) const;
  /// Step schedules: the episodes at which the value switches (s_1, s_2, ...).
  std::vector<long> switches(long episodes) const;
  /// Linear and exponential: the episode n at which the decay ends.
  long decay_end(long episodes) const;
  /// The events a training of `episodes` episodes passes through, labelled with `symbol` ("ε").
  std::vector<ScheduleEvent> events(std::string_view symbol, long episodes) const;
  /// "0.1", "linear 0.3 → 0.01 over 0.5", "step 0.2, 0.05 at 0.5".
  std::string describe() const;
  /// The first value (a constant's value).
  double first() const { return kind == Kind::step ? values.front() : start; }
};

/// What a schedule's values may be: [min, max], min excluded when `min_open` (alpha > 0).
struct ScheduleLimits {
  Range range;
  std::string what;  ///< "an exploration rate", "a step size"
};

/// Reads `key` of `n`: a number (constant) or a schedule map {schedule: linear | exponential | step, ...}.
/// Only for a map; the caller reads a plain number itself (so old files record as before).
Schedule read_schedule_map(const ConfigNode& n, std::string_view key, const ScheduleLimits& limits);
/// True when `key` of `n` is present and not a scalar (a schedule map).
bool is_schedule_map(const ConfigNode& n, std::string_view key);
/// The schedule's fields as named parameters `key.start`, `key.end`, `key.over` (linear, exponential)
/// or `key` (constant), with the ranges read_schedule_map accepts.
void add_schedule_parameters(ParameterSet& s, std::string_view key, const Schedule& sch, const ScheduleLimits& limits,
                             const std::string& description);

}  // namespace mdp::rl
