#pragma once
// Optional interfaces through which a model and a reward bound themselves over boxes of states, so
// a planner can bound the reward still to come whatever it does (Problem::reward_bounds). A plugin
// implements them alongside Transition or Reward; the problem finds them by dynamic_cast.
#include <span>

namespace mdp {

/// For a Transition: encloses one step's successors of a box of states.
class BoxTransition {
 public:
  virtual ~BoxTransition() = default;
  /// Whether successor_box() holds for this model as configured (e.g. not for an integrator it
  /// cannot bound). When false, nothing is bounded.
  virtual bool bounds_boxes() const = 0;
  /// Writes [next_lo, next_hi], a box containing step(x, a) for every x in [lo, hi] and every
  /// action a of the problem's action set. Allocation-free.
  virtual void successor_box(std::span<const double> lo, std::span<const double> hi, std::span<double> next_lo,
                             std::span<double> next_hi) const = 0;
  /// Whether a state in [lo, hi] may be terminal. Conservative by default: a model without
  /// terminal states says false.
  virtual bool may_terminate_in(std::span<const double> /*lo*/, std::span<const double> /*hi*/) const { return true; }
};

/// For a Reward: an upper bound on one step's reward over a box of end-of-step states.
class BoxReward {
 public:
  virtual ~BoxReward() = default;
  /// At least evaluate(x, a, x_next, ...) for every start state x, every action a and every
  /// x_next in [lo, hi] (whatever the transition's info). Allocation-free.
  virtual double max_over_box(std::span<const double> lo, std::span<const double> hi) const = 0;
};

}  // namespace mdp
