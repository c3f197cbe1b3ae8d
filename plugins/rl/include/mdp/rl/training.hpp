#pragma once
// The training loop shared by every tile-coded learning solver (sarsa-lambda, q-lambda,
// expected-sarsa, true-online-sarsa): epsilon schedule, learning curve and timing files,
// checkpoints and resume, progress, stop flag, the policy file. A learner is anything with
// run_episode / weights / set_weights / stats / set_stats / coder (the EpisodicLearner concept).
//
// Files in SolveOptions::out_dir: learning_curve.csv (deterministic), timing.csv
// (episode,env_steps,cpu_seconds,wall_seconds: the training thread's CPU time and the wall time,
// summed over run segments, at each curve row), checkpoint.bin, policy.bin.
#include <concepts>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mdp/plugin.hpp"
#include "mdp/plugins/rl/sarsa.hpp"
#include "mdp/plugins/rl/tile_coder.hpp"
#include "mdp/problem.hpp"

namespace mdp::rl {

template <class L>
concept EpisodicLearner = requires(L& l, const L& c, Episode& ep, std::span<const double> x, double eps, Rng& rng,
                                   const LearnerStats& st) {
  { l.run_episode(ep, x, eps, rng) } -> std::convertible_to<double>;
  { c.weights() } -> std::convertible_to<const std::vector<double>&>;
  l.set_weights(x);
  { c.stats() } -> std::convertible_to<const LearnerStats&>;
  l.set_stats(st);
  { c.coder() } -> std::convertible_to<const TileCoder&>;
};

/// The loop's view of a learner (one virtual call per episode).
class LearnerRef {
 public:
  virtual ~LearnerRef() = default;
  virtual double run_episode(Episode& ep, std::span<const double> x0, double epsilon, Rng& explore) = 0;
  virtual const std::vector<double>& weights() const = 0;
  virtual void set_weights(std::span<const double> w) = 0;
  virtual const LearnerStats& stats() const = 0;
  virtual void set_stats(const LearnerStats& s) = 0;
  virtual const TileCoder& coder() const = 0;
};

template <EpisodicLearner L>
class LearnerAdapter final : public LearnerRef {
 public:
  explicit LearnerAdapter(L& l) : l_(l) {}
  double run_episode(Episode& ep, std::span<const double> x0, double e, Rng& r) override {
    return l_.run_episode(ep, x0, e, r);
  }
  const std::vector<double>& weights() const override { return l_.weights(); }
  void set_weights(std::span<const double> w) override { l_.set_weights(w); }
  const LearnerStats& stats() const override { return l_.stats(); }
  void set_stats(const LearnerStats& s) override { l_.set_stats(s); }
  const TileCoder& coder() const override { return l_.coder(); }

 private:
  L& l_;
};

struct TrainingSpec {
  std::string name;  ///< solver name: evaluation label and messages
  const SarsaConfig* config = nullptr;
  std::uint64_t fingerprint = 0;  ///< configuration and algorithm; the loop mixes in the seed
  std::string description;        ///< written into policy.bin
};

/// Runs (or resumes) a training with the generators derived from the problem's solver seed and
/// options.seed (streams 1: start states, 2: exploration, 3: dynamics).
SolveResult train_loop(const Problem& p, const SolveOptions& o, const SolveHooks& hooks, const TrainingSpec& spec,
                       LearnerRef& learner);

template <EpisodicLearner L>
SolveResult train_learner(const Problem& p, const SolveOptions& o, const SolveHooks& hooks, const TrainingSpec& spec,
                          L& learner) {
  LearnerAdapter<L> a(learner);
  return train_loop(p, o, hooks, spec, a);
}

/// What differs between the solvers' `solver:` sections.
struct LearningKeys {
  bool traces = true;  ///< `traces: replacing | accumulating`; false: only `traces: dutch`
  double lambda_default = 0.9;
};
/// Reads the common keys (tiles, alpha, alpha_per_tiling, gamma, lambda, [traces], epsilon schedule,
/// episodes, eval_every, divergence_bound, initial_weight), strictly.
SarsaConfig read_learning_config(const Problem& p, const ConfigNode& n, const LearningKeys& keys);
std::string describe_learning_config(const SarsaConfig& c, std::string_view name);
ParameterSet learning_parameters(const SarsaConfig& c);

/// CPU time of the calling thread (CLOCK_THREAD_CPUTIME_ID), seconds.
double thread_cpu_seconds() noexcept;

}  // namespace mdp::rl
