#pragma once
// Sarsa(lambda) with binary (tile-coded) features, replacing or accumulating traces, in an exact
// lazy formulation whose work per step is proportional to the features touched, not to the
// number of live traces.
//
// The textbook step (Sutton & Barto 2nd ed., §12.7, binary features) is
//   delta = R - sum_{F(S,A)} w;  z_i = 1 (or z_i += 1) for i in F(S,A);
//   delta += gamma * sum_{F(S',A')} w  (not at terminal states);  w += alpha * delta * z;  z *= gamma*lambda.
// With beta = gamma*lambda and p_t = beta^(t - t0) (t0: the last rebase), every weight is kept as
//   w_i(t) = u_i + b_i * D,   D = sum_{t0 <= tau < t} delta_tau * p_tau,
// where b_i = alpha * z_i(t) / p_t is constant between visits. So "w += alpha delta z" is
// D += delta * p, "z *= beta" is p *= beta, and a visit rewrites (u_i, b_i) so that w_i is unchanged
// and the trace is 1 (or +1). When p falls below 2^-10 the representation is rebased (u += b D,
// b *= p, D = 0, p = 1) over the features with a live trace, which bounds the cancellation in
// u_i = w_i - b_i D to ~10 bits and keeps b from overflowing. At the end of each episode every
// touched feature is folded back (u += b D, b = 0), so between episodes u is the weight vector.
// A trace is dropped only when b underflows to exactly 0 (the textbook trace would be 0 as well).
#include <atomic>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "mdp/plugin.hpp"
#include "mdp/plugins/rl/q_function.hpp"
#include "mdp/plugins/rl/tile_coder.hpp"
#include "mdp/problem.hpp"

namespace mdp::rl {

/// Greedy selection during learning treats actions within tie_tolerance * (1 + |best|) of the best
/// value as tied and picks one uniformly at random.
inline constexpr double tie_tolerance = 1e-10;

struct SarsaSettings {
  double alpha = 0.1;  ///< step size applied to each weight (already divided by tilings if so configured)
  double gamma = 1.0;
  double lambda = 0.9;
  bool accumulating = false;
  double max_abs = 1e9;  ///< |Q| or |w| beyond this (or non-finite) is divergence
  double init = 0.0;     ///< initial weight value
};

/// Per-phase step counts and (optional) timing, for the benchmark.
struct LearnerStats {
  long steps = 0;   ///< environment steps
  long greedy = 0;  ///< steps that evaluated all actions
  long rebases = 0;
  long regathers = 0;  ///< tilings whose cached block was gathered again (not checkpointed)
};

/// The learning algorithm alone: no files, no schedule, no evaluation. Deterministic.
class SarsaLearner {
 public:
  SarsaLearner(const Problem& problem, TileCoder coder, const SarsaSettings& settings);

  /// One training episode from x0 with exploration rate epsilon. Returns the undiscounted return;
  /// entering an absorbing state ends the episode with the rest of the horizon's penalties
  /// (discounted in the update, undiscounted in the return), exactly what the evaluator charges.
  double run_episode(Episode& ep, std::span<const double> x0, double epsilon, Rng& explore);

  const TileCoder& coder() const { return coder_; }
  /// Between episodes: the weight vector. Setting it (checkpoint restore) must keep its size.
  const std::vector<double>& weights() const { return u_; }
  void set_weights(std::span<const double> w);
  const SarsaSettings& settings() const { return s_; }
  const LearnerStats& stats() const { return stats_; }
  void set_stats(const LearnerStats& s) { stats_ = s; }

  /// Q(x, a) for all a with the current weights (between episodes), for tests.
  void values(std::span<const double> x, std::span<double> q) const;

 private:
  double read(const TileCoder::Index* f, std::size_t a) const noexcept;
  void visit(const TileCoder::Index* f, std::size_t a) noexcept;
  double read_visit(const TileCoder::Index* f, std::size_t a) noexcept;  // read() then visit()
  template <bool Read, bool Hashed>
  double visit_impl(const TileCoder::Index* f, std::size_t a) noexcept;
  void invalidate() noexcept;
  void refresh(const std::uint64_t* sp) noexcept;
  std::size_t select(const std::uint64_t* sp, double epsilon, Rng& rng, double& q_out) noexcept;
  void rebase();
  void fold();
  [[noreturn]] void diverged(const char* what, double v) const;

  const Problem& p_;
  TileCoder coder_;
  SarsaSettings s_;
  double beta_;
  std::vector<double> u_, b_;              // see the header comment
  std::vector<TileCoder::Index> touched_;  // [0, n_touched_): features with b != 0, no duplicates
  std::size_t n_touched_ = 0;
  double D_ = 0.0, p_t_ = 1.0, alpha_over_p_ = 0.0;
  std::vector<std::uint64_t> sp_;
  std::vector<TileCoder::Index> f_, f_next_;
  std::vector<double> qa_;
  // Every step reads, per tiling, the (u, b) pairs of all actions' cells around the current state
  // (row t of cu_/cb_, [t * stride_ + a]). Rows are cached and regathered only when that tiling's
  // state part changes, so after each selection every dense tiling's row is the current state's;
  // a visit updates the cached copies of the cells it writes. Hashed tilings are gathered at every
  // selection and visited in the weight arrays.
  std::vector<std::uint64_t> cached_sp_;
  std::size_t stride_;  // row length of cu_/cb_: actions rounded up to 8 (padding stays 0)
  std::vector<double> cu_, cb_;
  // Running column sums su_[a] = sum_t cu_[t][a] (sb_ likewise) over the rows, kept by
  // differences when a row is regathered or a visit writes a cached cell, so a step does not
  // re-add 30 rows. Recomputed exactly (in tiling order) at episode start, at every rebase and
  // at least every 256 selections, which bounds their rounding drift to that many steps' updates.
  std::vector<double> su_, sb_;
  bool sums_valid_ = false;
  unsigned since_exact_ = 0;
  // Per action a: the cached copies of a's cells held by other actions sharing that cell in a
  // dense tiling ([share_begin_[a], share_begin_[a + 1]) of share_).
  struct Share {
    std::uint32_t src, dst;  // cu_ index of a's copy and of the other action's copy
    std::uint32_t action;    // the other action
  };
  std::vector<std::uint32_t> share_begin_;
  std::vector<Share> share_;
  LearnerStats stats_;
};

/// The `sarsa-lambda` solver's configuration (the `solver:` section).
struct SarsaConfig {
  std::vector<TilingGroup> tiles;
  SarsaSettings settings;
  double alpha_raw = 0.1;         ///< alpha as written
  bool alpha_per_tiling = false;  ///< effective step = alpha / (number of tilings)
  long episodes = 1000;
  double epsilon = 0.1;
  double epsilon_until = 0.95;      ///< fraction of the episodes run with `epsilon`
  long epsilon_until_episode = -1;  ///< absolute alternative (>= 0 when given)
  double epsilon_after = 0.0;
  long eval_every = 0;  ///< 0: episodes / 50
  std::string traces = "replacing";

  static SarsaConfig read(const Problem& problem, const ConfigNode& node);
  /// Episodes [0, switch) use epsilon, the rest epsilon_after.
  long epsilon_switch() const;
  double epsilon_at(long episode) const { return episode < epsilon_switch() ? epsilon : epsilon_after; }
  std::string describe() const;
};

/// The `sarsa-lambda` solver (public so tools such as the benchmark can read its configuration).
class SarsaLambdaSolver final : public Solver {
 public:
  SarsaLambdaSolver(const Problem& p, const ConfigNode& n);
  ParameterSet parameters() const override;
  SolveResult solve(const Problem& p, const SolveOptions& o, const SolveHooks& hooks) override;
  const SarsaConfig& config() const { return cfg_; }

 private:
  SarsaConfig cfg_;
  std::uint64_t fingerprint_;
};

/// Registers `sarsa-lambda` and the policy loader for MDPTQ001 files.
void register_sarsa(Registry& registry);

}  // namespace mdp::rl
