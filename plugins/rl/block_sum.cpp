#include "block_sum.hpp"

#include <cstring>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace mdp::rl::detail {
namespace {

// W doubles as one value (GCC/Clang vector extension). Element-wise adds only: no reassociation,
// no fused multiply-add, so every width adds the same numbers in the same order.
template <int W>
struct Vec {
  typedef double type __attribute__((vector_size(W * 8)));
};

// Column sums of one or two matrices, 8 columns at a time in 8 / W registers per matrix.
template <int W, bool Two>
__attribute__((always_inline)) inline void sums(const double* cu, const double* cb, std::size_t n, std::size_t S,
                                                double* qa, double* qb) noexcept {
  using V = typename Vec<W>::type;
  constexpr int K = 8 / W;
  for (std::size_t a0 = 0; a0 < S; a0 += 8) {
    V su[K], sb[K];
    for (int k = 0; k < K; ++k) su[k] = sb[k] = V{};
    const double* u = cu + a0;
    const double* b = Two ? cb + a0 : nullptr;
    for (std::size_t t = 0; t < n; ++t, u += S) {
      for (int k = 0; k < K; ++k) {
        V x;
        std::memcpy(&x, u + k * W, sizeof x);
        su[k] += x;
      }
      if constexpr (Two) {
        for (int k = 0; k < K; ++k) {
          V y;
          std::memcpy(&y, b + k * W, sizeof y);
          sb[k] += y;
        }
        b += S;
      }
    }
    for (int k = 0; k < K; ++k) {
      std::memcpy(qa + a0 + k * W, &su[k], sizeof su[k]);
      if constexpr (Two) std::memcpy(qb + a0 + k * W, &sb[k], sizeof sb[k]);
    }
  }
}

// Run-time dispatch is left out of sanitizer builds (their runtimes dislike early CPU probing).
#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(undefined_behavior_sanitizer)
#define MDP_RL_BASELINE_ONLY 1
#endif
#endif
#if !defined(__x86_64__) || defined(__SANITIZE_ADDRESS__) || !(defined(__GNUC__) || defined(__clang__))
#define MDP_RL_BASELINE_ONLY 1
#endif

using Fn = void (*)(const double*, const double*, std::size_t, std::size_t, double*, double*) noexcept;

template <bool Two>
void base(const double* cu, const double* cb, std::size_t n, std::size_t S, double* qa, double* qb) noexcept {
  sums<2, Two>(cu, cb, n, S, qa, qb);
}

#ifndef MDP_RL_BASELINE_ONLY
template <bool Two>
__attribute__((target("avx2"))) void avx2(const double* cu, const double* cb, std::size_t n, std::size_t S, double* qa,
                                          double* qb) noexcept {
  sums<4, Two>(cu, cb, n, S, qa, qb);
}
template <bool Two>
__attribute__((target("avx512f"))) void avx512(const double* cu, const double* cb, std::size_t n, std::size_t S,
                                               double* qa, double* qb) noexcept {
  sums<8, Two>(cu, cb, n, S, qa, qb);
}
#endif

template <bool Two>
Fn pick() noexcept {
#ifndef MDP_RL_BASELINE_ONLY
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f")) return &avx512<Two>;
  if (__builtin_cpu_supports("avx2")) return &avx2<Two>;
#endif
  return &base<Two>;
}

using RowFn = void (*)(const double*, const double*, const std::uint64_t*, std::size_t, double*, double*, double*,
                       double*) noexcept;

inline void row_scalar(const double* ub, const double* bb, const std::uint64_t* off, std::size_t a, std::size_t n,
                       double* cu, double* cb, double* su, double* sb) noexcept {
  for (; a < n; ++a) {
    const double nu = ub[off[a]], nb = bb[off[a]];
    su[a] += nu - cu[a];
    sb[a] += nb - cb[a];
    cu[a] = nu;
    cb[a] = nb;
  }
}

void row_base(const double* ub, const double* bb, const std::uint64_t* off, std::size_t n, double* cu, double* cb,
              double* su, double* sb) noexcept {
  row_scalar(ub, bb, off, 0, n, cu, cb, su, sb);
}

#ifndef MDP_RL_BASELINE_ONLY
__attribute__((target("avx2"))) void row_avx2(const double* ub, const double* bb, const std::uint64_t* off,
                                              std::size_t n, double* cu, double* cb, double* su, double* sb) noexcept {
  std::size_t a = 0;
  for (; a + 4 <= n; a += 4) {
    const __m256i idx = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(off + a));
    const __m256d nu = _mm256_i64gather_pd(ub, idx, 8);
    const __m256d nb = _mm256_i64gather_pd(bb, idx, 8);
    const __m256d ou = _mm256_loadu_pd(cu + a), ob = _mm256_loadu_pd(cb + a);
    _mm256_storeu_pd(su + a, _mm256_add_pd(_mm256_loadu_pd(su + a), _mm256_sub_pd(nu, ou)));
    _mm256_storeu_pd(sb + a, _mm256_add_pd(_mm256_loadu_pd(sb + a), _mm256_sub_pd(nb, ob)));
    _mm256_storeu_pd(cu + a, nu);
    _mm256_storeu_pd(cb + a, nb);
  }
  row_scalar(ub, bb, off, a, n, cu, cb, su, sb);
}
#endif

RowFn pick_row() noexcept {
#ifndef MDP_RL_BASELINE_ONLY
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx2")) return &row_avx2;
#endif
  return &row_base;
}

}  // namespace

void regather_row(const double* ub, const double* bb, const std::uint64_t* off, std::size_t n, double* cu, double* cb,
                  double* su, double* sb) noexcept {
  static const RowFn f = pick_row();
  f(ub, bb, off, n, cu, cb, su, sb);
}

void refresh_rows(const Rows& r, const std::uint64_t* sp, bool& sums_valid, unsigned& since_exact,
                  long& regathers) noexcept {
  constexpr unsigned exact_every = 256;
  const TileCoder& coder = r.coder;
  const std::size_t A = coder.actions(), n = coder.tilings(), S = r.stride;
  double* const su = r.su;
  double* const sb = r.sb;
  const double* const u = r.u;
  const double* const b = r.b;
  std::uint64_t* const csp = r.cached_sp;
  if (!sums_valid) {
    for (std::size_t t = 0; t < n; ++t) {
      double* cu = r.cu + t * S;
      double* cb = r.cb + t * S;
      if (coder.tiling_hashed(t)) {
        for (std::size_t a = 0; a < A; ++a) {
          const auto i = coder.feature(t, sp[t], a);
          cu[a] = u[i];
          cb[a] = b[i];
        }
        continue;
      }
      ++regathers;
      csp[t] = sp[t];
      const double* ub = u + sp[t];
      const double* bb = b + sp[t];
      const std::uint64_t* off = coder.action_offsets(t);
      for (std::size_t a = 0; a < A; ++a) {
        cu[a] = ub[off[a]];
        cb[a] = bb[off[a]];
      }
    }
    block_sums(r.cu, r.cb, n, S, su, sb);
    sums_valid = true;
    since_exact = 0;
    return;
  }
  const bool any_hashed = coder.hashed();
  for (std::size_t t = 0; t < n; ++t) {
    if (!any_hashed && csp[t] == sp[t]) continue;  // the common case: this tiling's row is current
    double* cu = r.cu + t * S;
    double* cb = r.cb + t * S;
    if (any_hashed && coder.tiling_hashed(t)) {
      for (std::size_t a = 0; a < A; ++a) {
        const auto i = coder.feature(t, sp[t], a);
        const double nu = u[i], nb = b[i];
        su[a] += nu - cu[a];
        sb[a] += nb - cb[a];
        cu[a] = nu;
        cb[a] = nb;
      }
    } else if (csp[t] != sp[t]) {
      ++regathers;
      csp[t] = sp[t];
      regather_row(u + sp[t], b + sp[t], coder.action_offsets(t), A, cu, cb, su, sb);
    }
  }
  if (++since_exact >= exact_every) {
    block_sums(r.cu, r.cb, n, S, su, sb);
    since_exact = 0;
  }
}

void block_sums(const double* cu, const double* cb, std::size_t tilings, std::size_t stride, double* qa,
                double* qb) noexcept {
  static const Fn f = pick<true>();  // chosen once; immutable afterwards
  f(cu, cb, tilings, stride, qa, qb);
}

void block_sums(const double* cu, std::size_t tilings, std::size_t stride, double* qa) noexcept {
  static const Fn f = pick<false>();
  f(cu, nullptr, tilings, stride, qa, nullptr);
}

}  // namespace mdp::rl::detail
