#pragma once
// The vectorised kernels of the TD learners' cached rows (trace_store.hpp) and of the greedy
// policy: column sums, a row's regather, a rebase or cut of every row. Each is built for AVX-512,
// AVX2 and baseline x86-64 (SSE2) and chosen once at run time; every version adds the same numbers
// in the same order (element-wise operations only, no fused multiply-add), so results are identical.
#include <cstddef>
#include <cstdint>

namespace mdp::rl::detail {

/// qa[j] = sum_t cu[t * stride + j] and qb[j] likewise, for j < stride (a multiple of 8), summed in
/// t order from 0.0.
void block_sums(const double* cu, const double* cb, std::size_t tilings, std::size_t stride, double* qa,
                double* qb) noexcept;

/// The same for one matrix.
void block_sums(const double* cu, std::size_t tilings, std::size_t stride, double* qa) noexcept;

/// Regathers one cached row: for a < n, nu = ub[off[a]] and nb = bb[off[a]]; then su[a] += nu - cu[a],
/// sb[a] += nb - cb[a], cu[a] = nu, cb[a] = nb (AVX2 gathers where available).
void regather_row(const double* ub, const double* bb, const std::uint64_t* off, std::size_t n, double* cu, double* cb,
                  double* su, double* sb) noexcept;

/// A rebase of n cached cells (a multiple of 8): cu += cb * D, cb *= p.
void rebase_rows(double* cu, double* cb, std::size_t n, double D, double p) noexcept;

/// A cut of every trace in n cached cells: cu += cb * D, cb = 0.
void cut_rows(double* cu, double* cb, std::size_t n, double D) noexcept;

/// q[a] = su[a] + D * sb[a] for a < stride (a multiple of 8); returns max(q[0], ..., q[n - 1]) (n >= 1).
double values_max(const double* su, const double* sb, double D, std::size_t stride, std::size_t n, double* q) noexcept;

/// The number of q[a] >= floor (a < n) in `count`; returns the last such a (0 if none). One
/// branch-free pass: with count == 1 that is the argmax, so no index is tracked while maximising.
inline std::size_t count_at_least(const double* q, std::size_t n, double floor, std::size_t& count) noexcept {
  std::size_t c = 0, last = 0;
  for (std::size_t a = 0; a < n; ++a) {
    const bool in = q[a] >= floor;
    c += in;
    last = in ? a : last;
  }
  count = c;
  return last;
}

}  // namespace mdp::rl::detail
