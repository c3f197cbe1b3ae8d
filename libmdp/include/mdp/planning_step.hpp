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
/// A held action's rollout (PlanningStep::hold): in, the reward so far and the next step's
/// discount; out, both after the steps taken, and why it stopped.
struct HoldRun {
  double value = 0.0;
  double discount = 1.0;
  int steps = 0;          ///< steps taken
  bool absorbed = false;  ///< the last step left the legal region
  bool cut = false;       ///< stopped by the floor
};

/// The loop of PlanningStep::hold around any step function, so every implementation holds alike.
template <class Step>
void hold_steps(Step&& step, std::span<double> x, std::size_t a, int n, double gamma, std::span<const double> to_go,
                double floor, HoldRun& run) {
  for (int k = 1; k <= n; ++k) {
    bool absorbed = false;
    const double r = step(x, a, absorbed);
    run.value += run.discount * r;
    run.discount *= gamma;
    ++run.steps;
    run.absorbed = absorbed;
    if (!to_go.empty() && run.value + to_go[static_cast<std::size_t>(k)] < floor) {
      run.cut = true;
      return;
    }
    if (absorbed) return;
  }
}

class PlanningStep {
 public:
  virtual ~PlanningStep() = default;
  /// Steps the legal, unabsorbed state x in place under action index a and returns the reward.
  /// A step that leaves the legal region sets `absorbed` and returns the out-of-bounds penalty
  /// (x is then the state that left, as in Problem::step). Throws NumericError on a non-finite
  /// state or reward. Allocation-free.
  virtual double step(std::span<double> x, std::size_t a, bool& absorbed) const = 0;
  /// Holds action a on x for up to n steps (a planner's block or tail): each step adds
  /// run.discount × its reward to run.value, then run.discount *= gamma. After step k it stops when
  /// run.value + to_go[k] < floor (to_go empty: never; else at least n + 1 entries), and after an
  /// absorbing step. The same numbers as n calls of step(); an implementation overrides it to
  /// keep the loop free of per-step virtual calls. Allocation-free.
  virtual void hold(std::span<double> x, std::size_t a, int n, double gamma, std::span<const double> to_go,
                    double floor, HoldRun& run) const {
    hold_steps([this](std::span<double> s, std::size_t b, bool& abs) { return step(s, b, abs); }, x, a, n, gamma, to_go,
               floor, run);
  }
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
