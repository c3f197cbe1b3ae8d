#pragma once
// A problem's step fused for planners: the transition, the reward and the out-of-bounds rule on a
// raw state, without the info, terms and checks' bookkeeping of Problem::step, which dominate a
// small model's cost. Offered by a transition (PlanningStepSource) that recognises the problem's
// reward; Problem::planning_step() builds it.
#include <cstddef>
#include <memory>
#include <span>

#include "mdp/space.hpp"

namespace mdp {

class Reward;

/// Steps a state exactly as Problem::step does: the same next state and reward, bit for bit, for a
/// deterministic model without terminal states (the source guarantees both; tests check the bits).
class PlanningStep {
 public:
  virtual ~PlanningStep() = default;
  /// Steps the legal, unabsorbed state x in place under action index a and returns the reward.
  /// A step that leaves the legal region sets `absorbed` and returns the out-of-bounds penalty
  /// (x is then the state that left, as in Problem::step). Throws NumericError on a non-finite
  /// state or reward. Allocation-free.
  virtual double step(std::span<double> x, std::size_t a, bool& absorbed) const = 0;
};

/// The problem's out-of-bounds rule, as Problem::step applies it.
struct OutOfBoundsRule {
  std::span<const std::size_t> dims;  ///< state variables whose leaving the box absorbs
  std::span<const Dimension> state;   ///< the state space's dimensions (bounds)
  double penalty = 0.0;               ///< the reward of every absorbed step
};

/// Optional, for a Transition: builds a PlanningStep with the problem's reward when it knows how
/// to fuse with it; nullptr otherwise. The transition, reward and action set must outlive it.
class PlanningStepSource {
 public:
  virtual ~PlanningStepSource() = default;
  virtual std::unique_ptr<PlanningStep> planning_step(const Reward& reward, const ActionSet& actions,
                                                      const OutOfBoundsRule& rule) const = 0;
};

}  // namespace mdp
