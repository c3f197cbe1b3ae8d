// Per-episode schedules of a learner's rates (see schedule.hpp).
#include "mdp/rl/schedule.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

namespace mdp::rl {
namespace {

long rounded(double fraction, long episodes) { return std::lround(fraction * static_cast<double>(episodes)); }

const char* kind_name(Schedule::Kind k) {
  switch (k) {
    case Schedule::Kind::linear:
      return "linear";
    case Schedule::Kind::exponential:
      return "exponential";
    case Schedule::Kind::step:
      return "step";
    case Schedule::Kind::constant:
      break;
  }
  return "constant";
}

Schedule read_decay(const ConfigNode& m, Schedule::Kind kind, const ScheduleLimits& lim) {
  Schedule s;
  s.kind = kind;
  s.start = m.number("start", lim.range);
  s.end = m.number("end", lim.range);
  s.over = m.number("over", 1.0, Range{0.0, 1.0, true});
  if (kind == Schedule::Kind::exponential) {
    if (!(s.start > 0)) m.fail("start", fmt::format("an exponential schedule needs start > 0 (got {:g})", s.start));
    if (!(s.end > 0)) m.fail("end", fmt::format("an exponential schedule needs end > 0 (got {:g})", s.end));
  }
  return s;
}

Schedule read_step(const ConfigNode& m, const ScheduleLimits& lim) {
  Schedule s;
  s.kind = Schedule::Kind::step;
  s.values = m.numbers("values", lim.range);
  s.at = m.numbers("at", Range{0.0, 1.0, true});
  if (s.values.empty()) m.fail("values", "a step schedule needs at least one value");
  if (s.at.size() + 1 != s.values.size())
    m.fail("at", fmt::format("a step schedule needs one switch point fewer than values ({} values, {} points)",
                             s.values.size(), s.at.size()));
  for (std::size_t i = 1; i < s.at.size(); ++i)
    if (!(s.at[i] > s.at[i - 1]))
      m.fail("at", fmt::format("switch points must increase strictly (point {} is {:g}, after {:g})", i + 1, s.at[i],
                               s.at[i - 1]));
  s.start = s.values.front();
  s.end = s.values.back();
  return s;
}

}  // namespace

double Schedule::at_episode_value(long e, long episodes) const {
  switch (kind) {
    case Kind::constant:
      return start;
    case Kind::linear: {
      const long n = decay_end(episodes);
      if (e >= n) return end;
      return start + (end - start) * (static_cast<double>(e) / static_cast<double>(n));
    }
    case Kind::exponential: {
      const long n = decay_end(episodes);
      if (e >= n) return end;
      return start * std::pow(end / start, static_cast<double>(e) / static_cast<double>(n));
    }
    case Kind::step: {
      std::size_t k = 0;
      const std::size_t points = at_episode.empty() ? at.size() : at_episode.size();
      while (k < points && e >= (at_episode.empty() ? rounded(at[k], episodes) : at_episode[k])) ++k;
      return values[k];
    }
  }
  return start;
}

std::vector<long> Schedule::switches(long episodes) const {
  std::vector<long> out;
  if (kind != Kind::step) return out;
  if (!at_episode.empty()) return at_episode;
  for (double f : at) out.push_back(rounded(f, episodes));
  return out;
}

long Schedule::decay_end(long episodes) const { return rounded(over, episodes); }

std::vector<ScheduleEvent> Schedule::events(std::string_view symbol, long episodes) const {
  std::vector<ScheduleEvent> out;
  if (kind == Kind::step) {
    const auto s = switches(episodes);
    for (std::size_t k = 0; k < s.size(); ++k) {
      // Only switches inside the run that change the value (as the old single switch).
      if (s[k] <= 0 || s[k] >= episodes) continue;
      const double before = at_episode_value(s[k] - 1, episodes), after = at_episode_value(s[k], episodes);
      if (before != after) out.push_back({s[k], fmt::format("{} {:g} → {:g}", symbol, before, after)});
    }
  } else if (kind != Kind::constant) {
    const long n = decay_end(episodes);
    if (n > 0 && n < episodes && start != end)
      out.push_back({n, fmt::format("{} {} decay {:g} → {:g} ends", symbol, kind_name(kind), start, end)});
  }
  return out;
}

std::string Schedule::describe() const {
  switch (kind) {
    case Kind::constant:
      return fmt::format("{:g}", start);
    case Kind::linear:
    case Kind::exponential:
      return fmt::format("{} {:g} → {:g} over {:g} of the episodes", kind_name(kind), start, end, over);
    case Kind::step:
      if (!at_episode.empty())
        return fmt::format("step {:g} at episodes {}", fmt::join(values, ", "), fmt::join(at_episode, ", "));
      return fmt::format("step {:g} at {:g}", fmt::join(values, ", "), fmt::join(at, ", "));
  }
  return {};
}

bool is_schedule_map(const ConfigNode& n, std::string_view key) { return n.has(key) && !n.peek(key); }

Schedule read_schedule_map(const ConfigNode& n, std::string_view key, const ScheduleLimits& limits) {
  const ConfigNode m = n.child(key);
  const std::string kind = m.choice("schedule", {"linear", "exponential", "step"});
  Schedule s = kind == "step"
                   ? read_step(m, limits)
                   : read_decay(m, kind == "linear" ? Schedule::Kind::linear : Schedule::Kind::exponential, limits);
  m.finish();
  return s;
}

void add_schedule_parameters(ParameterSet& s, std::string_view key, const Schedule& sch, const ScheduleLimits& limits,
                             const std::string& description) {
  // Closed ranges: the smallest positive double stands for "> 0".
  const double lo = !limits.range.min_open  ? limits.range.min
                    : limits.range.min == 0 ? std::numeric_limits<double>::min()
                                            : std::nextafter(limits.range.min, limits.range.max);
  const double hi = limits.range.max;
  const std::string k(key);
  switch (sch.kind) {
    case Schedule::Kind::constant:
      s.add({k, sch.start, lo, hi, false, description});
      break;
    case Schedule::Kind::linear:
    case Schedule::Kind::exponential: {
      const bool expo = sch.kind == Schedule::Kind::exponential;
      const double elo = expo ? std::max(lo, std::numeric_limits<double>::min()) : lo;
      s.add({k + ".start", sch.start, elo, hi, false, description + ", first episode"});
      s.add({k + ".end", sch.end, elo, hi, false, description + ", after the decay"});
      s.add({k + ".over", sch.over, std::numeric_limits<double>::min(), 1.0, false,
             "fraction of the episodes over which " + k + " decays"});
      break;
    }
    case Schedule::Kind::step:
      break;  // a list: set `key.values` and `key.at` as lists with --set
  }
}

}  // namespace mdp::rl
