#pragma once
// The hot reduction of greedy selection: column sums of two row-major matrices.
#include <cstddef>

namespace mdp::rl::detail {

/// qa[j] = sum_t cu[t * stride + j] and qb[j] likewise, for j < stride (a multiple of 8), summed in
/// t order from 0.0. Built for AVX-512, AVX2 and baseline x86-64 (SSE2) and chosen once at run time; every
/// version adds the same numbers in the same order (vertical adds only), so results are identical.
void block_sums(const double* cu, const double* cb, std::size_t tilings, std::size_t stride, double* qa,
                double* qb) noexcept;

/// The same for one matrix.
void block_sums(const double* cu, std::size_t tilings, std::size_t stride, double* qa) noexcept;

}  // namespace mdp::rl::detail
