// Sarsa(lambda), exact lazy traces (see sarsa.hpp for the derivation).
#include "mdp/plugins/rl/sarsa.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "block_sum.hpp"
#include "mdp/error.hpp"

namespace mdp::rl {
namespace {
// Rebase when p drops below this: bounds the cancellation in u = w - b D to about 10 bits.
constexpr double rebase_below = 1.0 / 1024.0;
}  // namespace

SarsaLearner::SarsaLearner(const Problem& problem, TileCoder coder, const SarsaSettings& settings)
    : p_(problem),
      coder_(std::move(coder)),
      s_(settings),
      beta_(settings.gamma * settings.lambda),
      u_(coder_.size(), settings.init),
      b_(coder_.size(), 0.0),
      sp_(coder_.tilings()),
      f_(coder_.tilings()),
      f_next_(coder_.tilings()),
      qa_((coder_.actions() + 7) / 8 * 8),
      cached_sp_(coder_.tilings()),
      stride_((coder_.actions() + 7) / 8 * 8),
      cu_(coder_.tilings() * stride_, 0.0),
      cb_(coder_.tilings() * stride_, 0.0),
      su_(stride_, 0.0),
      sb_(stride_, 0.0) {
  if (coder_.actions() != problem.actions().size()) throw Error("tile coder and problem disagree on the action count");
  if (coder_.actions() > 65535) throw Error("sarsa-lambda: at most 65535 actions");
  const std::size_t A = coder_.actions();
  for (std::size_t a = 0; a < A; ++a) {
    share_begin_.push_back(static_cast<std::uint32_t>(share_.size()));
    for (std::size_t t = 0; t < coder_.tilings(); ++t) {
      if (coder_.tiling_hashed(t)) continue;
      const std::uint64_t* off = coder_.action_offsets(t);
      for (std::size_t b = 0; b < A; ++b)
        if (b != a && off[b] == off[a])
          share_.push_back(Share{static_cast<std::uint32_t>(t * stride_ + a),
                                 static_cast<std::uint32_t>(t * stride_ + b), static_cast<std::uint32_t>(b)});
    }
  }
  share_begin_.push_back(static_cast<std::uint32_t>(share_.size()));
  invalidate();
  if (!(s_.alpha > 0) || !std::isfinite(s_.alpha)) throw Error("sarsa: alpha must be positive");
  // Features with a live trace are distinct, so at most size(); and at most tilings per step.
  const auto per_episode = static_cast<std::uint64_t>(problem.horizon() + 1) * coder_.tilings();
  // One spare slot: a visit stores every feature at touched_[n_touched_] and counts only new ones.
  touched_.resize(static_cast<std::size_t>(std::min<std::uint64_t>(coder_.size(), per_episode)) + 1);
}

void SarsaLearner::set_weights(std::span<const double> w) {
  if (w.size() != u_.size()) throw Error("sarsa: weight vector of the wrong size");
  std::copy(w.begin(), w.end(), u_.begin());
  invalidate();
}

void SarsaLearner::invalidate() noexcept {
  std::fill(cached_sp_.begin(), cached_sp_.end(), ~std::uint64_t{0});
  sums_valid_ = false;
}

void SarsaLearner::values(std::span<const double> x, std::span<double> q) const {
  std::vector<std::uint64_t> sp(coder_.tilings());
  coder_.state_part(x, sp.data());
  action_values(coder_, sp.data(), u_.data(), q.data());
}

void SarsaLearner::diverged(const char* what, double v) const {
  throw NumericError(fmt::format(
      "sarsa-lambda diverged: {} reached {} after {} steps (bound {:g}); lower alpha (now {:g} per weight) or lambda. "
      "No weights were written from this run after its last checkpoint.",
      what, v, stats_.steps, s_.max_abs, s_.alpha));
}

double SarsaLearner::read(const TileCoder::Index* f, std::size_t a) const noexcept {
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
  return su + D_ * sb;
}

template <bool Read, bool Hashed>
double SarsaLearner::visit_impl(const TileCoder::Index* f, std::size_t a) noexcept {
  // Locals, so the compiler need not reload members after each store.
  const double c = alpha_over_p_, D = D_;  // c = alpha * (trace 1) / p
  const bool acc = s_.accumulating;
  const std::size_t S = stride_, n = coder_.tilings();
  double* const u = u_.data();
  double* const b = b_.data();
  double* const cu = cu_.data();
  double* const cb = cb_.data();
  double* const csu = su_.data();
  double* const csb = sb_.data();
  TileCoder::Index* const touched = touched_.data();
  std::size_t nt = n_touched_;
  double su = 0.0, sb = 0.0;
  double dsu = 0.0, dsb = 0.0;  // changes of a's own running sums, added once at the end
  for (std::size_t t = 0; t < n; ++t) {
    const auto i = f[t];
    const bool cached = !Hashed || !coder_.tiling_hashed(t);  // dense rows are the current state's
    const std::size_t k = t * S + a;
    const double bi = cached ? cb[k] : b[i];
    const double ui = cached ? cu[k] : u[i];
    if constexpr (Read) {
      su += ui;
      sb += bi;
    }
    const double w = ui + bi * D;
    // A new trace (b was 0) joins the list; branch-free, since whether it is new is unpredictable.
    // Capacity: at most min(weights, tilings x horizon) distinct features, plus the spare slot.
    touched[nt] = i;
    nt += bi == 0.0;
    const double nb = acc ? bi + c : c;
    const double nu = w - nb * D;
    b[i] = nb;
    u[i] = nu;
    if (cached) {
      cu[k] = nu;
      cb[k] = nb;
      dsu += nu - ui;
      dsb += nb - bi;
    }
  }
  csu[a] += dsu;
  csb[a] += dsb;
  // Other actions' copies of the cells just written (actions sharing a cell in some tiling).
  for (std::uint32_t j = share_begin_[a], e = share_begin_[a + 1]; j < e; ++j) {
    const Share& sh = share_[j];
    const double nu = cu[sh.src], nb = cb[sh.src];
    csu[sh.action] += nu - cu[sh.dst];
    csb[sh.action] += nb - cb[sh.dst];
    cu[sh.dst] = nu;
    cb[sh.dst] = nb;
  }
  n_touched_ = nt;
  return su + D * sb;
}

void SarsaLearner::visit(const TileCoder::Index* f, std::size_t a) noexcept {
  if (coder_.hashed())
    visit_impl<false, true>(f, a);
  else
    visit_impl<false, false>(f, a);
}

double SarsaLearner::read_visit(const TileCoder::Index* f, std::size_t a) noexcept {
  // Hashed tilings may share a cell within f: then read everything before writing anything.
  // Dense tilings never share a cell, so each is read and rewritten in one pass.
  if (coder_.hashed()) {
    const double q = read(f, a);
    visit_impl<false, true>(f, a);
    return q;
  }
  return visit_impl<true, false>(f, a);
}

void SarsaLearner::refresh(const std::uint64_t* sp) noexcept {
  detail::refresh_rows(
      {coder_, u_.data(), b_.data(), stride_, cached_sp_.data(), cu_.data(), cb_.data(), su_.data(), sb_.data()}, sp,
      sums_valid_, since_exact_, stats_.regathers);
}

std::size_t SarsaLearner::select(const std::uint64_t* sp, double epsilon, Rng& rng, double& q_out) noexcept {
  const std::size_t A = coder_.actions(), S = stride_;
  refresh(sp);
  const double* const su = su_.data();
  const double* const sb = sb_.data();
  const double D = D_;
  std::size_t arg = 0;
  if (epsilon > 0.0 && rng.uniform() < epsilon) {
    arg = static_cast<std::size_t>(rng.below(A));
    q_out = su[arg] + D * sb[arg];
  } else {
    ++stats_.greedy;
    double* const qa = qa_.data();
    for (std::size_t a = 0; a < S; ++a) qa[a] = su[a] + D * sb[a];  // Q(s, a)
    const double best = detail::max_value(qa, A);
    // Uniformly random tie-breaking among the actions within rounding noise of the best (ties are
    // common while weights are still 0; the lazy representation's rounding must not decide).
    const double floor = best - tie_tolerance * (1.0 + std::fabs(best));
    std::size_t ties = 0;
    arg = detail::count_at_least(qa, A, floor, ties);  // the only one when ties == 1
    if (ties > 1) {
      auto k = rng.below(ties);
      for (std::size_t a = 0; a < A; ++a)
        if (qa[a] >= floor && k-- == 0) {
          arg = a;
          break;
        }
    }
    q_out = qa[arg];
  }
  coder_.features(sp, arg, f_next_.data());
  return arg;
}

void SarsaLearner::rebase() {
  ++stats_.rebases;
  const double p = p_t_;
  std::size_t keep = 0;
  for (std::size_t k = 0; k < n_touched_; ++k) {
    const auto i = touched_[k];
    u_[i] += b_[i] * D_;
    b_[i] *= p;
    if (b_[i] != 0.0) touched_[keep++] = i;
  }
  n_touched_ = keep;
  // The cached blocks hold copies of (u, b): apply the same operations, so they stay bit-identical
  // (cells without a trace have b = 0 and are unchanged).
  for (std::size_t k = 0; k < cu_.size(); ++k) {
    cu_[k] += cb_[k] * D_;
    cb_[k] *= p;
  }
  // Fresh exact sums of the rebased rows (this also discards the drift of the running sums).
  if (sums_valid_) {
    detail::block_sums(cu_.data(), cb_.data(), coder_.tilings(), stride_, su_.data(), sb_.data());
    since_exact_ = 0;
  }
  D_ = 0.0;
  p_t_ = 1.0;
}

void SarsaLearner::fold() {
  for (std::size_t k = 0; k < n_touched_; ++k) {
    const auto i = touched_[k];
    u_[i] += b_[i] * D_;
    b_[i] = 0.0;
    if (!(std::fabs(u_[i]) <= s_.max_abs)) diverged("a weight", u_[i]);
  }
  n_touched_ = 0;
  D_ = 0.0;
  p_t_ = 1.0;
  invalidate();
}

double SarsaLearner::run_episode(Episode& ep, std::span<const double> x0, double epsilon, Rng& explore) {
  p_.reset(ep, x0);
  if (ep.terminated) return 0.0;
  const double gamma = s_.gamma;
  double ret = 0.0;
  D_ = 0.0;
  p_t_ = 1.0;
  alpha_over_p_ = s_.alpha;
  coder_.state_part(ep.x, sp_.data());
  double q_next = 0.0;
  std::size_t a = select(sp_.data(), epsilon, explore, q_next);
  std::swap(f_, f_next_);
  for (;;) {
    const double q = read_visit(f_.data(), a);
    const StepOutcome out = p_.step(ep, a);
    ++stats_.steps;
    ret += out.reward;
    double delta = out.reward - q;
    bool end = false;
    if (out.terminated) {
      end = true;
    } else if (out.absorbed) {
      // Absorbing: every remaining step of the horizon pays the penalty; learn it as the final reward.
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
      coder_.state_part(ep.x, sp_.data());
      a = select(sp_.data(), epsilon, explore, q_next);
      delta += gamma * q_next;  // bootstrap, also at the horizon (time is not in the state)
      end = out.truncated;
    }
    if (!(std::fabs(delta) <= s_.max_abs)) diverged("the TD error", delta);
    D_ += delta * p_t_;
    if (end) break;
    p_t_ *= beta_;
    if (p_t_ < rebase_below) rebase();
    alpha_over_p_ = s_.alpha / p_t_;
    std::swap(f_, f_next_);
  }
  fold();
  return ret;
}

}  // namespace mdp::rl
