// The `sarsa-lambda` solver: its configuration and registration; the training loop (epsilon
// schedule, learning curve, checkpoints and resume, policy file) is the shared one of training.hpp.
#include <cmath>
#include <memory>

#include <fmt/format.h>

#include "mdp/io.hpp"
#include "mdp/plugins/rl/sarsa.hpp"
#include "mdp/plugins/rl/training.hpp"
#include "mdp/registry.hpp"

namespace mdp::rl {

SarsaConfig SarsaConfig::read(const Problem& p, const ConfigNode& n) { return read_learning_config(p, n, {true, 0.9}); }

long SarsaConfig::epsilon_switch() const {
  if (epsilon_until_episode >= 0) return epsilon_until_episode;
  return std::lround(epsilon_until * static_cast<double>(episodes));
}

std::string SarsaConfig::describe() const { return describe_learning_config(*this, "sarsa-lambda"); }

SarsaLambdaSolver::SarsaLambdaSolver(const Problem& p, const ConfigNode& n)
    : cfg_(SarsaConfig::read(p, n)), fingerprint_(fnv1a(resolved_yaml(p.config()))) {
  TileCoder check(cfg_.tiles, p.state_space(), p.actions());  // fail at load time, not at train time
}

ParameterSet SarsaLambdaSolver::parameters() const { return learning_parameters(cfg_); }

SolveResult SarsaLambdaSolver::solve(const Problem& p, const SolveOptions& o, const SolveHooks& hooks) {
  SarsaLearner learner(p, TileCoder(cfg_.tiles, p.state_space(), p.actions()), cfg_.settings);
  // The fingerprint is unchanged from before the other solvers existed, so older checkpoints resume.
  const TrainingSpec spec{"sarsa-lambda", &cfg_, fingerprint_, cfg_.describe()};
  return train_learner(p, o, hooks, spec, learner);
}

void register_sarsa(Registry& r) {
  r.add_solver("sarsa-lambda",
               "Sarsa(lambda) with tile coding over state and action, exact lazy replacing/accumulating traces",
               [](const Problem& p, const ConfigNode& n) { return std::make_unique<SarsaLambdaSolver>(p, n); });
  r.add_policy_loader(std::string(policy_magic, 8),
                      "tile-coded Q-function (sarsa-lambda and the other tile-coded learners), greedy policy",
                      [](const Problem& p, const std::filesystem::path& f) {
                        return std::make_unique<GreedyPolicy>(load_policy_file(p, f));
                      });
}

}  // namespace mdp::rl
