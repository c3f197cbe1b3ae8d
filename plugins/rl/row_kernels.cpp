// The row kernels (see row_kernels.hpp) and their one run-time dispatcher.
#include "row_kernels.hpp"

#include <cstring>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

// Run-time dispatch is left out of sanitizer builds (their runtimes dislike early CPU probing).
#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(undefined_behavior_sanitizer)
#define MDP_RL_BASELINE_ONLY 1
#endif
#endif
#if !defined(__x86_64__) || defined(__SANITIZE_ADDRESS__) || !(defined(__GNUC__) || defined(__clang__))
#define MDP_RL_BASELINE_ONLY 1
#endif

namespace mdp::rl::detail {
namespace {

// W doubles as one value (GCC/Clang vector extension). Element-wise operations only: no
// reassociation, no fused multiply-add, so every width computes the same bits.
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

// cu += cb * D, then cb *= p (a rebase) or cb = 0 (a cut).
template <int W, bool Cut>
__attribute__((always_inline)) inline void fold_rows(double* cu, double* cb, std::size_t n, double D,
                                                     double p) noexcept {
  using V = typename Vec<W>::type;
  const V d = V{} + D, q = V{} + p;
  for (std::size_t i = 0; i < n; i += W) {
    V x, y;
    std::memcpy(&x, cu + i, sizeof x);
    std::memcpy(&y, cb + i, sizeof y);
    x += y * d;
    y = Cut ? V{} : y * q;
    std::memcpy(cu + i, &x, sizeof x);
    std::memcpy(cb + i, &y, sizeof y);
  }
}

// q = su + D * sb over S values (a multiple of 8); returns max(q[0..n)) (exact in any order).
template <int W>
__attribute__((always_inline)) inline double values_max(const double* su, const double* sb, double D, std::size_t S,
                                                        std::size_t n, double* q) noexcept {
  using V = typename Vec<W>::type;
  const V d = V{} + D;
  V m = V{} + (su[0] + D * sb[0]);
  std::size_t a = 0;
  for (; a + W <= S; a += W) {
    V x, y;
    std::memcpy(&x, su + a, sizeof x);
    std::memcpy(&y, sb + a, sizeof y);
    x += d * y;
    std::memcpy(q + a, &x, sizeof x);
    if (a + W <= n) m = x > m ? x : m;
  }
  double best = m[0];
  for (int k = 1; k < W; ++k) best = m[k] > best ? m[k] : best;
  for (a = n / W * W; a < n; ++a) best = q[a] > best ? q[a] : best;
  return best;
}

inline void regather_scalar(const double* ub, const double* bb, const std::uint64_t* off, std::size_t a, std::size_t n,
                            double* cu, double* cb, double* su, double* sb) noexcept {
  for (; a < n; ++a) {
    const double nu = ub[off[a]], nb = bb[off[a]];
    su[a] += nu - cu[a];
    sb[a] += nb - cb[a];
    cu[a] = nu;
    cb[a] = nb;
  }
}

using SumsFn = void (*)(const double*, const double*, std::size_t, std::size_t, double*, double*) noexcept;
using FoldFn = void (*)(double*, double*, std::size_t, double, double) noexcept;
using RegatherFn = void (*)(const double*, const double*, const std::uint64_t*, std::size_t, double*, double*, double*,
                            double*) noexcept;

using ValuesMaxFn = double (*)(const double*, const double*, double, std::size_t, std::size_t, double*) noexcept;

struct Table {
  SumsFn sums2, sums1;
  FoldFn rebase, cut;
  RegatherFn regather;
  ValuesMaxFn values_max;
};

void regather_base(const double* ub, const double* bb, const std::uint64_t* off, std::size_t n, double* cu, double* cb,
                   double* su, double* sb) noexcept {
  regather_scalar(ub, bb, off, 0, n, cu, cb, su, sb);
}

// Every kernel at one vector width W (2: SSE2, 4: AVX2, 8: AVX-512). The target attribute must sit
// on each function that inlines the templates, hence a macro.
#define MDP_RL_WIDTH(NAME, ATTR, W)                                                                         \
  ATTR void NAME##_sums2(const double* cu, const double* cb, std::size_t n, std::size_t S, double* qa,      \
                         double* qb) noexcept {                                                             \
    sums<W, true>(cu, cb, n, S, qa, qb);                                                                    \
  }                                                                                                         \
  ATTR void NAME##_sums1(const double* cu, const double*, std::size_t n, std::size_t S, double* qa,         \
                         double*) noexcept {                                                                \
    sums<W, false>(cu, nullptr, n, S, qa, nullptr);                                                         \
  }                                                                                                         \
  ATTR void NAME##_rebase(double* cu, double* cb, std::size_t n, double D, double p) noexcept {             \
    fold_rows<W, false>(cu, cb, n, D, p);                                                                   \
  }                                                                                                         \
  ATTR void NAME##_cut(double* cu, double* cb, std::size_t n, double D, double) noexcept {                  \
    fold_rows<W, true>(cu, cb, n, D, 0.0);                                                                  \
  }                                                                                                         \
  ATTR double NAME##_values_max(const double* su, const double* sb, double D, std::size_t S, std::size_t n, \
                                double* q) noexcept {                                                       \
    return values_max<W>(su, sb, D, S, n, q);                                                               \
  }
MDP_RL_WIDTH(base, , 2)
#ifndef MDP_RL_BASELINE_ONLY
MDP_RL_WIDTH(avx2, __attribute__((target("avx2"))), 4)
MDP_RL_WIDTH(avx512, __attribute__((target("avx512f"))), 8)
#endif
#undef MDP_RL_WIDTH

#ifndef MDP_RL_BASELINE_ONLY
__attribute__((target("avx2"))) void regather_avx2(const double* ub, const double* bb, const std::uint64_t* off,
                                                   std::size_t n, double* cu, double* cb, double* su,
                                                   double* sb) noexcept {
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
  regather_scalar(ub, bb, off, a, n, cu, cb, su, sb);
}
#endif

Table pick() noexcept {
  Table t{base_sums2, base_sums1, base_rebase, base_cut, regather_base, base_values_max};
#ifndef MDP_RL_BASELINE_ONLY
  __builtin_cpu_init();
  // Wider column sums and folds where the CPU has them; the gather wins from AVX2 on.
  if (__builtin_cpu_supports("avx2"))
    t = {avx2_sums2, avx2_sums1, avx2_rebase, avx2_cut, regather_avx2, avx2_values_max};
  if (__builtin_cpu_supports("avx512f"))
    t = {avx512_sums2, avx512_sums1, avx512_rebase, avx512_cut, regather_avx2, avx512_values_max};
#endif
  return t;
}

const Table& kernels() noexcept {
  static const Table t = pick();  // chosen once; immutable afterwards
  return t;
}

}  // namespace

void block_sums(const double* cu, const double* cb, std::size_t tilings, std::size_t stride, double* qa,
                double* qb) noexcept {
  kernels().sums2(cu, cb, tilings, stride, qa, qb);
}

void block_sums(const double* cu, std::size_t tilings, std::size_t stride, double* qa) noexcept {
  kernels().sums1(cu, nullptr, tilings, stride, qa, nullptr);
}

void regather_row(const double* ub, const double* bb, const std::uint64_t* off, std::size_t n, double* cu, double* cb,
                  double* su, double* sb) noexcept {
  kernels().regather(ub, bb, off, n, cu, cb, su, sb);
}

void rebase_rows(double* cu, double* cb, std::size_t n, double D, double p) noexcept {
  kernels().rebase(cu, cb, n, D, p);
}

void cut_rows(double* cu, double* cb, std::size_t n, double D) noexcept { kernels().cut(cu, cb, n, D, 0.0); }

double values_max(const double* su, const double* sb, double D, std::size_t stride, std::size_t n, double* q) noexcept {
  return kernels().values_max(su, sb, D, stride, n, q);
}

}  // namespace mdp::rl::detail
