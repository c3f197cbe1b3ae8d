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

}  // namespace

LearningConfig LearningConfig::read(const Problem& p, const ConfigNode& n, const LearningKeys& keys) {
  LearningConfig c;
  c.tiles = read_tiling_groups(n, "tiles", p.state_space(), p.actions());
  c.episodes = static_cast<long>(n.integer("episodes", 1000, Range{1, 1e12}));
  c.alpha_raw = n.number("alpha", 0.1, Range::positive());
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
  c.epsilon = n.number("epsilon", 0.1, Range::unit());
  if (n.has("epsilon_until_episode")) {
    if (n.has("epsilon_until"))
      n.fail("epsilon_until_episode", "give either epsilon_until (a fraction) or epsilon_until_episode, not both");
    c.epsilon_until_episode = static_cast<long>(n.integer("epsilon_until_episode", Range{0, 1e12}));
  } else {
    c.epsilon_until = n.number("epsilon_until", 0.95, Range::unit());
  }
  c.epsilon_after = n.number("epsilon_after", 0.0, Range::unit());
  c.eval_every = static_cast<long>(n.integer("eval_every", 0, Range{0, 1e12}));
  c.settings.max_abs = n.number("divergence_bound", 1e9, Range::positive());
  c.settings.init = n.number("initial_weight", 0.0);
  const auto tilings = static_cast<double>(tilings_of(c.tiles));
  c.settings.alpha = c.alpha_per_tiling ? c.alpha_raw / tilings : c.alpha_raw;
  return c;
}

long LearningConfig::epsilon_switch() const {
  if (epsilon_until_episode >= 0) return epsilon_until_episode;
  return std::lround(epsilon_until * static_cast<double>(episodes));
}

std::vector<ScheduleEvent> LearningConfig::schedule() const {
  const long at = epsilon_switch();
  if (at <= 0 || at >= episodes || epsilon == epsilon_after) return {};  // one rate throughout
  return {ScheduleEvent{at, fmt::format("ε {:g} → {:g}", epsilon, epsilon_after)}};
}

ParameterSet LearningConfig::parameters() const {
  // The ranges read() accepts. Parameter ranges are closed: the smallest positive double stands
  // for "> 0", and unbounded sides are infinite.
  constexpr double inf = std::numeric_limits<double>::infinity();
  constexpr double above_zero = std::numeric_limits<double>::min();
  ParameterSet s;
  s.add({"alpha", alpha_raw, above_zero, inf, false,
         alpha_per_tiling ? "step size, divided by the number of tilings" : "step size per weight"});
  s.add({"lambda", settings.lambda, 0.0, 1.0, false, "trace decay"});
  s.add({"gamma", settings.gamma, 0.0, 1.0, false, "discount"});
  s.add({"epsilon", epsilon, 0.0, 1.0, false, "exploration rate until the switch"});
  if (epsilon_until_episode >= 0)
    s.add({"epsilon_until_episode", static_cast<double>(epsilon_until_episode), 0.0, 1e12, true,
           "episode at which the exploration rate switches"});
  else
    s.add({"epsilon_until", epsilon_until, 0.0, 1.0, false, "fraction of the episodes run with epsilon"});
  s.add({"epsilon_after", epsilon_after, 0.0, 1.0, false, "exploration rate after the switch"});
  s.add({"episodes", static_cast<double>(episodes), 1.0, 1e12, true, "training episodes"});
  s.add({"initial_weight", settings.init, -inf, inf, false, "initial value of every weight"});
  s.add({"divergence_bound", settings.max_abs, above_zero, inf, false, "|TD error| or |w| that counts as divergence"});
  return s;
}

std::string LearningConfig::describe(std::string_view name) const {
  return fmt::format(
      "{}: {} tilings in {} groups, alpha {:g}{} (per weight {:g}), gamma {:g}, lambda {:g}, "
      "{} traces, epsilon {:g} for episodes < {} then {:g}, {} episodes",
      name, tilings_of(tiles), tiles.size(), alpha_raw, alpha_per_tiling ? "/tilings" : "", settings.alpha,
      settings.gamma, settings.lambda, traces, epsilon, epsilon_switch(), epsilon_after, episodes);
}

}  // namespace mdp::rl
