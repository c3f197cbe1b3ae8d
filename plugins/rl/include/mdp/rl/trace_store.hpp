#pragma once
// The weights and eligibility traces of a tile-coded TD learner in an exact lazy form, so that the
// work per step is proportional to the features touched, not to the number of live traces.
//
// With beta = gamma*lambda and p = beta^(t - t0) (t0: the last rebase), every weight is kept as
//   w_i = u_i + b_i * D,   D = sum_{t0 <= tau < t} c_tau * p_tau,
// where b_i = alpha * z_i / p is constant between visits. So "w += alpha * c * z" is
// add_error(c) (D += c * p), "z *= beta" is decay(beta) (p *= beta), and a visit rewrites (u_i, b_i)
// so that w_i is unchanged and the trace takes its new value. When p falls below 2^-10 the store is
// rebased (u += b D, b *= p, D = 0, p = 1) over the features with a live trace, which bounds the
// cancellation in u_i = w_i - b_i D to about 10 bits and keeps b from overflowing. At the end of each
// episode every touched feature is folded back (u += b D, b = 0), so between episodes u is the
// weight vector. A trace is dropped only when b underflows to exactly 0.
//
// Speed: every step reads, per tiling, the (u, b) of all actions' cells around the current state (a
// row). Rows are cached and regathered only when that tiling's state part changes; visits update
// the cached copies. Per action, running sums of the rows' u and b are kept by differences, so a
// value is su[a] + D * sb[a] instead of a sum over the tilings; they are recomputed exactly (in
// tiling order) at episode start, at every rebase and at least every 256 refreshes, which bounds
// their rounding drift. Hashed tilings are regathered at every refresh and visited in the weight
// arrays. Nothing here allocates after construction.
//
// Per-group step sizes (TilingGroup::alpha_scale s_g): the trace of a feature of group g is kept as
// b_i = s_g * alpha * z_i / p, so every visit's db and every true-online correction du is multiplied by
// its tiling's scale, and "w += alpha c z" becomes w_i += s_g alpha c z_i with no other change (D and p
// are shared). Coders whose scales are all 1 run the unscaled instantiations (no multiply at all).
#include <cstdint>
#include <span>
#include <vector>

#include "mdp/rl/tile_coder.hpp"

namespace mdp::rl {

class TraceStore {
 public:
  using Index = TileCoder::Index;
  /// max_visits: the most (state, action) visits in one episode (bounds the live traces).
  /// dutch: traces may return to exactly 0 while live (true online), so liveness is kept in flags.
  TraceStore(TileCoder coder, double init, std::uint64_t max_visits, bool dutch);

  const TileCoder& coder() const noexcept { return coder_; }
  /// Between episodes: the weight vector. Setting it (checkpoint restore) must keep its size.
  const std::vector<double>& weights() const noexcept { return u_; }
  void set_weights(std::span<const double> w);

  /// Starts an episode: D = 0, p = 1 (the rows are gathered afresh by the first refresh).
  void begin_episode() noexcept;
  /// Makes the rows those of state parts sp; returns the number of dense rows gathered.
  long refresh(const std::uint64_t* sp) noexcept;
  /// Q(S, a) at the rows' state.
  double value(std::size_t a) const noexcept { return su_[a] + D_ * sb_[a]; }
  /// Q(S, a) for every a < stride() (padding 0); returns the largest over the actions.
  double values(double* q) const noexcept;
  /// The sum of b over a's cells at the rows' state (z.x = p * b_sum for true online).
  double b_sum(std::size_t a) const noexcept { return sb_[a]; }
  std::size_t stride() const noexcept { return stride_; }

  /// The trace on every feature f of action a at the rows' state becomes alpha * z / p = db (add:
  /// += db), keeping each w_i; returns Q(S, a) read before the writes.
  double read_visit(const Index* f, std::size_t a, double db, bool add) noexcept;
  /// Q(S, a) and the sum of b over f, read from the rows (dense tilings) and the weights (hashed).
  double read(const Index* f, std::size_t a, double& b_sum) const noexcept;
  /// read_visit without the read.
  void visit(const Index* f, std::size_t a, double db, bool add) noexcept;

  /// A correction w_i -= du on the features f of (S, action) (sp: S's state parts, which may differ
  /// from the rows').
  struct Shift {
    const Index* f = nullptr;
    const std::uint64_t* sp = nullptr;
    std::size_t action = 0;
    double du = 0.0;
  };
  void shift(const Shift& s) noexcept;
  /// Dense coders: shift(s) then the accumulating visit of (f, a) with b += db, in one pass where both
  /// hit a cell; returns Q(S, a) after the correction.
  double shift_visit(const Shift& s, const Index* f, std::size_t a, double db) noexcept;

  /// w += c * z (in D).
  void add_error(double c) noexcept { D_ += c * p_; }
  double p() const noexcept { return p_; }
  /// z *= beta; true when the store must be rebased before the next visit.
  bool decay(double beta) noexcept {
    p_ *= beta;
    return p_ < rebase_below;
  }
  void rebase() noexcept;
  /// z = 0 mid-episode (Watkins's cut). Returns false when a weight left [-bound, bound].
  bool cut(double bound, double& bad) noexcept;
  /// The same at the end of an episode, after which the weights are the plain vector again.
  bool fold(double bound, double& bad) noexcept;

 private:
  static constexpr double rebase_below = 1.0 / 1024.0;
  template <bool Read, bool Hashed, bool Dutch, bool Scaled>
  double visit_impl(const Index* f, std::size_t a, double db, bool add) noexcept;
  template <bool Read, bool Hashed, bool Dutch>
  double visit_scaled(const Index* f, std::size_t a, double db, bool add) noexcept {
    return scaled_ ? visit_impl<Read, Hashed, Dutch, true>(f, a, db, add)
                   : visit_impl<Read, Hashed, Dutch, false>(f, a, db, add);
  }
  template <bool Hashed, bool Scaled>
  void shift_impl(const Index* f, const std::uint64_t* sp, std::size_t a, double du) noexcept;
  template <bool Scaled>
  double shift_visit_impl(const Shift& s, const Index* f, std::size_t a, double db) noexcept;
  void copy_to_sharers(std::size_t a) noexcept;
  void gather_all(const std::uint64_t* sp) noexcept;
  bool fold_traces(double bound, double& bad) noexcept;  // u += b D, b = 0 over the live traces
  void invalidate() noexcept;

  TileCoder coder_;
  std::size_t stride_;  // row length: actions rounded up to 8 (padding stays 0)
  bool dutch_;
  std::vector<double> scale_;  // per tiling: its group's alpha_scale
  bool scaled_ = false;        // some scale is not 1
  std::vector<double> u_, b_;
  // Dutch traces only: one bit per feature, set while it is in touched_ (its b may return to exactly
  // 0 while live; otherwise b != 0 exactly when the feature is in touched_).
  std::vector<std::uint64_t> live_;
  std::vector<Index> touched_;  // [0, n_touched_): features with a live trace, plus one spare slot
  std::size_t n_touched_ = 0;
  double D_ = 0.0, p_ = 1.0;
  // Row t: cu_/cb_[t * stride_ + a] = (u, b) of action a's cell at state part cached_sp_[t].
  std::vector<std::uint64_t> cached_sp_;
  std::vector<double> cu_, cb_;
  std::vector<double> su_, sb_;  // running column sums of the rows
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
};

}  // namespace mdp::rl
