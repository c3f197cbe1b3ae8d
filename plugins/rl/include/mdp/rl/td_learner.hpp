#pragma once
// Further learners on the same tile coder as SarsaLearner: Watkins's Q(lambda), Expected Sarsa(lambda)
// and True Online Sarsa(lambda), all with binary features and the same exact lazy trace representation
// (see sarsa.hpp): w_i = u_i + b_i * D with b_i = alpha * z_i / p, so "w += alpha * c * z" is
// D += c * p, "z *= gamma*lambda" is p *= gamma*lambda, and work per step is proportional to the
// features touched. stats().greedy counts the steps that evaluated every action. Each step of an episode (S, A) -> R,
// S', A' with x = F(S, A):
//
//   sarsa              z_x = 1 (or += 1);  delta = R + gamma Q(S', A') - Q(S, A);  w += alpha delta z;  z *= gamma
//   lambda q-lambda           as sarsa with the target gamma Q(S', A*), A* = A' when A' is greedy (ties with the
//                      maximum) else an argmax; after the update z = 0 when A' was exploratory (Watkins)
//   expected-sarsa     as sarsa with the target gamma sum_a pi(a|S') Q(S', a), pi the epsilon-greedy policy
//                      that selects: epsilon/|A| + (1 - epsilon)/|G| on each of the |G| tied-greedy actions
//   true-online-sarsa  dutch traces (S&B 2nd ed. §12.8, van Seijen et al. 2016):
//                      z = gamma lambda z + (1 - alpha gamma lambda z.x) x;
//                      w += alpha (delta + Q - Q_old) z - alpha (Q - Q_old) x;  Q_old = Q(S', A')
//
// Selection (shared, and generator-compatible with SarsaLearner): with epsilon > 0 one uniform draw
// decides exploration, then a uniform action; otherwise the greedy set G (values within
// tie_tolerance * (1 + |best|) of the best) and, when |G| > 1, a uniform member of G. Terminal states
// do not bootstrap; the horizon bootstraps; absorbing states end the episode with the discounted
// remaining penalties as the final reward (as SarsaLearner). Deterministic; no allocation per step.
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

enum class TdAlgorithm : std::uint8_t { sarsa, q_lambda, expected_sarsa, true_online_sarsa };

/// The solver name of an algorithm ("sarsa-lambda", "q-lambda", "expected-sarsa", "true-online-sarsa").
std::string_view algorithm_name(TdAlgorithm a) noexcept;

class TdLearner {
 public:
  /// settings.accumulating is ignored by true-online-sarsa (dutch traces).
  TdLearner(const Problem& problem, TileCoder coder, const SarsaSettings& settings, TdAlgorithm algorithm);

  /// One training episode from x0 (see SarsaLearner::run_episode): returns the undiscounted return.
  double run_episode(Episode& ep, std::span<const double> x0, double epsilon, Rng& explore);

  const TileCoder& coder() const { return coder_; }
  const std::vector<double>& weights() const { return u_; }  ///< between episodes
  void set_weights(std::span<const double> w);
  const SarsaSettings& settings() const { return s_; }
  TdAlgorithm algorithm() const { return algo_; }
  const LearnerStats& stats() const { return stats_; }
  void set_stats(const LearnerStats& s) { stats_ = s; }
  /// Q(x, a) for all a with the current weights (between episodes), for tests.
  void values(std::span<const double> x, std::span<double> q) const;

 private:
  struct Choice {
    std::size_t action;
    double q;       // Q(S', A')
    double target;  // what the TD target bootstraps from (before gamma)
    bool greedy;    // A' is in the greedy set
  };
  Choice select(double epsilon, Rng& rng) noexcept;
  void refresh() noexcept;  // rows of sp_ current, running sums valid
  // Q(S, A) from the current rows (dense tilings) and the weight arrays (hashed ones); sum_b: its b part.
  double read(const TileCoder::Index* f, std::size_t a, double& sum_b) const noexcept;
  // Sets b_i += db (add) or b_i = db (replace) on every feature of f (action a at the current rows'
  // state), keeping w_i; with Read, returns Q(S, A) read before the writes (dense coders only).
  template <bool Read, bool Hashed>
  double visit_impl(const TileCoder::Index* f, std::size_t a, double db, bool add) noexcept;
  double read_write(const TileCoder::Index* f, std::size_t a, double db, bool add) noexcept;
  void copy_to_sharers(std::size_t a) noexcept;  // a's cells (u, b) to the actions sharing them
  void write(const TileCoder::Index* f, std::size_t a, double db, bool add) noexcept;
  // w_i -= du on every feature of f (action a at state parts sp, which may differ from the rows').
  void shift(const TileCoder::Index* f, const std::uint64_t* sp, std::size_t a, double du) noexcept;
  // A true-online correction w -= du on the features f of (S, action), deferred to the next visit
  // (sp: S's state parts). The pointers are f_next_ and sp_prev_ at that visit.
  struct Pending {
    const TileCoder::Index* f;
    const std::uint64_t* sp;
    std::size_t action;
    double du;
  };
  // The pending correction and the dutch visit of (S, a) with b += db (dense coders), in one pass;
  // returns Q(S, a) with the correction applied.
  double dutch_visit(const Pending& pend, const TileCoder::Index* f, std::size_t a, double db) noexcept;
  template <bool Hashed>
  void shift_impl(const TileCoder::Index* f, const std::uint64_t* sp, std::size_t a, double du) noexcept;
  void rebase() noexcept;
  void cut();   // Watkins: u += b D, b = 0 over live traces mid-episode
  void fold();  // the same at the end of an episode
  void invalidate() noexcept;
  [[noreturn]] void diverged(const char* what, double v) const;

  const Problem& p_;
  TileCoder coder_;
  SarsaSettings s_;
  TdAlgorithm algo_;
  bool needs_all_ = false;  // target needs every action's value at every step
  double beta_;
  std::vector<double> u_, b_;
  // True online only: one bit per feature, set while it is in touched_ (its b may return to
  // exactly 0 while live; the other algorithms' b != 0 exactly when the feature is in touched_).
  std::vector<std::uint64_t> live_;
  std::vector<TileCoder::Index> touched_;  // [0, n_touched_): features with a live trace
  std::size_t n_touched_ = 0;
  double D_ = 0.0, p_t_ = 1.0;
  std::vector<std::uint64_t> sp_, sp_prev_;  // state parts of S' and S
  std::vector<TileCoder::Index> f_, f_next_;
  std::size_t stride_;
  std::vector<double> qv_;
  // As SarsaLearner: per tiling, the (u, b) of all actions at cached_sp_[t] (a row), refreshed at
  // every selection (dense tilings regathered only when their state part changed, hashed ones
  // always), kept equal to u_, b_ by every write. Running per-action sums su_, sb_ of the rows,
  // moved by differences and recomputed exactly at episode start, at rebases and every 256
  // selections.
  std::vector<std::uint64_t> cached_sp_;
  std::vector<double> cu_, cb_;
  std::vector<double> su_, sb_;
  bool sums_valid_ = false;
  unsigned since_exact_ = 0;
  // Per action a: the cached copies of a's cells held by other actions sharing the cell in a dense
  // tiling ([share_begin_[a], share_begin_[a + 1]) of share_, grouped by the other action).
  struct Share {
    std::uint32_t src, dst;  // cu_ index of a's copy and of the other action's copy
    std::uint32_t action;    // the other action
    std::uint32_t tiling;
  };
  std::vector<std::uint32_t> share_begin_;
  std::vector<Share> share_;
  LearnerStats stats_;
};

/// The `q-lambda`, `expected-sarsa` and `true-online-sarsa` solvers: the sarsa-lambda keys (no
/// `traces` for true-online-sarsa; lambda defaults to 0 for expected-sarsa), the shared training loop.
class TdSolver final : public Solver {
 public:
  TdSolver(const Problem& p, const ConfigNode& n, TdAlgorithm algorithm);
  ParameterSet parameters() const override;
  SolveResult solve(const Problem& p, const SolveOptions& o, const SolveHooks& hooks) override;
  const SarsaConfig& config() const { return cfg_; }
  TdAlgorithm algorithm() const { return algo_; }
  std::string describe() const;

 private:
  TdAlgorithm algo_;
  SarsaConfig cfg_;
  std::uint64_t fingerprint_;
};

/// Registers q-lambda, expected-sarsa and true-online-sarsa.
void register_td_solvers(Registry& registry);

}  // namespace mdp::rl
