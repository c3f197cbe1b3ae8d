// Q(lambda), Expected Sarsa(lambda), True Online Sarsa(lambda) (and plain Sarsa(lambda), for tests) on
// the exact lazy trace representation; see td_learner.hpp for the updates. The speed work is
// SarsaLearner's (sarsa.cpp): cached rows refreshed at every selection, running per-action sums.
#include "mdp/plugins/rl/td_learner.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <fmt/format.h>

#include "block_sum.hpp"
#include "mdp/error.hpp"
#include "mdp/plugins/rl/q_function.hpp"

namespace mdp::rl {
namespace {
// Rebase when p drops below this: bounds the cancellation in u = w - b D to about 10 bits (as sarsa).
constexpr double rebase_below = 1.0 / 1024.0;

// One bit per weight: the feature is in touched_ (true online only).
inline bool test_live(const std::uint64_t* live, std::uint32_t i) noexcept { return (live[i >> 6] >> (i & 63)) & 1; }
inline void set_live(std::uint64_t* live, std::uint32_t i) noexcept { live[i >> 6] |= std::uint64_t{1} << (i & 63); }
inline void clear_live(std::uint64_t* live, std::uint32_t i) noexcept {
  live[i >> 6] &= ~(std::uint64_t{1} << (i & 63));
}

// The cached rows' part of a rebase (cu += cb D, cb *= p) or of a Watkins cut (p = 0: cb = 0), over
// n doubles (a multiple of 8). Element-wise, no fused multiply-add (none of the targets enables
// FMA), so every width gives the scalar loop's bits. Built for AVX-512, AVX2 and baseline x86-64.
template <int W>
struct Vec {
  typedef double type __attribute__((vector_size(W * 8)));
};
template <int W, bool Cut>
__attribute__((always_inline)) inline void rows_w(double* cu, double* cb, std::size_t n, double D, double p) noexcept {
  using V = typename Vec<W>::type;
  V d = V{} + D, q = V{} + p;
  for (std::size_t i = 0; i < n; i += W) {
    V x, y;
    std::memcpy(&x, cu + i, sizeof x);
    std::memcpy(&y, cb + i, sizeof y);
    x += y * d;
    if constexpr (Cut)
      y = V{};
    else
      y *= q;
    std::memcpy(cu + i, &x, sizeof x);
    std::memcpy(cb + i, &y, sizeof y);
  }
}

#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(undefined_behavior_sanitizer)
#define MDP_TD_BASELINE_ONLY 1
#endif
#endif
#if !defined(__x86_64__) || defined(__SANITIZE_ADDRESS__) || !(defined(__GNUC__) || defined(__clang__))
#define MDP_TD_BASELINE_ONLY 1
#endif

using RowsFn = void (*)(double*, double*, std::size_t, double, double, bool) noexcept;
void rows_base(double* cu, double* cb, std::size_t n, double D, double p, bool cut) noexcept {
  if (cut)
    rows_w<2, true>(cu, cb, n, D, p);
  else
    rows_w<2, false>(cu, cb, n, D, p);
}
#ifndef MDP_TD_BASELINE_ONLY
__attribute__((target("avx2"))) void rows_avx2(double* cu, double* cb, std::size_t n, double D, double p,
                                               bool cut) noexcept {
  if (cut)
    rows_w<4, true>(cu, cb, n, D, p);
  else
    rows_w<4, false>(cu, cb, n, D, p);
}
__attribute__((target("avx512f"))) void rows_avx512(double* cu, double* cb, std::size_t n, double D, double p,
                                                    bool cut) noexcept {
  if (cut)
    rows_w<8, true>(cu, cb, n, D, p);
  else
    rows_w<8, false>(cu, cb, n, D, p);
}
#endif

RowsFn pick_rows() noexcept {
#ifndef MDP_TD_BASELINE_ONLY
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f")) return rows_avx512;
  if (__builtin_cpu_supports("avx2")) return rows_avx2;
#endif
  return rows_base;
}

void update_rows(double* cu, double* cb, std::size_t n, double D, double p, bool cut) noexcept {
  static const RowsFn fn = pick_rows();
  fn(cu, cb, n, D, p, cut);
}
}  // namespace

std::string_view algorithm_name(TdAlgorithm a) noexcept {
  switch (a) {
    case TdAlgorithm::sarsa:
      return "sarsa-lambda";
    case TdAlgorithm::q_lambda:
      return "q-lambda";
    case TdAlgorithm::expected_sarsa:
      return "expected-sarsa";
    case TdAlgorithm::true_online_sarsa:
      return "true-online-sarsa";
  }
  return "?";
}

TdLearner::TdLearner(const Problem& problem, TileCoder coder, const SarsaSettings& settings, TdAlgorithm algorithm)
    : p_(problem),
      coder_(std::move(coder)),
      s_(settings),
      algo_(algorithm),
      needs_all_(algorithm == TdAlgorithm::q_lambda || algorithm == TdAlgorithm::expected_sarsa),
      beta_(settings.gamma * settings.lambda),
      u_(coder_.size(), settings.init),
      b_(coder_.size(), 0.0),
      live_(algorithm == TdAlgorithm::true_online_sarsa ? (coder_.size() + 63) / 64 : 0, 0),
      sp_(coder_.tilings()),
      sp_prev_(coder_.tilings()),
      f_(coder_.tilings()),
      f_next_(coder_.tilings()),
      stride_((coder_.actions() + 7) / 8 * 8),
      qv_(stride_, 0.0),
      cached_sp_(coder_.tilings()),
      cu_(coder_.tilings() * stride_, 0.0),
      cb_(coder_.tilings() * stride_, 0.0),
      su_(stride_, 0.0),
      sb_(stride_, 0.0) {
  const std::string_view name = algorithm_name(algo_);
  if (coder_.actions() != problem.actions().size()) throw Error("tile coder and problem disagree on the action count");
  if (coder_.actions() > 65535) throw Error(fmt::format("{}: at most 65535 actions", name));
  if (!(s_.alpha > 0) || !std::isfinite(s_.alpha)) throw Error(fmt::format("{}: alpha must be positive", name));
  if (algo_ == TdAlgorithm::true_online_sarsa) s_.accumulating = false;
  const std::size_t A = coder_.actions();
  // Grouped by the other action, so its running sums take one add per group (visit_impl, shift_impl).
  for (std::size_t a = 0; a < A; ++a) {
    share_begin_.push_back(static_cast<std::uint32_t>(share_.size()));
    for (std::size_t c = 0; c < A; ++c) {
      if (c == a) continue;
      for (std::size_t t = 0; t < coder_.tilings(); ++t) {
        if (coder_.tiling_hashed(t)) continue;
        const std::uint64_t* off = coder_.action_offsets(t);
        if (off[c] == off[a])
          share_.push_back(Share{static_cast<std::uint32_t>(t * stride_ + a),
                                 static_cast<std::uint32_t>(t * stride_ + c), static_cast<std::uint32_t>(c),
                                 static_cast<std::uint32_t>(t)});
      }
    }
  }
  share_begin_.push_back(static_cast<std::uint32_t>(share_.size()));
  // Live traces are distinct features, at most tilings per step of an episode.
  const auto per_episode = static_cast<std::uint64_t>(problem.horizon() + 1) * coder_.tilings();
  // One spare slot: visits store every feature at touched_[n_touched_] and count only new ones.
  touched_.resize(static_cast<std::size_t>(std::min<std::uint64_t>(coder_.size(), per_episode)) + 1);
  invalidate();
}

void TdLearner::set_weights(std::span<const double> w) {
  if (w.size() != u_.size()) throw Error(fmt::format("{}: weight vector of the wrong size", algorithm_name(algo_)));
  std::copy(w.begin(), w.end(), u_.begin());
  invalidate();
}

void TdLearner::invalidate() noexcept {
  std::fill(cached_sp_.begin(), cached_sp_.end(), ~std::uint64_t{0});
  sums_valid_ = false;
}

void TdLearner::values(std::span<const double> x, std::span<double> q) const {
  std::vector<std::uint64_t> sp(coder_.tilings());
  coder_.state_part(x, sp.data());
  action_values(coder_, sp.data(), u_.data(), q.data());
}

void TdLearner::diverged(const char* what, double v) const {
  throw NumericError(fmt::format(
      "{} diverged: {} reached {} after {} steps (bound {:g}); lower alpha (now {:g} per weight) or lambda. "
      "No weights were written from this run after its last checkpoint.",
      algorithm_name(algo_), what, v, stats_.steps, s_.max_abs, s_.alpha));
}

double TdLearner::read(const TileCoder::Index* f, std::size_t a, double& sum_b) const noexcept {
  // Dense tilings' cells are read from the current rows, hashed ones from the weight arrays.
  double su = 0.0, sb = 0.0;
  for (std::size_t t = 0; t < coder_.tilings(); ++t) {
    if (!coder_.tiling_hashed(t)) {
      su += cu_[t * stride_ + a];
      sb += cb_[t * stride_ + a];
    } else {
      su += u_[f[t]];
      sb += b_[f[t]];
    }
  }
  sum_b = sb;
  return su + D_ * sb;
}

template <bool Read, bool Hashed>
double TdLearner::visit_impl(const TileCoder::Index* f, std::size_t a, double db, bool add) noexcept {
  // Locals, so the compiler need not reload members after each store.
  const double D = D_;
  const std::size_t S = stride_, n = coder_.tilings();
  double* const u = u_.data();
  double* const b = b_.data();
  double* const cu = cu_.data();
  double* const cb = cb_.data();
  double* const csu = su_.data();
  double* const csb = sb_.data();
  std::uint64_t* const live = live_.data();
  const bool dutch = !live_.empty();
  TileCoder::Index* const touched = touched_.data();
  std::size_t nt = n_touched_;
  double su = 0.0, sb = 0.0;
  double dsu = 0.0, dsb = 0.0;  // changes of a's own running sums, added once at the end
  // Sequential read-modify-write: a hashed cell listed twice in f gets both updates (dense tilings
  // never share a cell, and their current values are the cached copies).
  for (std::size_t t = 0; t < n; ++t) {
    const auto i = f[t];
    const bool cached = !Hashed || !coder_.tiling_hashed(t);
    const std::size_t k = t * S + a;
    const double bi = cached ? cb[k] : b[i];
    const double ui = cached ? cu[k] : u[i];
    if constexpr (Read) {
      su += ui;
      sb += bi;
    }
    const double w = ui + bi * D;
    const double nb = add ? bi + db : db;
    const double nu = w - nb * D;
    // A new trace (b was 0) joins the list. b != 0 implies a live trace; only dutch traces can
    // return to exactly 0 while live (an increment may be negative), so only they consult the flags.
    // Capacity: at most min(weights, tilings x horizon) distinct features, plus the spare slot.
    if (!dutch) {
      touched[nt] = i;  // branch-free: whether the trace is new is unpredictable
      nt += bi == 0.0 && nb != 0.0;
    } else if (bi == 0.0 && nb != 0.0 && !test_live(live, i)) {
      set_live(live, i);
      touched[nt++] = i;
    }
    u[i] = nu;
    b[i] = nb;
    if (cached) {
      cu[k] = nu;
      cb[k] = nb;
      dsu += nu - ui;
      dsb += nb - bi;
    }
  }
  csu[a] += dsu;
  csb[a] += dsb;
  copy_to_sharers(a);
  n_touched_ = nt;
  return su + D * sb;
}

void TdLearner::copy_to_sharers(std::size_t a) noexcept {
  // Other actions' copies of a's cells (actions sharing a cell in some tiling); one running-sum
  // update per other action, not a chain of read-modify-writes through memory.
  double* const cu = cu_.data();
  double* const cb = cb_.data();
  double* const csu = su_.data();
  double* const csb = sb_.data();
  const Share* const sh = share_.data();
  for (std::uint32_t j = share_begin_[a], e = share_begin_[a + 1]; j < e;) {
    const std::uint32_t c = sh[j].action;
    double gu = 0.0, gb = 0.0;
    do {
      const double nu = cu[sh[j].src], nb = cb[sh[j].src];
      gu += nu - cu[sh[j].dst];
      gb += nb - cb[sh[j].dst];
      cu[sh[j].dst] = nu;
      cb[sh[j].dst] = nb;
    } while (++j < e && sh[j].action == c);
    csu[c] += gu;
    csb[c] += gb;
  }
}

void TdLearner::write(const TileCoder::Index* f, std::size_t a, double db, bool add) noexcept {
  if (coder_.hashed())
    visit_impl<false, true>(f, a, db, add);
  else
    visit_impl<false, false>(f, a, db, add);
}

double TdLearner::read_write(const TileCoder::Index* f, std::size_t a, double db, bool add) noexcept {
  // Hashed tilings may share a cell within f: then read everything before writing anything.
  if (coder_.hashed()) {
    double sb;
    const double q = read(f, a, sb);
    visit_impl<false, true>(f, a, db, add);
    return q;
  }
  return visit_impl<true, false>(f, a, db, add);
}

void TdLearner::shift(const TileCoder::Index* f, const std::uint64_t* sp, std::size_t a, double du) noexcept {
  if (coder_.hashed())
    shift_impl<true>(f, sp, a, du);
  else
    shift_impl<false>(f, sp, a, du);
}

template <bool Hashed>
void TdLearner::shift_impl(const TileCoder::Index* f, const std::uint64_t* sp, std::size_t a, double du) noexcept {
  // The rows may already be those of the next state: only cells in a current row have copies.
  const std::size_t S = stride_, n = coder_.tilings();
  double* const u = u_.data();
  double* const cu = cu_.data();
  double* const csu = su_.data();
  const std::uint64_t* const csp = cached_sp_.data();
  double dsu = 0.0;
  for (std::size_t t = 0; t < n; ++t) {
    const auto i = f[t];
    const double nu = u[i] - du;
    u[i] = nu;
    if ((!Hashed || !coder_.tiling_hashed(t)) && csp[t] == sp[t]) {
      const std::size_t k = t * S + a;
      dsu += nu - cu[k];
      cu[k] = nu;
    }
  }
  csu[a] += dsu;
  const Share* const sh = share_.data();
  for (std::uint32_t j = share_begin_[a], e = share_begin_[a + 1]; j < e;) {
    const std::uint32_t c = sh[j].action;
    double gu = 0.0;
    do {
      if (csp[sh[j].tiling] != sp[sh[j].tiling]) continue;
      const double nu = cu[sh[j].src];
      gu += nu - cu[sh[j].dst];
      cu[sh[j].dst] = nu;
    } while (++j < e && sh[j].action == c);
    csu[c] += gu;
  }
}

double TdLearner::dutch_visit(const Pending& pend, const TileCoder::Index* f, std::size_t a, double db) noexcept {
  // Dense coders only. The rows are S's; the pending correction's features are those of the
  // previous step (S_prev, A_prev). In a tiling where both steps hit the same cell (the common
  // case: same row, same action or one sharing its cell) the correction and the visit read and
  // write the cell once; elsewhere the correction is shift()'s.
  const double D = D_, du = pend.du;
  const std::size_t S = stride_, n = coder_.tilings(), ap = pend.action;
  const TileCoder::Index* const fp = pend.f;
  const std::uint64_t* const spp = pend.sp;
  const std::uint64_t* const csp = cached_sp_.data();
  double* const u = u_.data();
  double* const b = b_.data();
  double* const cu = cu_.data();
  double* const cb = cb_.data();
  double* const csu = su_.data();
  double* const csb = sb_.data();
  std::uint64_t* const live = live_.data();
  TileCoder::Index* const touched = touched_.data();
  std::size_t nt = n_touched_;
  double su = 0.0, sb = 0.0, dsu = 0.0, dsb = 0.0, dsp = 0.0;
  for (std::size_t t = 0; t < n; ++t) {
    const auto i = fp[t], j = f[t];
    const std::size_t k = t * S + a;
    const double old_u = cu[k], bi = cb[k];
    double ui = old_u;
    if (i == j) {
      ui -= du;  // u_j - du (the copy equals u_j); A_prev's copy, if another action, is a's sharer
    } else {
      const double nu = u[i] - du;
      u[i] = nu;
      if (csp[t] == spp[t]) {  // the previous cell is in the current row (as A_prev's copy)
        const std::size_t kp = t * S + ap;
        dsp += nu - cu[kp];
        cu[kp] = nu;
      }
    }
    su += ui;
    sb += bi;
    const double w = ui + bi * D;
    const double nb = bi + db;
    const double nu = w - nb * D;
    // As visit_impl, branch-free (whether the trace is new is unpredictable).
    const bool fresh = (bi == 0.0) & (nb != 0.0) & !test_live(live, j);
    live[j >> 6] |= std::uint64_t{fresh} << (j & 63);
    touched[nt] = j;
    nt += fresh;
    u[j] = nu;
    b[j] = nb;
    cu[k] = nu;
    cb[k] = nb;
    dsu += nu - old_u;
    dsb += nb - bi;
  }
  csu[ap] += dsp;
  csu[a] += dsu;
  csb[a] += dsb;
  const Share* const sh = share_.data();
  // Copies of the corrected cells that are not also visited ones (those are a's below). With the
  // same action there are none: in a tiling whose row is unchanged the cell is the visited one.
  for (std::uint32_t q = share_begin_[ap], e = ap == a ? q : share_begin_[ap + 1]; q < e;) {
    const std::uint32_t c = sh[q].action;
    double gu = 0.0;
    do {
      const std::uint32_t t = sh[q].tiling;
      if (csp[t] != spp[t] || fp[t] == f[t]) continue;
      const double nu = cu[sh[q].src];
      gu += nu - cu[sh[q].dst];
      cu[sh[q].dst] = nu;
    } while (++q < e && sh[q].action == c);
    csu[c] += gu;
  }
  copy_to_sharers(a);
  n_touched_ = nt;
  return su + D * sb;
}

void TdLearner::refresh() noexcept {
  detail::refresh_rows(
      {coder_, u_.data(), b_.data(), stride_, cached_sp_.data(), cu_.data(), cb_.data(), su_.data(), sb_.data()},
      sp_.data(), sums_valid_, since_exact_, stats_.regathers);
}

TdLearner::Choice TdLearner::select(double epsilon, Rng& rng) noexcept {
  const std::size_t A = coder_.actions(), S = stride_;
  refresh();
  const double* const su = su_.data();
  const double* const sb = sb_.data();
  double* const qv = qv_.data();
  const double D = D_;
  const bool expected = algo_ == TdAlgorithm::expected_sarsa;
  double best = 0.0, floor = 0.0, sum_all = 0.0;
  std::size_t arg_best = 0;
  auto all_values = [&] {
    ++stats_.greedy;
    if (expected) {
      // Q(s, a), and Expected Sarsa's sum over all actions in four chains in the same pass (a
      // 60-add chain would cost more than the rest of the target).
      double s4[4] = {0.0, 0.0, 0.0, 0.0};
      std::size_t a = 0;
      for (; a + 4 <= A; a += 4)
        for (std::size_t k = 0; k < 4; ++k) {
          qv[a + k] = su[a + k] + D * sb[a + k];
          s4[k] += qv[a + k];
        }
      for (; a < A; ++a) {
        qv[a] = su[a] + D * sb[a];
        s4[0] += qv[a];
      }
      for (; a < S; ++a) qv[a] = su[a] + D * sb[a];
      sum_all = (s4[0] + s4[1]) + (s4[2] + s4[3]);
    } else {
      for (std::size_t a = 0; a < S; ++a) qv[a] = su[a] + D * sb[a];  // Q(s, a)
    }
    best = detail::max_value(qv, A);
    floor = best - tie_tolerance * (1.0 + std::fabs(best));
  };
  // The size of the greedy set (Expected Sarsa needs it at every step; the others only to break ties).
  std::size_t ties = 0;
  auto count_ties = [&] { arg_best = detail::count_at_least(qv, A, floor, ties); };  // the argmax when ties == 1
  if (needs_all_) all_values();
  if (expected) count_ties();
  Choice c{};
  if (epsilon > 0.0 && rng.uniform() < epsilon) {
    c.action = static_cast<std::size_t>(rng.below(A));
    c.q = su[c.action] + D * sb[c.action];  // the same bits as qv[c.action]
    c.greedy = needs_all_ && c.q >= floor;  // (not used by the other algorithms)
  } else {
    if (!needs_all_) all_values();
    // Uniformly random tie-breaking among the actions within rounding noise of the best.
    if (!expected) count_ties();
    std::size_t arg = arg_best;
    if (ties > 1) {
      auto k = rng.below(ties);
      for (std::size_t a = 0; a < A; ++a)
        if (qv[a] >= floor && k-- == 0) {
          arg = a;
          break;
        }
    }
    c.action = arg;
    c.q = qv[arg];
    c.greedy = true;
  }
  coder_.features(sp_.data(), c.action, f_next_.data());
  switch (algo_) {
    case TdAlgorithm::q_lambda:
      c.target = c.greedy ? c.q : best;  // A* = A' when A' ties for the maximum
      break;
    case TdAlgorithm::expected_sarsa: {
      // The greedy mean: almost always one action (then it is the maximum), else summed in index order.
      double mean_g = best;
      if (ties > 1) {
        double sum_g = 0.0;
        for (std::size_t a = 0; a < A; ++a)
          if (qv[a] >= floor) sum_g += qv[a];
        mean_g = sum_g / static_cast<double>(ties);
      }
      if (epsilon > 0.0) {
        c.target = (1.0 - epsilon) * mean_g + epsilon * (sum_all / static_cast<double>(A));
      } else {
        c.target = mean_g;
      }
      break;
    }
    default:
      c.target = c.q;
  }
  return c;
}

void TdLearner::rebase() noexcept {
  ++stats_.rebases;
  const double p = p_t_, D = D_;
  std::size_t keep = 0;
  for (std::size_t k = 0; k < n_touched_; ++k) {
    const auto i = touched_[k];
    u_[i] += b_[i] * D;
    b_[i] *= p;
    if (b_[i] != 0.0)
      touched_[keep++] = i;
    else if (!live_.empty())
      clear_live(live_.data(), i);
  }
  n_touched_ = keep;
  // Same operations on the cached copies (cells without a trace have b = 0 and do not change).
  update_rows(cu_.data(), cb_.data(), cu_.size(), D, p, false);
  // Fresh exact sums of the rebased rows (this also discards the drift of the running sums).
  if (sums_valid_) {
    detail::block_sums(cu_.data(), cb_.data(), coder_.tilings(), stride_, su_.data(), sb_.data());
    since_exact_ = 0;
  }
  D_ = 0.0;
  p_t_ = 1.0;
}

void TdLearner::cut() {
  const double D = D_;
  for (std::size_t k = 0; k < n_touched_; ++k) {
    const auto i = touched_[k];
    u_[i] += b_[i] * D;
    b_[i] = 0.0;
    if (!live_.empty()) clear_live(live_.data(), i);
    if (!(std::fabs(u_[i]) <= s_.max_abs)) diverged("a weight", u_[i]);
  }
  update_rows(cu_.data(), cb_.data(), cu_.size(), D, 0.0, true);
  // Each action's value su + D sb becomes its u sum (the same bits), with no b part.
  for (std::size_t a = 0; a < stride_; ++a) {
    su_[a] += D * sb_[a];
    sb_[a] = 0.0;
  }
  n_touched_ = 0;
  D_ = 0.0;
  p_t_ = 1.0;
}

void TdLearner::fold() {
  const double D = D_;
  for (std::size_t k = 0; k < n_touched_; ++k) {
    const auto i = touched_[k];
    u_[i] += b_[i] * D;
    b_[i] = 0.0;
    if (!live_.empty()) clear_live(live_.data(), i);
    if (!(std::fabs(u_[i]) <= s_.max_abs)) diverged("a weight", u_[i]);
  }
  n_touched_ = 0;
  D_ = 0.0;
  p_t_ = 1.0;
  invalidate();  // the next episode gathers its rows and sums afresh
}

double TdLearner::run_episode(Episode& ep, std::span<const double> x0, double epsilon, Rng& explore) {
  p_.reset(ep, x0);
  if (ep.terminated) return 0.0;
  const double gamma = s_.gamma, alpha = s_.alpha;
  const bool dutch = algo_ == TdAlgorithm::true_online_sarsa;
  // True online on a dense coder defers each step's correction -alpha (Q - Q_old) x to the next
  // step's visit (nothing reads w in between but a rebase, which applies it first).
  const bool fuse = dutch && !coder_.hashed();
  Pending pend{};
  bool pending = false;
  auto flush = [&] {
    if (pending) shift(pend.f, pend.sp, pend.action, pend.du);
    pending = false;
  };
  double ret = 0.0, q_old = 0.0;
  D_ = 0.0;
  p_t_ = 1.0;
  coder_.state_part(ep.x, sp_.data());
  Choice c = select(epsilon, explore);
  std::swap(f_, f_next_);
  std::size_t a = c.action;
  for (;;) {
    // Q(S, A) and its trace: replacing/accumulating, or dutch z += (1 - alpha beta z.x) x (p already
    // holds this step's decay, so alpha beta z_old.x = p * sum_b). A visit leaves w unchanged.
    // The rows are S's (refreshed when A was selected).
    double q;
    if (fuse) {
      // z.x from the running b sum of A, so Q(S, A) is read in the visit's pass.
      const double db = alpha * (1.0 - p_t_ * sb_[a]) / p_t_;
      q = pending ? dutch_visit(pend, f_.data(), a, db) : visit_impl<true, false>(f_.data(), a, db, true);
      pending = false;
    } else if (dutch) {
      double sum_b = 0.0;
      q = read(f_.data(), a, sum_b);
      write(f_.data(), a, alpha * (1.0 - p_t_ * sum_b) / p_t_, true);
    } else {
      q = read_write(f_.data(), a, alpha / p_t_, s_.accumulating);
    }
    const StepOutcome out = p_.step(ep, a);
    ++stats_.steps;
    ret += out.reward;
    double delta = out.reward - q;
    bool end = false, have_next = false;
    c.q = 0.0;
    c.greedy = true;
    if (out.terminated) {
      end = true;
    } else if (out.absorbed) {
      // Every remaining step of the horizon pays the penalty: learned as the final reward.
      const int m = p_.horizon() - ep.t;
      const double pen = p_.out_of_bounds_penalty();
      double tail = 0.0, g = 1.0;
      for (int k = 0; k < m; ++k) {
        g *= gamma;
        tail += g * pen;
      }
      delta += tail;
      ret += m * pen;
      end = true;
    } else {
      std::swap(sp_, sp_prev_);  // sp_prev_: S (for the dutch correction below), sp_: S'
      coder_.state_part(ep.x, sp_.data());
      have_next = true;
      c = select(epsilon, explore);
      delta += gamma * c.target;  // also at the horizon (time is not in the state)
      end = out.truncated;
    }
    if (!(std::fabs(delta) <= s_.max_abs)) diverged("the TD error", delta);
    if (dutch) {
      // w += alpha (delta + Q - Q_old) z - alpha (Q - Q_old) x, after Q(S', A') was read with the old w.
      const double du = alpha * (q - q_old);
      const std::uint64_t* const sp_s = have_next ? sp_prev_.data() : sp_.data();
      if (fuse && !end) {
        pend = Pending{f_.data(), sp_s, a, du};  // f_ and sp_prev_ stay untouched until then
        pending = true;
      } else {
        shift(f_.data(), sp_s, a, du);
      }
      D_ += (delta + q - q_old) * p_t_;
      q_old = c.q;
    } else {
      D_ += delta * p_t_;
    }
    if (end) break;
    if (algo_ == TdAlgorithm::q_lambda && !c.greedy) {
      cut();  // Watkins: an exploratory action cuts every trace
    } else {
      p_t_ *= beta_;
      if (p_t_ < rebase_below) {
        flush();
        rebase();
      }
    }
    a = c.action;
    std::swap(f_, f_next_);
  }
  fold();
  return ret;
}

}  // namespace mdp::rl
