#pragma once
// The `mpc` controller: receding-horizon optimisation on the problem's own model and reward. Each
// step it plans ceil(H / B) held actions over the next H steps (clipped to the episode's end),
// applies the first and re-plans at the next step. On a problem with exogenous signals the plans
// meet the scenario's future signals (`forecast: perfect`) or today's held (`forecast: hold`). docs/mpc.md.
#include <cstddef>
#include <memory>
#include <vector>

#include "mdp/mpc/options.hpp"
#include "mdp/mpc/relaxation.hpp"
#include "mdp/mpc/tree_search.hpp"
#include "mdp/plugin.hpp"
#include "mdp/problem.hpp"

namespace mdp::mpc {

class MpcController final : public Controller {
 public:
  /// The Problem must outlive the controller (and its clones).
  MpcController(const Problem& problem, const MpcOptions& options);

  std::size_t act(const Observation& obs) override;
  void reset() override;
  std::unique_ptr<Controller> clone() const override { return std::make_unique<MpcController>(*this); }
  /// `horizon` (1..200) and `block` (1..50), whole numbers; a block longer than the horizon is
  /// shortened to it.
  ParameterSet parameters() const override { return params_; }
  void set_parameters(std::span<const double> values) override;

  const MpcOptions& options() const { return options_; }
  /// The sequence the last act() chose (one action index per decision), and its planned value.
  std::span<const std::size_t> last_plan() const { return {plan_.data(), plan_size_}; }
  double last_value() const { return last_value_; }
  /// Blocks stepped by the last act() (exact method), for benchmarks.
  long last_blocks_stepped() const { return search_.blocks_stepped(); }
  /// Model steps taken by the last act() (exact method), for benchmarks.
  long last_steps_taken() const { return search_.steps_taken(); }

 private:
  void apply_parameters();
  /// Fills blocks_ for `steps` steps of look-ahead; returns the number of decisions.
  std::size_t split(int steps);
  void start_root(const Observation& obs);

  const Problem* problem_;
  MpcOptions options_;
  ParameterSet params_;
  TreeSearch search_;
  Relaxation relaxation_;
  Episode root_;
  std::vector<double> start_;  ///< the root's start: the observed state, then the scenario's draws (perfect forecast)
  std::vector<int> blocks_;
  std::vector<std::size_t> plan_, hint_;
  std::vector<double> step_bounds_, bound_work_;  ///< reachable_bound: per planned step; scratch
  std::size_t plan_size_ = 0;
  std::size_t last_ = 0;
  double last_value_ = 0.0;
};

/// The controller factory registered as `mpc`.
std::unique_ptr<Controller> make_mpc(const Problem& problem, const ConfigNode& node);

}  // namespace mdp::mpc
