// Problem::planning_step: asks the transition for its fused step with this problem's reward.
#include "mdp/planning_step.hpp"

#include "mdp/problem.hpp"

namespace mdp {

std::unique_ptr<PlanningStep> Problem::planning_step() const {
  const auto* source = dynamic_cast<const PlanningStepSource*>(transition_.get());
  if (!source) return nullptr;
  const OutOfBoundsRule rule{oob_dims_, state_.dims(), oob_penalty_};
  return source->planning_step(*reward_, actions_, rule);
}

}  // namespace mdp
