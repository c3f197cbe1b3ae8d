#pragma once
// The hot reduction of greedy selection: column sums of two row-major matrices.
#include <cstddef>
#include <cstdint>

#include "mdp/plugins/rl/tile_coder.hpp"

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

/// The learners' cached rows (sarsa.hpp, td_learner.hpp): per tiling t, row t of cu/cb (stride
/// doubles) holds the (u, b) of every action's cell at state part cached_sp[t]; su/sb are the
/// running per-action sums of the rows.
struct Rows {
  const TileCoder& coder;
  const double* u;
  const double* b;
  std::size_t stride;
  std::uint64_t* cached_sp;
  double* cu;
  double* cb;
  double* su;
  double* sb;
};

/// Makes the rows those of state parts sp. Without valid sums (episode start, new weights) every
/// row is gathered and summed exactly in tiling order; otherwise dense rows whose state part
/// changed are regathered (hashed ones always) and the sums move by the differences, recomputed
/// exactly at least every 256 calls so their drift stays bounded for any lambda. `regathers`
/// counts the dense rows gathered.
void refresh_rows(const Rows& r, const std::uint64_t* sp, bool& sums_valid, unsigned& since_exact,
                  long& regathers) noexcept;

/// max(q[0], ..., q[n - 1]) (n >= 1), in four independent chains (the maximum is exact in any order).
inline double max_value(const double* q, std::size_t n) noexcept {
  double m[4] = {q[0], q[0], q[0], q[0]};
  std::size_t a = 0;
  for (; a + 4 <= n; a += 4)
    for (std::size_t k = 0; k < 4; ++k) m[k] = q[a + k] > m[k] ? q[a + k] : m[k];
  for (; a < n; ++a) m[0] = q[a] > m[0] ? q[a] : m[0];
  const double x = m[0] > m[1] ? m[0] : m[1], y = m[2] > m[3] ? m[2] : m[3];
  return x > y ? x : y;
}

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
