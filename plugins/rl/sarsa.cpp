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
    : p_(problem), coder_(std::move(coder)), s_(settings), beta_(settings.gamma * settings.lambda),
      u_(coder_.size(), settings.init), b_(coder_.size(), 0.0), sp_(coder_.tilings()), f_(coder_.tilings()),
      f_next_(coder_.tilings()), qa_((coder_.actions() + 7) / 8 * 8), qb_((coder_.actions() + 7) / 8 * 8), cached_sp_(coder_.tilings()),
      stride_((coder_.actions() + 7) / 8 * 8), cu_(coder_.tilings() * stride_, 0.0), cb_(coder_.tilings() * stride_, 0.0) {
  if (coder_.actions() != problem.actions().size()) throw Error("tile coder and problem disagree on the action count");
  if (coder_.actions() > 65535) throw Error("sarsa-lambda: at most 65535 actions");
  const std::size_t A = coder_.actions();
  for (std::size_t t = 0; t < coder_.tilings(); ++t) {
    const std::uint64_t* off = coder_.action_offsets(t);
    for (std::size_t a = 0; a < A; ++a) {
      same_begin_.push_back(static_cast<std::uint32_t>(same_.size()));
      for (std::size_t b = 0; b < A; ++b)
        if (off[b] == off[a]) same_.push_back(static_cast<std::uint16_t>(b));
    }
  }
  same_begin_.push_back(static_cast<std::uint32_t>(same_.size()));
  invalidate();
  if (!(s_.alpha > 0) || !std::isfinite(s_.alpha)) throw Error("sarsa: alpha must be positive");
  // Features with a live trace are distinct, so at most size(); and at most tilings per step.
  const auto per_episode = static_cast<std::uint64_t>(problem.horizon() + 1) * coder_.tilings();
  touched_.reserve(static_cast<std::size_t>(std::min<std::uint64_t>(coder_.size(), per_episode)));
}

void SarsaLearner::set_weights(std::span<const double> w) {
  if (w.size() != u_.size()) throw Error("sarsa: weight vector of the wrong size");
  std::copy(w.begin(), w.end(), u_.begin());
  invalidate();
}

void SarsaLearner::invalidate() noexcept { std::fill(cached_sp_.begin(), cached_sp_.end(), ~std::uint64_t{0}); }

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

double SarsaLearner::read(const TileCoder::Index* f) const noexcept {
  double su = 0.0, sb = 0.0;
  for (std::size_t t = 0; t < coder_.tilings(); ++t) {
    su += u_[f[t]];
    sb += b_[f[t]];
  }
  return su + D_ * sb;
}

void SarsaLearner::visit(const TileCoder::Index* f, std::size_t a) noexcept {
  const double c = alpha_over_p_;  // alpha * (trace 1) / p
  const std::size_t A = coder_.actions();
  for (std::size_t t = 0; t < coder_.tilings(); ++t) {
    const auto i = f[t];
    const double bi = b_[i];
    const double w = u_[i] + bi * D_;
    if (bi == 0.0) touched_.push_back(i);
    const double nb = s_.accumulating ? bi + c : c;
    const double nu = w - nb * D_;
    b_[i] = nb;
    u_[i] = nu;
    if (cached_sp_[t] == sp_[t] && !coder_.tiling_hashed(t)) {  // the cell is in the cached block
      const std::size_t k = t * A + a;
      for (std::uint32_t j = same_begin_[k]; j < same_begin_[k + 1]; ++j) {
        cu_[t * stride_ + same_[j]] = nu;
        cb_[t * stride_ + same_[j]] = nb;
      }
    }
  }
}

std::size_t SarsaLearner::select(const std::uint64_t* sp, double epsilon, Rng& rng, double& q_out) noexcept {
  const std::size_t A = coder_.actions(), n = coder_.tilings();
  if (epsilon > 0.0 && rng.uniform() < epsilon) {
    const auto a = static_cast<std::size_t>(rng.below(A));
    coder_.features(sp, a, f_next_.data());
    q_out = read(f_next_.data());
    return a;
  }
  ++stats_.greedy;
  double* qa = qa_.data();
  double* qb = qb_.data();
  const std::size_t S = stride_;
  for (std::size_t t = 0; t < n; ++t) {
    double* cu = cu_.data() + t * S;
    double* cb = cb_.data() + t * S;
    if (coder_.tiling_hashed(t)) {
      for (std::size_t a = 0; a < A; ++a) {
        const auto i = coder_.feature(t, sp[t], a);
        cu[a] = u_[i];
        cb[a] = b_[i];
      }
    } else if (cached_sp_[t] != sp[t]) {
      ++stats_.regathers;
      cached_sp_[t] = sp[t];
      const double* ub = u_.data() + sp[t];
      const double* bb = b_.data() + sp[t];
      const std::uint64_t* off = coder_.action_offsets(t);
      for (std::size_t a = 0; a < A; ++a) {
        cu[a] = ub[off[a]];
        cb[a] = bb[off[a]];
      }
    }
  }
  // Sums over tilings in tiling order (as action_values does), vectorised across actions.
  detail::block_sums(cu_.data(), cb_.data(), n, S, qa, qb);
  // Greedy with uniformly random tie-breaking among the actions within rounding noise of the best
  // (ties are common while weights are still 0; the lazy representation's rounding must not decide).
  for (std::size_t a = 0; a < A; ++a) qa[a] += D_ * qb[a];  // qa now holds Q(s, a)
  double best = qa[0];
  for (std::size_t a = 1; a < A; ++a) best = std::max(best, qa[a]);
  const double floor = best - tie_tolerance * (1.0 + std::fabs(best));
  std::size_t arg = A, ties = 0;
  for (std::size_t a = 0; a < A; ++a)
    if (qa[a] >= floor) {
      if (ties++ == 0) arg = a;
    }
  if (ties > 1) {
    auto k = rng.below(ties);
    for (std::size_t a = arg; a < A; ++a)
      if (qa[a] >= floor && k-- == 0) {
        arg = a;
        break;
      }
  }
  coder_.features(sp, arg, f_next_.data());
  q_out = qa[arg];
  return arg;
}

void SarsaLearner::rebase() {
  ++stats_.rebases;
  const double p = p_t_;
  std::size_t keep = 0;
  for (std::size_t k = 0; k < touched_.size(); ++k) {
    const auto i = touched_[k];
    u_[i] += b_[i] * D_;
    b_[i] *= p;
    if (b_[i] != 0.0) touched_[keep++] = i;
  }
  touched_.resize(keep);
  // The cached blocks hold copies of (u, b): apply the same operations, so they stay bit-identical
  // (cells without a trace have b = 0 and are unchanged).
  for (std::size_t k = 0; k < cu_.size(); ++k) {
    cu_[k] += cb_[k] * D_;
    cb_[k] *= p;
  }
  D_ = 0.0;
  p_t_ = 1.0;
}

void SarsaLearner::fold() {
  for (const auto i : touched_) {
    u_[i] += b_[i] * D_;
    b_[i] = 0.0;
    if (!(std::fabs(u_[i]) <= s_.max_abs)) diverged("a weight", u_[i]);
  }
  touched_.clear();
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
    const double q = read(f_.data());
    visit(f_.data(), a);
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
