#pragma once
// The tile-coded TD learner behind sarsa-lambda, q-lambda, expected-sarsa and true-online-sarsa:
// binary features, epsilon-greedy selection, the exact lazy traces of trace_store.hpp. The
// algorithms differ only in their target and trace discount (td_rules.hpp). Each step of an episode
// (S, A) -> R, S', A' with x = F(S, A):
//
//   sarsa-lambda       z_x = 1 (or += 1);  delta = R + gamma Q(S', A') - Q(S, A);  w += alpha delta z;
//                      z *= gamma lambda  (S&B 2nd ed. §12.7)
//   q-lambda           as sarsa with the target gamma Q(S', A*), A* = A' when A' is greedy (ties with the
//                      maximum) else an argmax; z = 0 instead of the decay when A' was exploratory (Watkins)
//   expected-sarsa     as sarsa with the target gamma sum_a pi(a|S') Q(S', a), pi the epsilon-greedy policy
//                      that selects: epsilon/|A| + (1 - epsilon)/|G| on each of the |G| tied-greedy actions
//   true-online-sarsa  dutch traces (S&B 2nd ed. §12.8, van Seijen et al. 2016):
//                      z = gamma lambda z + (1 - alpha gamma lambda z.x) x;
//                      w += alpha (delta + Q - Q_old) z - alpha (Q - Q_old) x;  Q_old = Q(S', A')
//
// Selection: with epsilon > 0 one uniform draw decides exploration, then a uniform action; otherwise
// the greedy set G (values within tie_tolerance * (1 + |best|) of the best) and, when |G| > 1, a
// uniform member of G. Terminal states do not bootstrap; the horizon bootstraps (time is not in the
// state); entering an absorbing state ends the episode with the rest of the horizon's penalties as
// the final reward (discounted in the update, undiscounted in the return), exactly what the
// evaluator charges. Deterministic; no allocation per step.
//
// Derived features (features.hpp): when the coder tiles some, each state is coded from the augmented
// vector (state, features) computed once per step into a preallocated buffer (the sensors read by
// Problem::observe first when a feature needs them). Per-group step sizes: trace_store.hpp.
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "mdp/problem.hpp"
#include "mdp/rl/features.hpp"
#include "mdp/rl/learning_config.hpp"
#include "mdp/rl/tile_coder.hpp"
#include "mdp/rl/tile_memory.hpp"
#include "mdp/rl/trace_store.hpp"

namespace mdp::rl {

enum class TdAlgorithm : std::uint8_t { sarsa, q_lambda, expected_sarsa, true_online_sarsa };

/// The solver name of an algorithm ("sarsa-lambda", "q-lambda", "expected-sarsa", "true-online-sarsa").
std::string_view algorithm_name(TdAlgorithm a) noexcept;

/// Step counts (steps, greedy, rebases are checkpointed), for the benchmark and the training loop.
struct LearnerStats {
  long steps = 0;   ///< environment steps
  long greedy = 0;  ///< steps that evaluated every action
  long rebases = 0;
  long regathers = 0;  ///< dense rows gathered again (not checkpointed)
};

class TdLearner {
 public:
  /// settings.accumulating is ignored by true-online-sarsa (dutch traces). `features`: the derived
  /// features the coder tiles (their names must be coder.feature_names()).
  TdLearner(const Problem& problem, TileCoder coder, const TdSettings& settings, TdAlgorithm algorithm,
            std::vector<FeatureSpec> features = {});

  /// One training episode from x0 with exploration rate epsilon; returns the undiscounted return.
  double run_episode(Episode& ep, std::span<const double> x0, double epsilon, Rng& explore);

  const TileCoder& coder() const { return store_.coder(); }
  const std::vector<double>& weights() const { return store_.weights(); }  ///< between episodes
  /// The index table of the coder's `memory:` groups (empty without them): which state cells have rows.
  const TileMemory& memory() const { return memory_; }
  void set_memory(TileMemory m);  ///< (checkpoint restore) must fit the coder
  void set_weights(std::span<const double> w) { store_.set_weights(w); }
  const TdSettings& settings() const { return s_; }
  /// The step size per weight from the next episode on (schedules set it before each episode).
  void set_alpha(double alpha);
  /// The plant the next episodes run on (domain randomisation): a perturbed load of the problem
  /// (same spaces, sensors and horizon; plant_variation.hpp). It must outlive those episodes.
  void set_plant(const Problem& plant) { p_ = &plant; }
  const std::vector<FeatureSpec>& features() const { return features_.specs(); }
  TdAlgorithm algorithm() const { return algo_; }
  const LearnerStats& stats() const { return stats_; }
  void set_stats(const LearnerStats& s) { stats_ = s; }
  /// Q(x, a) for all a with the current weights (between episodes), for tests.
  void values(std::span<const double> x, std::span<double> q) const;  ///< x: coder().inputs() values

  /// What selection saw of S' and chose there (td_rules.hpp turns it into the target).
  struct Choice {
    std::size_t action = 0;
    double q = 0.0;            ///< Q(S', A')
    bool greedy = true;        ///< A' is in the greedy set (computed when the rule needs all values)
    double best = 0.0;         ///< max_a Q(S', a) (likewise)
    double mean_greedy = 0.0;  ///< mean of Q over the greedy set (rules that need it)
    double mean_all = 0.0;     ///< mean of Q over all actions (likewise)
  };

 private:
  // A true-online correction waiting for the next visit (dense coders).
  struct Deferred {
    TraceStore::Shift shift{};
    bool active = false;
  };
  template <class Rule>
  double episode(Episode& ep, std::span<const double> x0, double epsilon, Rng& explore);
  template <class Rule>
  double visit(std::size_t a, Deferred& deferred) noexcept;  // Q(S, A), then its trace
  void apply(Deferred& deferred) noexcept;
  template <class Rule>
  Choice select(double epsilon, Rng& rng) noexcept;
  void greedy_values(bool with_sum, Choice& c, double& floor) noexcept;  // qv_, c.best, c.mean_all
  std::size_t pick_tied(double floor, std::size_t ties, std::size_t last, Rng& rng) const noexcept;
  double absorbing_tail(const Episode& ep, double& ret) const;
  void check_delta(double delta) const;
  void fold();
  void cut();
  [[noreturn]] void diverged(const char* what, double v) const;
  void encode(Episode& ep) {  // sp_ = the state parts of ep's state (and features)
    if (features_.empty())
      coder().state_part(ep.x, sp_.data());
    else
      encode_features(ep);
    if (!memory_.empty()) memory_.assign(sp_.data());
  }
  void encode_features(Episode& ep);

  const Problem* p_;  ///< the plant episodes run on (the problem, or a perturbed load of it)
  TdSettings s_;
  TdAlgorithm algo_;
  double beta_;
  TraceStore store_;
  TileMemory memory_;
  std::vector<std::uint64_t> sp_, sp_prev_;  // state parts of S' and S
  std::vector<TileCoder::Index> f_, f_next_;
  std::vector<double> qv_;  // Q(S', a) for every action, when computed
  FeatureEvaluator features_;
  std::vector<double> xa_;  // the augmented state (state, features), when there are features
  LearnerStats stats_;
};

}  // namespace mdp::rl
