// The tile-coded TD solvers: configuration, fingerprint and registration.
#include "mdp/rl/td_solver.hpp"

#include <memory>

#include "mdp/io.hpp"
#include "mdp/rl/q_function.hpp"
#include "mdp/rl/training.hpp"

namespace mdp::rl {

LearningKeys learning_keys(TdAlgorithm a) {
  LearningKeys k;
  k.traces = a != TdAlgorithm::true_online_sarsa;
  k.lambda_default = a == TdAlgorithm::expected_sarsa ? 0.0 : 0.9;
  return k;
}

TdSolver::TdSolver(const Problem& p, const ConfigNode& n, TdAlgorithm algorithm)
    : algo_(algorithm), cfg_(LearningConfig::read(p, n, learning_keys(algorithm))) {
  const TileCoder check = cfg_.coder(p);  // fail at load time, not at train time
  // sarsa-lambda's fingerprint is unchanged from before the other solvers existed, so its older
  // checkpoints resume; the others hash their name in, so a checkpoint never resumes another solver.
  const std::uint64_t config = fnv1a(resolved_yaml(p.config()));
  fingerprint_ = algo_ == TdAlgorithm::sarsa ? config : fnv1a(algorithm_name(algo_), config);
}

namespace {

/// The learner at the solver's settings, exploring at its initial rate (mdp bench's learning step).
class TdLearningLoop final : public LearningLoop {
 public:
  TdLearningLoop(const Problem& p, const LearningConfig& cfg, TdAlgorithm a)
      : learner_(p, cfg.coder(p), cfg.settings, a, cfg.features), epsilon_(cfg.epsilon_at(0)) {}
  double run_episode(Episode& ep, std::span<const double> x0, Rng& explore) override {
    return learner_.run_episode(ep, x0, epsilon_, explore);
  }
  long steps() const override { return learner_.stats().steps; }

 private:
  TdLearner learner_;
  double epsilon_;
};

}  // namespace

std::unique_ptr<LearningLoop> TdSolver::learning_loop(const Problem& p) const {
  return std::make_unique<TdLearningLoop>(p, cfg_, algo_);
}

SolveResult TdSolver::solve(const Problem& p, const SolveOptions& o, const SolveHooks& hooks) {
  TdLearner learner(p, cfg_.coder(p), cfg_.settings, algo_, cfg_.features);
  const TrainingSpec spec{std::string(algorithm_name(algo_)), &cfg_, fingerprint_, describe()};
  return train_learner(p, o, hooks, spec, learner);
}

void register_td_solvers(Registry& r) {
  struct Entry {
    TdAlgorithm algorithm;
    const char* help;
  };
  const Entry entries[] = {
      {TdAlgorithm::sarsa,
       "Sarsa(lambda) with tile coding over state and action, exact lazy replacing/accumulating traces"},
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
  r.add_policy_loader(std::string(policy_magic, 8),
                      "tile-coded Q-function (sarsa-lambda and the other tile-coded learners), greedy policy",
                      [](const Problem& p, const std::filesystem::path& f) {
                        return std::make_unique<GreedyPolicy>(load_policy_file(p, f));
                      });
}

}  // namespace mdp::rl
