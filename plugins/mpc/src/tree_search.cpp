#include "mdp/mpc/tree_search.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mdp::mpc {

TreeSearch::TreeSearch(const Problem& problem, int max_decisions, int max_steps, bool fused)
    : problem_(&problem), fast_(fused ? problem.planning_step() : nullptr), penalty_(problem.out_of_bounds_penalty()) {
  reserve(max_decisions, max_steps);
}

void TreeSearch::reserve(int max_decisions, int max_steps) {
  const auto n = static_cast<std::size_t>(std::max(1, max_decisions));
  // Every Episode comes from make_episode, so copy-assigning one to another never allocates.
  while (episodes_.size() < n + 1) episodes_.push_back(problem_->make_episode(problem_->solver_seed()));
  value_.resize(n + 1);
  discount_at_.resize(n + 1);
  reward_to_go_.resize(static_cast<std::size_t>(std::max(1, max_steps)) + 1);
  start_.resize(n + 1);
  sequence_.resize(n);
  best_.resize(n);
}

double TreeSearch::search(const Episode& root, const PlanSpec& spec, std::span<const std::size_t> hint) {
  decisions_ = spec.blocks.size();
  blocks_ = spec.blocks;
  hint_ = hint;
  tail_ = spec.tail;
  gamma_ = spec.gamma;
  have_best_ = false;
  blocks_stepped_ = 0;
  steps_taken_ = 0;
  if (decisions_ == 0 || decisions_ > sequence_.size()) return 0.0;

  // Discount at each decision, multiplied step by step exactly as step_block() does.
  discount_at_[0] = 1.0;
  start_[0] = 0;
  for (std::size_t d = 0; d < decisions_; ++d) {
    double g = discount_at_[d];
    for (int j = 0; j < blocks_[d]; ++j) g *= gamma_;
    discount_at_[d + 1] = g;
    start_[d + 1] = start_[d] + blocks_[d];
  }
  total_ = start_[decisions_] + tail_;
  prepare_bounds(spec);
  episodes_[0] = root;
  value_[0] = 0.0;
  descend(0);
  return best_value_;
}

// reward_to_go_[k]: the discounted sum of the per-step bounds from step k on (0 past the end).
void TreeSearch::prepare_bounds(const PlanSpec& spec) {
  const auto total = static_cast<std::size_t>(total_);
  bounded_ = (spec.step_reward_bound.has_value() || !spec.step_bounds.empty()) && total < reward_to_go_.size() &&
             (spec.step_bounds.empty() || spec.step_bounds.size() >= total);
  if (!bounded_) return;
  // A terminated episode earns 0 per remaining step, so a declared bound counts as at least 0.
  const double declared =
      spec.step_reward_bound ? std::max(*spec.step_reward_bound, 0.0) : std::numeric_limits<double>::infinity();
  double g = 1.0;
  for (std::size_t k = 0; k < total; ++k) {
    const double u = spec.step_bounds.empty() ? declared : std::min(declared, spec.step_bounds[k]);
    reward_to_go_[k] = g * u;  // the discount of step k, multiplied as step_block() does
    g *= gamma_;
  }
  reward_to_go_[total] = 0.0;
  for (std::size_t k = total; k-- > 0;) reward_to_go_[k] += reward_to_go_[k + 1];
}

void TreeSearch::descend(int depth) {
  const auto d = static_cast<std::size_t>(depth);
  if (d == decisions_ || episodes_[d].terminated) {
    std::fill(sequence_.begin() + depth, sequence_.begin() + static_cast<std::ptrdiff_t>(decisions_), 0);
    leaf(depth);
    return;
  }
  // An absorbed state pays the penalty whatever is done: only the lowest index (the tie rule).
  const std::size_t count = episodes_[d].absorbed ? 1 : problem_->actions().size();
  const bool hinted = d < hint_.size() && hint_[d] < count;
  const std::size_t first = hinted ? hint_[d] : 0;
  for (std::size_t i = 0; i < count; ++i) {
    // The hint first, then every other action in index order.
    const std::size_t a = i == 0 ? first : (hinted && i <= first ? i - 1 : i);
    sequence_[d] = a;
    if (!step_block(depth, a)) continue;
    if (d + 1 < decisions_ && prunable(depth + 1)) continue;
    descend(depth + 1);
  }
}

void TreeSearch::leaf(int depth) {
  const auto d = static_cast<std::size_t>(depth);
  double v = value_[d];
  if (d == decisions_ && tail_ > 0 && !episodes_[d].terminated) {
    if (prunable(depth)) return;
    double g = discount_at_[d];
    if (!hold(episodes_[d], sequence_[decisions_ - 1], tail_, start_[d], v, g)) return;
  }
  if (!better(v)) return;
  std::copy(sequence_.begin(), sequence_.begin() + static_cast<std::ptrdiff_t>(decisions_), best_.begin());
  best_value_ = v;
  have_best_ = true;
}

bool TreeSearch::step_block(int depth, std::size_t a) {
  const auto d = static_cast<std::size_t>(depth);
  Episode& next = episodes_[d + 1];
  next = episodes_[d];
  ++blocks_stepped_;
  double v = value_[d], g = discount_at_[d];
  if (!hold(next, a, blocks_[d], start_[d], v, g)) return false;
  value_[d + 1] = v;
  return true;
}

bool TreeSearch::hold(Episode& e, std::size_t a, int n, int done, double& v, double& g) {
  int j = 0;
  if (fast_ && !e.absorbed) {
    HoldRun run{v, g};
    const bool cuts = bounded_ && have_best_;
    const std::span<const double> to_go =
        cuts ? std::span<const double>(reward_to_go_.data() + done, static_cast<std::size_t>(n) + 1)
             : std::span<const double>();
    fast_->hold(e.x, a, n, gamma_, to_go, cuts ? best_value_ - slack() : 0.0, run);
    steps_taken_ += run.steps;
    v = run.value;
    g = run.discount;
    if (run.cut) return false;
    e.absorbed = run.absorbed;
    j = run.steps;
  }
  // Problem::step, or the penalty steps after an absorption.
  for (; j < n && !e.terminated; ++j) {
    v += g * advance(e, a);
    g *= gamma_;
    if (hopeless(v, done + j + 1)) return false;
  }
  return true;
}

double TreeSearch::advance(Episode& e, std::size_t a) {
  ++steps_taken_;
  if (e.absorbed && fast_) return penalty_;  // as Problem::step: the state stays, the penalty is paid
  return problem_->step(e, a).reward;
}

double TreeSearch::slack() const { return 1e-9 * (1.0 + std::abs(best_value_)); }

bool TreeSearch::hopeless(double value, int done) const {
  if (!bounded_ || !have_best_) return false;
  return value + reward_to_go_[static_cast<std::size_t>(done)] < best_value_ - slack();
}

bool TreeSearch::prunable(int depth) const {
  if (!bounded_ || !have_best_) return false;
  // Strictly worse only (with a rounding margin), so a tied sequence with lower indices survives.
  const auto d = static_cast<std::size_t>(depth);
  return value_[d] + reward_to_go_[static_cast<std::size_t>(start_[d])] < best_value_ - slack();
}

bool TreeSearch::better(double value) const {
  if (!have_best_ || value > best_value_) return true;
  if (value < best_value_) return false;
  return std::lexicographical_compare(sequence_.begin(), sequence_.begin() + static_cast<std::ptrdiff_t>(decisions_),
                                      best_.begin(), best_.begin() + static_cast<std::ptrdiff_t>(decisions_));
}

}  // namespace mdp::mpc
