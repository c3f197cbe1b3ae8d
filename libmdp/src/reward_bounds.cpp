// Problem::reward_bounds: propagates the box of states reachable from one state, step by step,
// through the model's own enclosure, and bounds each step's reward over it.
#include <algorithm>
#include <cmath>
#include <limits>

#include "mdp/box_bounds.hpp"
#include "mdp/problem.hpp"

namespace mdp {
namespace {

const BoxTransition* box_transition(const Transition& t) {
  const auto* b = dynamic_cast<const BoxTransition*>(&t);
  return b && b->bounds_boxes() ? b : nullptr;
}

// The true trajectory and the box corners round differently; a margin far above that rounding
// keeps every reached state inside the box.
void widen(std::span<double> lo, std::span<double> hi) {
  for (std::size_t i = 0; i < lo.size(); ++i) {
    lo[i] -= 1e-9 * (1.0 + std::fabs(lo[i]));
    hi[i] += 1e-9 * (1.0 + std::fabs(hi[i]));
  }
}

}  // namespace

bool Problem::bounds_rewards() const {
  return box_transition(*transition_) != nullptr && dynamic_cast<const BoxReward*>(reward_.get()) != nullptr;
}

bool Problem::reward_bounds(std::span<const double> x, std::span<double> bounds, std::span<double> work) const {
  const auto* model = box_transition(*transition_);
  const auto* reward = dynamic_cast<const BoxReward*>(reward_.get());
  const std::size_t n = x.size();
  if (!model || !reward || work.size() < 4 * n) return false;
  std::span<double> lo = work.subspan(0, n), hi = work.subspan(n, n), next_lo = work.subspan(2 * n, n),
                    next_hi = work.subspan(3 * n, n);
  std::copy(x.begin(), x.end(), lo.begin());
  std::copy(x.begin(), x.end(), hi.begin());
  bool may_absorb = false, may_have_terminated = false, legal_left = true;
  for (double& bound : bounds) {
    double u = -std::numeric_limits<double>::infinity();
    if (legal_left) {
      model->successor_box(lo, hi, next_lo, next_hi);
      widen(next_lo, next_hi);
      // States leaving the legal region are absorbed: they pay the penalty from then on.
      for (auto i : oob_dims_) {
        if (next_lo[i] < state_[i].min) next_lo[i] = state_[i].min, may_absorb = true;
        if (next_hi[i] > state_[i].max) next_hi[i] = state_[i].max, may_absorb = true;
        if (next_lo[i] > next_hi[i]) legal_left = false;
      }
      if (legal_left) u = reward->max_over_box(next_lo, next_hi);
    }
    if (may_absorb) u = std::max(u, oob_penalty_);
    if (may_have_terminated) u = std::max(u, 0.0);  // a finished episode earns nothing more
    bound = u;
    if (legal_left && model->may_terminate_in(next_lo, next_hi)) may_have_terminated = true;
    std::swap_ranges(lo.begin(), lo.end(), next_lo.begin());
    std::swap_ranges(hi.begin(), hi.end(), next_hi.begin());
  }
  return true;
}

}  // namespace mdp
