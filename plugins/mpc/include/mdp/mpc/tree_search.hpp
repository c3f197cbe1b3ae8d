#pragma once
// The exact optimiser: depth-first search over the move-blocked tree of held actions, stepping the
// problem itself (Problem::step, so absorption and penalties are the evaluator's). The state after
// each block is stepped once per prefix (one Episode per depth); with an upper bound on one step's
// reward, subtrees that cannot beat the best sequence found are pruned (branch-and-bound).
#include <cstddef>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "mdp/problem.hpp"

namespace mdp::mpc {

/// One planning problem: from a state, `blocks` held actions, then a tail holding the last one.
struct PlanSpec {
  std::span<const int> blocks;  ///< steps per decision (each >= 1)
  int tail = 0;                 ///< steps the leaf's last action is held after the blocks
  double gamma = 1.0;           ///< per-step discount (1: the undiscounted sum)
  std::optional<double> step_reward_bound;
  /// Optional: an upper bound on each planned step's reward (blocks then tail; at least that many
  /// entries), e.g. Problem::reward_bounds. With step_reward_bound, the smaller of the two counts.
  std::span<const double> step_bounds;
};

class TreeSearch {
 public:
  /// Buffers for up to `max_decisions` decisions and `max_steps` planned steps (tail included);
  /// the Problem must outlive the search. `fused`: step through the problem's fused planning step
  /// where it has one (Problem::planning_step), else through Problem::step.
  TreeSearch(const Problem& problem, int max_decisions, int max_steps, bool fused = true);
  /// Resizes the buffers (not on the hot path: call from set_parameters).
  void reserve(int max_decisions, int max_steps);

  /// Optimises from `root` (an episode already at the start state). Returns the best sequence's
  /// value; best() holds the sequence (ties: lexicographically lowest action indices). `hint`, a
  /// previous plan, is tried first (it only orders the search; the result does not depend on it).
  /// Allocates nothing.
  double search(const Episode& root, const PlanSpec& spec, std::span<const std::size_t> hint);

  std::span<const std::size_t> best() const { return {best_.data(), decisions_}; }
  /// Blocks stepped in the last search (each costs its length in model steps), for benchmarks.
  long blocks_stepped() const { return blocks_stepped_; }
  /// Model steps taken in the last search (blocks and tails, cut-offs included), for benchmarks.
  long steps_taken() const { return steps_taken_; }

 private:
  void descend(int depth);
  void leaf(int depth);
  /// Steps episode `depth + 1` from `depth` holding `a` for the block; returns false when the
  /// subtree was cut off part-way (it cannot beat the best), else sets value_[depth + 1].
  bool step_block(int depth, std::size_t a);
  bool prunable(int depth) const;
  /// Whether `value`, collected over the first `done` steps, can no longer beat the best: the
  /// remaining steps earn at most reward_to_go_[done].
  bool hopeless(double value, int done) const;
  /// The rounding margin of a cut: 1e-9 × (1 + |best|).
  double slack() const;
  void prepare_bounds(const PlanSpec& spec);
  /// Holds `a` on node `e` for n steps after `done` planned ones, adding the discounted rewards to
  /// v (g: the next step's discount); false when cut (it cannot beat the best). Through the
  /// problem's fused planning step where it has one (the same numbers as Problem::step).
  bool hold(Episode& e, std::size_t a, int n, int done, double& v, double& g);
  /// One model step of node `e` through Problem::step (or the penalty of an absorbed node).
  double advance(Episode& e, std::size_t a);
  bool better(double value) const;

  const Problem* problem_;
  std::shared_ptr<const PlanningStep> fast_;  ///< immutable, so clones share it
  double penalty_ = 0.0;                      ///< an absorbed step's reward
  std::vector<Episode> episodes_;             ///< [d]: the state at the start of decision d
  std::vector<double> value_;                 ///< [d]: discounted reward collected before decision d
  std::vector<double> discount_at_;           ///< [d]: gamma^(steps before decision d)
  std::vector<double> reward_to_go_;          ///< [k]: bound on the discounted reward of steps k, k+1, ...
  std::vector<int> start_;                    ///< [d]: steps before decision d
  std::vector<std::size_t> sequence_, best_;
  std::span<const int> blocks_;
  std::span<const std::size_t> hint_;
  std::size_t decisions_ = 0;
  int tail_ = 0;
  double gamma_ = 1.0;
  bool bounded_ = false;
  int total_ = 0;  ///< steps planned, the tail included
  double best_value_ = 0.0;
  bool have_best_ = false;
  long blocks_stepped_ = 0;
  long steps_taken_ = 0;
};

}  // namespace mdp::mpc
