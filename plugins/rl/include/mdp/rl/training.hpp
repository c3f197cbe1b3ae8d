#pragma once
// The training loop shared by every tile-coded learning solver (sarsa-lambda, q-lambda,
// expected-sarsa, true-online-sarsa): epsilon schedule, learning curve and timings, checkpoints and
// resume, progress, stop condition, the policy file.
//
// The learning curve (episode,epsilon,train_return,FIGURE_mean,FIGURE_ci95...) and the timings (the
// training thread's CPU time and the wall time, summed over run segments, at each curve row) are
// data: SolveResult::log, and SolveHooks::on_evaluation after each row (mdp/training_log.hpp).
// Files in SolveOptions::out_dir: checkpoint.bin, policy.bin.
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mdp/plugin.hpp"
#include "mdp/problem.hpp"
#include "mdp/rl/learning_config.hpp"
#include "mdp/rl/td_learner.hpp"
#include "mdp/rl/tile_coder.hpp"

namespace mdp::rl {

struct TrainingSpec {
  std::string name;  ///< solver name: evaluation label and messages
  const LearningConfig* config = nullptr;
  std::uint64_t fingerprint = 0;  ///< configuration and algorithm; the loop mixes in the seed
  std::string description;        ///< written into policy.bin
};

/// Runs (or resumes) a training of `learner` with the generators derived from the problem's solver
/// seed and options.seed (streams 1: start states, 2: exploration, 3: dynamics).
SolveResult train_learner(const Problem& p, const SolveOptions& o, const SolveHooks& hooks, const TrainingSpec& spec,
                          TdLearner& learner);

/// CPU time of the calling thread (CLOCK_THREAD_CPUTIME_ID), seconds.
double thread_cpu_seconds() noexcept;

}  // namespace mdp::rl
