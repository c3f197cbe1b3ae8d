// The q-lambda, expected-sarsa and true-online-sarsa solvers: configuration and registration.
#include <memory>

#include <fmt/format.h>

#include "mdp/io.hpp"
#include "mdp/plugins/rl/td_learner.hpp"
#include "mdp/plugins/rl/training.hpp"
#include "mdp/registry.hpp"

namespace mdp::rl {

namespace {
LearningKeys keys_of(TdAlgorithm a) {
  LearningKeys k;
  k.traces = a != TdAlgorithm::true_online_sarsa;
  k.lambda_default = a == TdAlgorithm::expected_sarsa ? 0.0 : 0.9;
  return k;
}
}  // namespace

TdSolver::TdSolver(const Problem& p, const ConfigNode& n, TdAlgorithm algorithm)
    : algo_(algorithm), cfg_(read_learning_config(p, n, keys_of(algorithm))) {
  TileCoder check(cfg_.tiles, p.state_space(), p.actions());  // fail at load time, not at train time
  // The algorithm's name is hashed in, so a checkpoint of one solver never resumes another.
  fingerprint_ = fnv1a(algorithm_name(algo_), fnv1a(resolved_yaml(p.config())));
}

ParameterSet TdSolver::parameters() const { return learning_parameters(cfg_); }

std::string TdSolver::describe() const { return describe_learning_config(cfg_, algorithm_name(algo_)); }

SolveResult TdSolver::solve(const Problem& p, const SolveOptions& o, const SolveHooks& hooks) {
  TdLearner learner(p, TileCoder(cfg_.tiles, p.state_space(), p.actions()), cfg_.settings, algo_);
  const TrainingSpec spec{std::string(algorithm_name(algo_)), &cfg_, fingerprint_, describe()};
  return train_learner(p, o, hooks, spec, learner);
}

void register_td_solvers(Registry& r) {
  struct Entry {
    TdAlgorithm algorithm;
    const char* help;
  };
  const Entry entries[] = {
      {TdAlgorithm::q_lambda, "Watkins's Q(lambda) with tile coding: max target, traces cut after exploratory actions"},
      {TdAlgorithm::expected_sarsa,
       "Expected Sarsa (lambda = 0: one-step) with tile coding: the epsilon-greedy policy's expected value as target"},
      {TdAlgorithm::true_online_sarsa, "True Online Sarsa(lambda) with tile coding and dutch traces"},
  };
  for (const auto& e : entries) {
    const TdAlgorithm a = e.algorithm;
    r.add_solver(std::string(algorithm_name(a)), e.help,
                 [a](const Problem& p, const ConfigNode& n) { return std::make_unique<TdSolver>(p, n, a); });
  }
}

}  // namespace mdp::rl
