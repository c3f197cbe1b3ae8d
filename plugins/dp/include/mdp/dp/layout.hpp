#pragma once
// The discretisation one DP solve works on: the grid over the gridded state variables (uniform
// over their bounds, multilinear interpolation), the non-gridded variables (constant over an
// episode, solved per value), and the stage schedule (actions held `hold` steps; the last stage
// takes what is left of the horizon). Immutable once built.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "mdp/dp/oracle.hpp"
#include "mdp/problem.hpp"

namespace mdp::dp {

/// Successor codes in a tabulated transition (anything else is the base index of a grid cell).
inline constexpr std::uint32_t kAbsorbed = 0xffffffffu;  ///< left the legal region: pays the penalty from then on
inline constexpr std::uint32_t kTerminal = 0xfffffffeu;  ///< reached a terminal state: nothing follows
inline constexpr std::size_t kMaxAxes = 6;               ///< gridded variables
inline constexpr std::size_t kMaxConstants = 8;          ///< non-gridded variables with constants: grid

class Layout {
 public:
  Layout(const Problem& problem, const DpOptions& options);

  const Problem& problem() const { return *problem_; }
  const DpOptions& options() const { return options_; }
  std::size_t axes() const { return axis_dim_.size(); }
  std::size_t axis_dim(std::size_t i) const { return axis_dim_[i]; }
  int points(std::size_t i) const { return points_[i]; }
  std::size_t grid_size() const { return grid_size_; }
  std::size_t corners() const { return corner_offset_.size(); }
  /// State indices of the non-gridded (constant) variables.
  const std::vector<std::size_t>& constant_dims() const { return const_dim_; }

  int horizon() const { return horizon_; }
  int stages() const { return static_cast<int>(stage_start_.size()) - 1; }
  int stage_start(int k) const { return stage_start_[static_cast<std::size_t>(k)]; }
  /// The stage k with stage_start(k) <= t < stage_start(k + 1) (t in [0, horizon)).
  int stage_of(int t) const { return t / options_.hold; }
  double gamma() const { return gamma_; }
  /// gamma^n, n in [0, horizon].
  double gamma_pow(int n) const { return gamma_pow_[static_cast<std::size_t>(n)]; }
  /// Value at stage boundary k of a state that has been absorbed (penalty for every remaining step).
  double absorbed_value(int k) const { return absorbed_value_[static_cast<std::size_t>(k)]; }

  /// Writes grid point g's coordinates into the gridded entries of x (others untouched).
  void grid_point(std::size_t g, std::span<double> x) const;
  /// The cell holding x (gridded entries; clamped to the grid) and the fractions within it.
  std::uint32_t locate(std::span<const double> x, double* frac) const;
  /// Multilinear interpolation of V (one stage's grid values) in cell `base` at `frac`
  /// (double from locate(), or the float copies the transition tables keep).
  template <class F>
  double interpolate(const double* V, std::uint32_t base, const F* frac) const {
    if (axis_dim_.size() == 2) {  // the common case, unrolled
      const double f0 = frac[0], f1 = frac[1];
      const double* v = V + base;
      const std::size_t s1 = stride_[1];
      return (1 - f1) * ((1 - f0) * v[0] + f0 * v[1]) + f1 * ((1 - f0) * v[s1] + f0 * v[s1 + 1]);
    }
    double sum = 0.0;
    for (std::size_t c = 0; c < corner_offset_.size(); ++c) {
      double w = 1.0;
      for (std::size_t i = 0; i < axis_dim_.size(); ++i) w *= (c >> i & 1u) ? double(frac[i]) : 1.0 - double(frac[i]);
      sum += w * V[base + corner_offset_[c]];
    }
    return sum;
  }

 private:
  const Problem* problem_;
  DpOptions options_;
  std::vector<std::size_t> axis_dim_;
  std::vector<int> points_;
  std::vector<double> lo_, step_, hi_;
  std::vector<std::size_t> stride_, corner_offset_;
  std::size_t grid_size_ = 1;
  std::vector<std::size_t> const_dim_;
  int horizon_ = 1;
  std::vector<int> stage_start_;
  double gamma_ = 1.0;
  std::vector<double> gamma_pow_, absorbed_value_;
};

}  // namespace mdp::dp
