#pragma once
// The tile-coded TD solvers: sarsa-lambda, q-lambda, expected-sarsa and true-online-sarsa, one
// TdLearner each, trained by the shared loop (training.hpp).
#include <cstdint>
#include <string>
#include <vector>

#include "mdp/plugin.hpp"
#include "mdp/problem.hpp"
#include "mdp/registry.hpp"
#include "mdp/rl/learning_config.hpp"
#include "mdp/rl/td_learner.hpp"

namespace mdp::rl {

/// The keys of an algorithm's `solver:` section: true-online-sarsa has only `traces: dutch`;
/// lambda defaults to 0 for expected-sarsa, else 0.9.
LearningKeys learning_keys(TdAlgorithm a);

class TdSolver final : public Solver {
 public:
  TdSolver(const Problem& p, const ConfigNode& n, TdAlgorithm algorithm);
  ParameterSet parameters() const override { return cfg_.parameters(); }
  std::vector<ScheduleEvent> schedule() const override { return cfg_.schedule(); }
  SolveResult solve(const Problem& p, const SolveOptions& o, const SolveHooks& hooks) override;
  std::unique_ptr<LearningLoop> learning_loop(const Problem& p) const override;
  const LearningConfig& config() const { return cfg_; }
  TdAlgorithm algorithm() const { return algo_; }
  std::string describe() const { return cfg_.describe(algorithm_name(algo_)); }

 private:
  TdAlgorithm algo_;
  LearningConfig cfg_;
  std::uint64_t fingerprint_;  // of the resolved configuration (and algorithm): checkpoints resume only it
};

/// Registers the four solvers and the policy loader for MDPTQ001 files.
void register_td_solvers(Registry& registry);

}  // namespace mdp::rl
