#pragma once
// The per-algorithm part of the TD learner (td_learner.hpp), after AI-Toolbox's OffPolicyTemplate,
// where an algorithm supplies only its trace discount: here each rule gives the value its target
// bootstraps from (before gamma), its trace discount after a step (1: z *= gamma lambda as usual,
// 0: every trace cut), and what selection must compute for it. Everything else is shared.
#include "mdp/rl/td_learner.hpp"

namespace mdp::rl::rules {

using Choice = TdLearner::Choice;

struct Sarsa {
  static constexpr bool all_values = false;   // needs every action's value at every step
  static constexpr bool greedy_mean = false;  // needs the mean over the greedy set and over all actions
  static constexpr bool dutch = false;        // true online's dutch traces and correction
  static double target(const Choice& c, double /*epsilon*/) noexcept { return c.q; }
  static double trace_discount(const Choice& /*c*/) noexcept { return 1.0; }
};

/// Watkins's Q(lambda): bootstraps from the maximum; an exploratory action cuts every trace.
struct QLambda : Sarsa {
  static constexpr bool all_values = true;
  static double target(const Choice& c, double) noexcept { return c.greedy ? c.q : c.best; }
  static double trace_discount(const Choice& c) noexcept { return c.greedy ? 1.0 : 0.0; }
};

/// Expected Sarsa(lambda): the epsilon-greedy policy's expected value.
struct ExpectedSarsa : Sarsa {
  static constexpr bool all_values = true;
  static constexpr bool greedy_mean = true;
  static double target(const Choice& c, double epsilon) noexcept {
    return epsilon > 0.0 ? (1.0 - epsilon) * c.mean_greedy + epsilon * c.mean_all : c.mean_greedy;
  }
};

/// True Online Sarsa(lambda): Sarsa's target with dutch traces.
struct TrueOnline : Sarsa {
  static constexpr bool dutch = true;
};

}  // namespace mdp::rl::rules
