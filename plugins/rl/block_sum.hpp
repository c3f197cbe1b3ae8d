#pragma once
// The hot reduction of greedy selection: column sums of two row-major matrices.
#include <cstddef>
#include <cstdint>

namespace mdp::rl::detail {

/// qa[j] = sum_t cu[t * stride + j] and qb[j] likewise, for j < stride (a multiple of 8), summed in
/// t order from 0.0. Built for AVX-512, AVX2 and baseline x86-64 (SSE2) and chosen once at run time; every
/// version adds the same numbers in the same order (vertical adds only), so results are identical.
void block_sums(const double* cu, const double* cb, std::size_t tilings, std::size_t stride, double* qa,
                double* qb) noexcept;

/// The same for one matrix.
void block_sums(const double* cu, std::size_t tilings, std::size_t stride, double* qa) noexcept;

/// Regathers one cached row: for a < n, nu = ub[off[a]] and nb = bb[off[a]]; then su[a] += nu - cu[a],
/// sb[a] += nb - cb[a], cu[a] = nu, cb[a] = nb. AVX2 gathers where available (chosen once at run
/// time), else scalar; the arithmetic is element-wise, so every version gives the same bits.
void regather_row(const double* ub, const double* bb, const std::uint64_t* off, std::size_t n, double* cu, double* cb,
                  double* su, double* sb) noexcept;

}  // namespace mdp::rl::detail
