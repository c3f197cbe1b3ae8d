#include "mdp/dp/layout.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "mdp/error.hpp"

namespace mdp::dp {

Layout::Layout(const Problem& p, const DpOptions& o) : problem_(&p), options_(o) {
  const auto& S = p.state_space();
  if (o.grid.empty()) throw Error("dynamic-programming: no gridded state variables");
  if (o.grid.size() > kMaxAxes)
    throw Error(
        fmt::format("dynamic-programming: {} gridded variables; at most {} are supported", o.grid.size(), kMaxAxes));
  std::vector<bool> gridded(S.size(), false);
  for (const auto& a : o.grid) {
    const auto i = S.index(a.variable);
    if (gridded[i]) throw Error(fmt::format("dynamic-programming: '{}' is gridded twice", a.variable));
    if (a.points < 2) throw Error(fmt::format("dynamic-programming: '{}' needs at least 2 grid points", a.variable));
    gridded[i] = true;
    axis_dim_.push_back(i);
    points_.push_back(a.points);
    lo_.push_back(S[i].min);
    hi_.push_back(S[i].max);
    step_.push_back((S[i].max - S[i].min) / (a.points - 1));
    stride_.push_back(grid_size_);
    const double next = static_cast<double>(grid_size_) * a.points;
    if (next > static_cast<double>(kTerminal) - 1)
      throw Error(fmt::format("dynamic-programming: the grid has {:.3g} points; at most {} are supported", next,
                              kTerminal - 1));
    grid_size_ *= static_cast<std::size_t>(a.points);
  }
  for (std::size_t i = 0; i < S.size(); ++i)
    if (!gridded[i]) const_dim_.push_back(i);
  for (std::size_t c = 0; c < (std::size_t{1} << axis_dim_.size()); ++c) {
    std::size_t off = 0;
    for (std::size_t i = 0; i < axis_dim_.size(); ++i)
      if (c >> i & 1u) off += stride_[i];
    corner_offset_.push_back(off);
  }

  horizon_ = p.horizon();
  if (o.hold < 1 || o.hold > horizon_)
    throw Error(fmt::format("dynamic-programming: hold {} must be in [1, horizon = {}]", o.hold, horizon_));
  for (int t = 0; t < horizon_; t += o.hold) stage_start_.push_back(t);
  stage_start_.push_back(horizon_);

  gamma_ = o.discounted ? p.discount() : 1.0;
  gamma_pow_.resize(static_cast<std::size_t>(horizon_) + 1);
  gamma_pow_[0] = 1.0;
  for (int n = 1; n <= horizon_; ++n)
    gamma_pow_[static_cast<std::size_t>(n)] = gamma_pow_[static_cast<std::size_t>(n) - 1] * gamma_;
  // An absorbed state pays the penalty on every remaining step (Problem::step), discounted if asked.
  const double pen = p.has_out_of_bounds() ? p.out_of_bounds_penalty() : 0.0;
  absorbed_value_.resize(stage_start_.size());
  for (std::size_t k = 0; k < stage_start_.size(); ++k) {
    double v = 0.0;
    for (int j = horizon_ - stage_start_[k] - 1; j >= 0; --j) v = pen + gamma_ * v;
    absorbed_value_[k] = v;
  }
}

void Layout::grid_point(std::size_t g, std::span<double> x) const {
  for (std::size_t i = 0; i < axis_dim_.size(); ++i) {
    const auto j = static_cast<int>(g % static_cast<std::size_t>(points_[i]));
    g /= static_cast<std::size_t>(points_[i]);
    // The last point is the bound itself (no rounding past it: reset() checks the bounds).
    x[axis_dim_[i]] = j == points_[i] - 1 ? hi_[i] : lo_[i] + j * step_[i];
  }
}

std::uint32_t Layout::locate(std::span<const double> x, double* frac) const {
  std::size_t base = 0;
  for (std::size_t i = 0; i < axis_dim_.size(); ++i) {
    const double top = points_[i] - 1;
    const double u = std::clamp((x[axis_dim_[i]] - lo_[i]) / step_[i], 0.0, top);
    const double j = std::min(std::floor(u), top - 1);
    frac[i] = u - j;
    base += static_cast<std::size_t>(j) * stride_[i];
  }
  return static_cast<std::uint32_t>(base);
}

}  // namespace mdp::dp
