#pragma once
// Backward induction for one slice (one set of values of the constant variables). The model is
// time-invariant, so each (grid point, action)'s successor after a whole stage -- found by
// stepping the real problem `hold` times -- and the stage's reward are tabulated once and reused
// by every stage; the last, shorter stage gets its own table.
#include <cstdint>
#include <span>
#include <vector>

#include "mdp/dp/layout.hpp"

namespace mdp::dp {

/// Values of one slice: V[k * grid_size + g] at stage boundary k = 0..stages-1 (V at the horizon is 0).
struct SliceValues {
  std::vector<double> constants;  ///< values of layout.constant_dims()
  std::vector<double> V;
};

class SliceSolver {
 public:
  explicit SliceSolver(const Layout& layout);
  /// Solves the slice; reuses this solver's buffers (allocates only on first use or growth).
  /// Identical results for any `threads` (each grid point is computed on its own).
  void solve(std::span<const double> constants, SliceValues& out, int threads);
  /// Model steps taken by the tabulations so far.
  long model_steps() const { return model_steps_; }

 private:
  struct Table {
    int length = 0;
    std::vector<std::uint32_t> base;  ///< per (g, a): cell, kAbsorbed or kTerminal
    /// per (g, a): axes() fractions within the cell. float: its rounding moves the successor by
    /// < 1e-7 of a cell, far below the interpolation error, and the backward pass, which streams
    /// these tables once per stage, runs ~30 % faster.
    std::vector<float> frac;
    std::vector<double> reward;  ///< per (g, a): (discounted) reward summed over the stage
  };
  void tabulate(Table& table, int length, std::span<const double> constants, int threads);
  const Table& table_for(int length) const { return length == tables_[0].length ? tables_[0] : tables_[1]; }

  const Layout* layout_;
  Table tables_[2];                      ///< [0]: full stages (hold), [1]: the last stage when it is shorter
  std::vector<Episode> episodes_;        ///< per worker
  std::vector<std::vector<double>> xs_;  ///< per worker: the state being tabulated
  std::vector<long> steps_;              ///< per worker: model steps of this tabulation
  long model_steps_ = 0;
};

}  // namespace mdp::dp
