// Reading the controller's section (strict ConfigNode accessors).
#include <algorithm>

#include <fmt/format.h>

#include "mdp/mpc/options.hpp"

namespace mdp::mpc {

MpcOptions read_options(const Problem& problem, const ConfigNode& node) {
  MpcOptions o;
  o.horizon = static_cast<int>(node.integer("horizon", o.horizon, Range{1, kMaxHorizon}));
  o.block = static_cast<int>(node.integer("block", std::min(o.block, o.horizon), Range{1, kMaxBlock}));
  if (o.block > o.horizon)
    node.fail("block", fmt::format("{} steps is longer than the horizon ({} steps)", o.block, o.horizon));
  o.discounted = node.boolean("discounted", false);
  const auto terminal = node.optional_child("terminal");
  o.terminal_hold = static_cast<int>(terminal.integer("hold", 0, Range{0, 1e6}));
  terminal.finish();
  if (node.has("step_reward_bound")) o.step_reward_bound = node.number("step_reward_bound");
  o.reachable_bound = node.boolean("reachable_bound", false);
  o.fused_step = node.boolean("fused_step", true);
  if (o.reachable_bound && !problem.bounds_rewards())
    node.fail("reachable_bound",
              "this problem's transition and reward cannot bound themselves over boxes of states (the thermal "
              "network and the comfort-energy reward can)");
  const auto method = node.choice("method", {"exact", "relaxation"}, std::string("exact"));
  o.method = method == "relaxation" ? MpcOptions::Method::relaxation : MpcOptions::Method::exact;
  if (node.has("forecast") || !problem.signals().empty())
    o.forecast = node.choice("forecast", {"perfect", "hold"}, std::string("perfect")) == "hold"
                     ? MpcOptions::Forecast::hold
                     : MpcOptions::Forecast::perfect;
  if (o.method == MpcOptions::Method::relaxation && !problem.signals().empty())
    node.fail("method", "method: relaxation steps the transition without the problem's signals; use method: exact");
  if (o.method == MpcOptions::Method::relaxation) {
    const auto r = node.optional_child("relaxation");
    o.algorithm = r.choice("algorithm", {"sbplx", "neldermead", "bobyqa", "cobyla", "praxis"}, o.algorithm);
    o.max_evaluations = static_cast<int>(r.integer("max_evaluations", o.max_evaluations, Range{10, 1e6}));
    r.finish();
  } else if (node.has("relaxation")) {
    node.fail("relaxation", "is only used with method: relaxation");
  }
  return o;
}

}  // namespace mdp::mpc
