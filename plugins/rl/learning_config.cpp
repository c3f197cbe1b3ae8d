// The tile-coded TD solvers' `solver:` section (see learning_config.hpp).
#include "mdp/rl/learning_config.hpp"

#include <cmath>
#include <limits>

#include <fmt/format.h>

namespace mdp::rl {
namespace {

std::size_t tilings_of(const std::vector<TilingGroup>& tiles) {
  std::size_t n = 0;
  for (const auto& g : tiles) n += g.tilings;
  return n;
}

const ScheduleLimits epsilon_limits{Range::unit(), "an exploration rate"};
const ScheduleLimits alpha_limits{Range::positive(), "a step size"};

// The old keys beside a plain epsilon, as today: the step schedule [epsilon, epsilon_after].
void read_old_epsilon(LearningConfig& c, const ConfigNode& n) {
  c.epsilon = n.number("epsilon", 0.1, Range::unit());
  if (n.has("epsilon_until_episode")) {
    if (n.has("epsilon_until"))
      n.fail("epsilon_until_episode", "give either epsilon_until (a fraction) or epsilon_until_episode, not both");
    c.epsilon_until_episode = static_cast<long>(n.integer("epsilon_until_episode", Range{0, 1e12}));
  } else {
    c.epsilon_until = n.number("epsilon_until", 0.95, Range::unit());
  }
  c.epsilon_after = n.number("epsilon_after", 0.0, Range::unit());
}

void read_epsilon(LearningConfig& c, const ConfigNode& n) {
  if (!is_schedule_map(n, "epsilon")) return read_old_epsilon(c, n);
  for (const char* old : {"epsilon_until", "epsilon_until_episode", "epsilon_after"})
    if (n.has(old))
      n.fail(old, fmt::format("'{}' belongs to a plain epsilon; with an epsilon schedule map, give the schedule "
                              "alone (e.g. {{schedule: step, values: [0.16, 0], at: [0.95]}})",
                              old));
  c.epsilon_old_keys = false;
  c.epsilon_schedule = read_schedule_map(n, "epsilon", epsilon_limits);
  c.epsilon = c.epsilon_schedule.first();
}

void read_alpha(LearningConfig& c, const ConfigNode& n) {
  if (is_schedule_map(n, "alpha")) {
    c.alpha = read_schedule_map(n, "alpha", alpha_limits);
    c.alpha_raw = c.alpha.first();
  } else {
    c.alpha_raw = n.number("alpha", 0.1, Range::positive());
    c.alpha = Schedule::constant(c.alpha_raw);
  }
}

// A schedule in words; a step schedule as the old keys were described ("0.16 for episodes < 190000
// then 0"), so the same schedule written either way describes (and writes its policy) identically.
std::string describe_schedule(const Schedule& s, long episodes) {
  if (s.kind != Schedule::Kind::step) return s.describe();
  const auto sw = s.switches(episodes);
  if (sw.empty()) return fmt::format("{:g}", s.values.front());
  std::string out;
  for (std::size_t k = 0; k < sw.size(); ++k)
    out += fmt::format("{}{:g} for episodes < {}", k ? ", " : "", s.values[k], sw[k]);
  return fmt::format("{} then {:g}", out, s.values.back());
}

std::string describe_extras(const LearningConfig& c) {
  std::string s;
  std::vector<std::string> scales;
  for (const auto& g : c.tiles)
    if (g.alpha_scale != 1.0) scales.push_back(fmt::format("{} x{:g}", g.name, g.alpha_scale));
  if (!scales.empty()) s += fmt::format(", alpha_scale {}", fmt::join(scales, ", "));
  std::vector<std::string> f;
  for (const auto& x : c.features) f.push_back(fmt::format("{} = {}{}", x.name, x.sensor ? "sensor " : "", x.text));
  if (!f.empty()) s += fmt::format(", features {}", fmt::join(f, "; "));
  if (c.plant_count > 0) s += fmt::format(", trained on {} plants within ±{:g} %", c.plant_count, 100 * c.plant_level);
  return s;
}

void read_plant_variation(LearningConfig& c, const Problem& p, const ConfigNode& n) {
  if (!n.has("plant_variation")) return;
  const auto v = n.child("plant_variation");
  c.plant_level = v.number("level", Range{0, max_plant_level(p.plant_variation())});  // (a fit's: in sd)
  c.plant_count = static_cast<long>(v.integer("plants", 32, Range{1, 10000}));
  v.finish();
  if (p.plant_variation().empty())
    n.fail("plant_variation", "training on perturbed plants needs the problem's top-level `plant_variation:` section");
}

}  // namespace

LearningConfig LearningConfig::read(const Problem& p, const ConfigNode& n, const LearningKeys& keys) {
  LearningConfig c;
  if (n.has("features")) c.features = read_features(n, p);
  c.tiles = read_tiling_groups(n, "tiles", p.state_space(), p.actions(), feature_names(c.features));
  c.episodes = static_cast<long>(n.integer("episodes", 1000, Range{1, 1e12}));
  read_alpha(c, n);
  c.alpha_per_tiling = n.boolean("alpha_per_tiling", false);
  c.settings.lambda = n.number("lambda", keys.lambda_default, Range::unit());
  c.settings.gamma = n.number("gamma", p.discount(), Range::unit());
  if (keys.traces) {
    c.traces = n.choice("traces", {"replacing", "accumulating"}, "replacing");
    c.settings.accumulating = c.traces == "accumulating";
  } else {
    // Dutch traces are part of the algorithm: the key may only name them (so a file written for
    // sarsa-lambda with `traces: replacing` is refused, not silently changed).
    c.traces = n.choice("traces", {"dutch"}, "dutch");
    c.settings.accumulating = false;
  }
  read_epsilon(c, n);
  c.eval_every = static_cast<long>(n.integer("eval_every", 0, Range{0, 1e12}));
  c.settings.max_abs = n.number("divergence_bound", 1e9, Range::positive());
  c.settings.init = n.number("initial_weight", 0.0);
  c.settings.alpha = c.alpha_at(0);
  read_plant_variation(c, p, n);
  return c;
}

double LearningConfig::alpha_at(long episode) const {
  const double a = alpha.at_episode_value(episode, episodes);
  return alpha_per_tiling ? a / static_cast<double>(tilings_of(tiles)) : a;
}

Schedule LearningConfig::epsilon_steps() const {
  if (!epsilon_old_keys) return epsilon_schedule;
  Schedule s;
  s.kind = Schedule::Kind::step;
  s.values = {epsilon, epsilon_after};
  s.start = epsilon;
  s.end = epsilon_after;
  s.at_episode = {epsilon_switch()};
  return s;
}

long LearningConfig::epsilon_switch() const {
  if (epsilon_until_episode >= 0) return epsilon_until_episode;
  if (epsilon_old_keys) return std::lround(epsilon_until * static_cast<double>(episodes));
  if (epsilon_schedule.kind == Schedule::Kind::step) {
    const auto s = epsilon_schedule.switches(episodes);
    return s.empty() ? episodes : s.front();
  }
  return epsilon_schedule.kind == Schedule::Kind::constant ? episodes : epsilon_schedule.decay_end(episodes);
}

std::vector<ScheduleEvent> LearningConfig::schedule() const {
  auto events = epsilon_steps().events("ε", episodes);
  for (auto& e : alpha.events("α", episodes)) events.push_back(std::move(e));
  return events;
}

TileCoder LearningConfig::coder(const Problem& p) const {
  return TileCoder(tiles, p.state_space(), p.actions(), feature_names(features));
}

ParameterSet LearningConfig::parameters() const {
  // The ranges read() accepts. Parameter ranges are closed: the smallest positive double stands
  // for "> 0", and unbounded sides are infinite.
  constexpr double inf = std::numeric_limits<double>::infinity();
  constexpr double above_zero = std::numeric_limits<double>::min();
  ParameterSet s;
  add_schedule_parameters(s, "alpha", alpha, alpha_limits,
                          alpha_per_tiling ? "step size, divided by the number of tilings" : "step size per weight");
  s.add({"lambda", settings.lambda, 0.0, 1.0, false, "trace decay"});
  s.add({"gamma", settings.gamma, 0.0, 1.0, false, "discount"});
  if (epsilon_old_keys) {
    s.add({"epsilon", epsilon, 0.0, 1.0, false, "exploration rate until the switch"});
    if (epsilon_until_episode >= 0)
      s.add({"epsilon_until_episode", static_cast<double>(epsilon_until_episode), 0.0, 1e12, true,
             "episode at which the exploration rate switches"});
    else
      s.add({"epsilon_until", epsilon_until, 0.0, 1.0, false, "fraction of the episodes run with epsilon"});
    s.add({"epsilon_after", epsilon_after, 0.0, 1.0, false, "exploration rate after the switch"});
  } else {
    add_schedule_parameters(s, "epsilon", epsilon_schedule, epsilon_limits, "exploration rate");
  }
  s.add({"episodes", static_cast<double>(episodes), 1.0, 1e12, true, "training episodes"});
  s.add({"initial_weight", settings.init, -inf, inf, false, "initial value of every weight"});
  s.add({"divergence_bound", settings.max_abs, above_zero, inf, false, "|TD error| or |w| that counts as divergence"});
  return s;
}

std::string LearningConfig::describe(std::string_view name) const {
  const std::string a =
      alpha.kind == Schedule::Kind::constant
          ? fmt::format("alpha {:g}{} (per weight {:g})", alpha_raw, alpha_per_tiling ? "/tilings" : "", settings.alpha)
          : fmt::format("alpha {}{}", describe_schedule(alpha, episodes),
                        alpha_per_tiling ? " (/tilings per weight)" : "");
  const std::string e = fmt::format("epsilon {}", describe_schedule(epsilon_steps(), episodes));
  return fmt::format("{}: {} tilings in {} groups, {}, gamma {:g}, lambda {:g}, {} traces, {}, {} episodes{}", name,
                     tilings_of(tiles), tiles.size(), a, settings.gamma, settings.lambda, traces, e, episodes,
                     describe_extras(*this));
}

}  // namespace mdp::rl
