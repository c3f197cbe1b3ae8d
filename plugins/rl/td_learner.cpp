// Q(lambda), Expected Sarsa(lambda), True Online Sarsa(lambda) (and plain Sarsa(lambda), for tests) on
// the exact lazy trace representation; see td_learner.hpp for the updates.
#include "mdp/plugins/rl/td_learner.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <fmt/format.h>

#include "mdp/error.hpp"
#include "mdp/plugins/rl/q_function.hpp"

namespace mdp::rl {
namespace {
// Rebase when p drops below this: bounds the cancellation in u = w - b D to about 10 bits (as sarsa).
constexpr double rebase_below = 1.0 / 1024.0;

// Column sums of two row-major n x S matrices (S a multiple of 8), in row order: vertical adds
// only, so every vector width gives the same bits. Built for AVX-512, AVX2 and baseline x86-64.
template <int W>
__attribute__((always_inline)) inline void column_sums_w(const double* cu, const double* cb, std::size_t n,
                                                         std::size_t S, double* qa, double* qb) noexcept {
  typedef double V __attribute__((vector_size(W * 8)));
  constexpr int K = 8 / W;
  for (std::size_t a0 = 0; a0 < S; a0 += 8) {
    V su[K], sb[K];
    for (int k = 0; k < K; ++k) su[k] = sb[k] = V{};
    for (std::size_t t = 0; t < n; ++t) {
      for (int k = 0; k < K; ++k) {
        V x, y;
        std::memcpy(&x, cu + t * S + a0 + k * W, sizeof x);
        std::memcpy(&y, cb + t * S + a0 + k * W, sizeof y);
        su[k] += x;
        sb[k] += y;
      }
    }
    for (int k = 0; k < K; ++k) {
      std::memcpy(qa + a0 + k * W, &su[k], sizeof su[k]);
      std::memcpy(qb + a0 + k * W, &sb[k], sizeof sb[k]);
    }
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

using SumFn = void (*)(const double*, const double*, std::size_t, std::size_t, double*, double*) noexcept;
void sums_base(const double* cu, const double* cb, std::size_t n, std::size_t S, double* qa, double* qb) noexcept {
  column_sums_w<2>(cu, cb, n, S, qa, qb);
}
#ifndef MDP_TD_BASELINE_ONLY
__attribute__((target("avx2"))) void sums_avx2(const double* cu, const double* cb, std::size_t n, std::size_t S,
                                                double* qa, double* qb) noexcept {
  column_sums_w<4>(cu, cb, n, S, qa, qb);
}
__attribute__((target("avx512f"))) void sums_avx512(const double* cu, const double* cb, std::size_t n, std::size_t S,
                                                     double* qa, double* qb) noexcept {
  column_sums_w<8>(cu, cb, n, S, qa, qb);
}
#endif

SumFn pick_sums() noexcept {
#ifndef MDP_TD_BASELINE_ONLY
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f")) return sums_avx512;
  if (__builtin_cpu_supports("avx2")) return sums_avx2;
#endif
  return sums_base;
}

void column_sums(const double* cu, const double* cb, std::size_t n, std::size_t S, double* qa, double* qb) noexcept {
  static const SumFn fn = pick_sums();
  fn(cu, cb, n, S, qa, qb);
}
}  // namespace

std::string_view algorithm_name(TdAlgorithm a) noexcept {
  switch (a) {
    case TdAlgorithm::sarsa: return "sarsa-lambda";
    case TdAlgorithm::q_lambda: return "q-lambda";
    case TdAlgorithm::expected_sarsa: return "expected-sarsa";
    case TdAlgorithm::true_online_sarsa: return "true-online-sarsa";
  }
  return "?";
}

TdLearner::TdLearner(const Problem& problem, TileCoder coder, const SarsaSettings& settings, TdAlgorithm algorithm)
    : p_(problem), coder_(std::move(coder)), s_(settings), algo_(algorithm),
      needs_all_(algorithm == TdAlgorithm::q_lambda || algorithm == TdAlgorithm::expected_sarsa),
      beta_(settings.gamma * settings.lambda), u_(coder_.size(), settings.init), b_(coder_.size(), 0.0),
      live_(coder_.size(), 0), sp_(coder_.tilings()), sp_prev_(coder_.tilings()), f_(coder_.tilings()), f_next_(coder_.tilings()),
      stride_((coder_.actions() + 7) / 8 * 8), qa_(stride_), qb_(stride_), qv_(stride_),
      cached_sp_(coder_.tilings()), cu_(coder_.tilings() * stride_, 0.0), cb_(coder_.tilings() * stride_, 0.0) {
  const std::string_view name = algorithm_name(algo_);
  if (coder_.actions() != problem.actions().size()) throw Error("tile coder and problem disagree on the action count");
  if (coder_.actions() > 65535) throw Error(fmt::format("{}: at most 65535 actions", name));
  if (!(s_.alpha > 0) || !std::isfinite(s_.alpha)) throw Error(fmt::format("{}: alpha must be positive", name));
  if (algo_ == TdAlgorithm::true_online_sarsa) s_.accumulating = false;
  const std::size_t A = coder_.actions();
  for (std::size_t t = 0; t < coder_.tilings(); ++t) {
    const std::uint64_t* off = coder_.action_offsets(t);
    for (std::size_t a = 0; a < A; ++a) {
      same_begin_.push_back(static_cast<std::uint32_t>(same_.size()));
      for (std::size_t c = 0; c < A; ++c)
        if (off[c] == off[a]) same_.push_back(static_cast<std::uint16_t>(c));
    }
  }
  same_begin_.push_back(static_cast<std::uint32_t>(same_.size()));
  // Live traces are distinct features, at most tilings per step of an episode.
  const auto per_episode = static_cast<std::uint64_t>(problem.horizon() + 1) * coder_.tilings();
  touched_.resize(static_cast<std::size_t>(std::min<std::uint64_t>(coder_.size(), per_episode)));
  invalidate();
}

void TdLearner::set_weights(std::span<const double> w) {
  if (w.size() != u_.size()) throw Error(fmt::format("{}: weight vector of the wrong size", algorithm_name(algo_)));
  std::copy(w.begin(), w.end(), u_.begin());
  invalidate();
}

void TdLearner::invalidate() noexcept { std::fill(cached_sp_.begin(), cached_sp_.end(), ~std::uint64_t{0}); }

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

double TdLearner::read(const TileCoder::Index* f, const std::uint64_t* sp, std::size_t a, double& sum_b) const noexcept {
  double su = 0.0, sb = 0.0;
  for (std::size_t t = 0; t < coder_.tilings(); ++t) {
    if (cached_sp_[t] == sp[t] && !coder_.tiling_hashed(t)) {  // from the (L1-resident) block copy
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

void TdLearner::cache_store(std::size_t t, std::size_t a, double u, double b) noexcept {
  const std::size_t A = coder_.actions();
  for (std::uint32_t j = same_begin_[t * A + a], e = same_begin_[t * A + a + 1]; j < e; ++j) {
    cu_[t * stride_ + same_[j]] = u;
    cb_[t * stride_ + same_[j]] = b;
  }
}

void TdLearner::write(const TileCoder::Index* f, const std::uint64_t* sp, std::size_t a, double db, bool add) noexcept {
  const double D = D_;
  std::size_t nt = n_touched_;
  // Sequential read-modify-write on u_, b_: a hashed cell listed twice in f gets both updates.
  for (std::size_t t = 0; t < coder_.tilings(); ++t) {
    const auto i = f[t];
    const double bi = b_[i], ui = u_[i];
    const double w = ui + bi * D;
    const double nb = add ? bi + db : db;
    const double nu = w - nb * D;
    if (!live_[i] && nb != 0.0) {
      live_[i] = 1;
      touched_[nt++] = i;
    }
    u_[i] = nu;
    b_[i] = nb;
    if (cached_sp_[t] == sp[t] && !coder_.tiling_hashed(t)) cache_store(t, a, nu, nb);
  }
  n_touched_ = nt;
}

void TdLearner::shift(const TileCoder::Index* f, const std::uint64_t* sp, std::size_t a, double du) noexcept {
  for (std::size_t t = 0; t < coder_.tilings(); ++t) {
    const auto i = f[t];
    u_[i] -= du;
    if (cached_sp_[t] == sp[t] && !coder_.tiling_hashed(t)) cache_store(t, a, u_[i], b_[i]);
  }
}

void TdLearner::all_values() noexcept {
  ++stats_.greedy;
  const std::size_t A = coder_.actions(), n = coder_.tilings(), S = stride_;
  for (std::size_t t = 0; t < n; ++t) {
    double* cu = cu_.data() + t * S;
    double* cb = cb_.data() + t * S;
    if (coder_.tiling_hashed(t)) {
      for (std::size_t a = 0; a < A; ++a) {
        const auto i = coder_.feature(t, sp_[t], a);
        cu[a] = u_[i];
        cb[a] = b_[i];
      }
    } else if (cached_sp_[t] != sp_[t]) {
      ++stats_.regathers;
      cached_sp_[t] = sp_[t];
      const double* ub = u_.data() + sp_[t];
      const double* bb = b_.data() + sp_[t];
      const std::uint64_t* off = coder_.action_offsets(t);
      for (std::size_t a = 0; a < A; ++a) {
        cu[a] = ub[off[a]];
        cb[a] = bb[off[a]];
      }
    }
  }
  // Column sums in tiling order (element-wise across actions, vectorised without reassociation).
  double* qa = qa_.data();
  double* qb = qb_.data();
  column_sums(cu_.data(), cb_.data(), n, S, qa, qb);
  const double D = D_;
  for (std::size_t a = 0; a < A; ++a) qv_[a] = qa[a] + D * qb[a];
}

TdLearner::Choice TdLearner::select(double epsilon, Rng& rng) noexcept {
  const std::size_t A = coder_.actions();
  double best = 0.0, floor = 0.0;
  auto greedy_set = [&] {
    best = qv_[0];
    for (std::size_t a = 1; a < A; ++a) best = qv_[a] > best ? qv_[a] : best;
    floor = best - tie_tolerance * (1.0 + std::fabs(best));
  };
  if (needs_all_) {
    all_values();
    greedy_set();
  }
  Choice c{};
  if (epsilon > 0.0 && rng.uniform() < epsilon) {
    c.action = static_cast<std::size_t>(rng.below(A));
    coder_.features(sp_.data(), c.action, f_next_.data());
    if (needs_all_) {
      c.q = qv_[c.action];
      c.greedy = c.q >= floor;
    } else {
      double sb;
      c.q = read(f_next_.data(), sp_.data(), c.action, sb);
      c.greedy = false;  // not used by these algorithms
    }
  } else {
    if (!needs_all_) {
      all_values();
      greedy_set();
    }
    std::size_t arg = A, ties = 0;
    for (std::size_t a = A; a-- > 0;)
      if (qv_[a] >= floor) {
        arg = a;  // the lowest tied index, after the loop
        ++ties;
      }
    if (ties > 1) {
      auto k = rng.below(ties);
      for (std::size_t a = arg; a < A; ++a)
        if (qv_[a] >= floor && k-- == 0) {
          arg = a;
          break;
        }
    }
    c.action = arg;
    c.q = qv_[arg];
    c.greedy = true;
    coder_.features(sp_.data(), arg, f_next_.data());
  }
  switch (algo_) {
    case TdAlgorithm::q_lambda:
      c.target = c.greedy ? c.q : best;  // A* = A' when A' ties for the maximum
      break;
    case TdAlgorithm::expected_sarsa: {
      double sum_g = 0.0, sum_all = 0.0;
      std::size_t n_g = 0;
      for (std::size_t a = 0; a < A; ++a) {
        sum_all += qv_[a];
        if (qv_[a] >= floor) {
          sum_g += qv_[a];
          ++n_g;
        }
      }
      const double mean_g = n_g == 1 ? sum_g : sum_g / static_cast<double>(n_g);
      c.target = epsilon > 0.0 ? (1.0 - epsilon) * mean_g + epsilon * (sum_all / static_cast<double>(A)) : mean_g;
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
    if (b_[i] != 0.0) touched_[keep++] = i;
    else live_[i] = 0;
  }
  n_touched_ = keep;
  // Same operations on the cached copies (cells without a trace have b = 0 and do not change).
  for (std::size_t k = 0; k < cu_.size(); ++k) {
    cu_[k] += cb_[k] * D;
    cb_[k] *= p;
  }
  D_ = 0.0;
  p_t_ = 1.0;
}

void TdLearner::fold() {
  const double D = D_;
  for (std::size_t k = 0; k < n_touched_; ++k) {
    const auto i = touched_[k];
    u_[i] += b_[i] * D;
    b_[i] = 0.0;
    live_[i] = 0;
    if (!(std::fabs(u_[i]) <= s_.max_abs)) diverged("a weight", u_[i]);
  }
  for (std::size_t k = 0; k < cu_.size(); ++k) {
    cu_[k] += cb_[k] * D;
    cb_[k] = 0.0;
  }
  n_touched_ = 0;
  D_ = 0.0;
  p_t_ = 1.0;
}

double TdLearner::run_episode(Episode& ep, std::span<const double> x0, double epsilon, Rng& explore) {
  p_.reset(ep, x0);
  if (ep.terminated) return 0.0;
  const double gamma = s_.gamma, alpha = s_.alpha;
  const bool dutch = algo_ == TdAlgorithm::true_online_sarsa;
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
    double sum_b = 0.0;
    const double q = read(f_.data(), sp_.data(), a, sum_b);
    if (dutch) write(f_.data(), sp_.data(), a, alpha * (1.0 - p_t_ * sum_b) / p_t_, true);
    else write(f_.data(), sp_.data(), a, alpha / p_t_, s_.accumulating);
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
      shift(f_.data(), have_next ? sp_prev_.data() : sp_.data(), a, alpha * (q - q_old));
      D_ += (delta + q - q_old) * p_t_;
      q_old = c.q;
    } else {
      D_ += delta * p_t_;
    }
    if (end) break;
    if (algo_ == TdAlgorithm::q_lambda && !c.greedy) {
      fold();  // Watkins: an exploratory action cuts every trace
    } else {
      p_t_ *= beta_;
      if (p_t_ < rebase_below) rebase();
    }
    a = c.action;
    std::swap(f_, f_next_);
  }
  fold();
  return ret;
}

}  // namespace mdp::rl
