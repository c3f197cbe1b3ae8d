#include "mdp/mpc/relaxation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include <fmt/format.h>
#include <nlopt.hpp>

#include "mdp/error.hpp"

namespace mdp::mpc {
namespace {

nlopt::algorithm algorithm_of(const std::string& name) {
  static const std::map<std::string, nlopt::algorithm> known = {{"sbplx", nlopt::LN_SBPLX},
                                                                {"neldermead", nlopt::LN_NELDERMEAD},
                                                                {"bobyqa", nlopt::LN_BOBYQA},
                                                                {"cobyla", nlopt::LN_COBYLA},
                                                                {"praxis", nlopt::LN_PRAXIS}};
  const auto it = known.find(name);
  if (it == known.end()) throw Error(fmt::format("mpc: unknown NLopt algorithm '{}'", name));
  return it->second;
}

double objective(unsigned, const double* z, double*, void* self) {
  return static_cast<Relaxation*>(self)->relaxed_value(z);
}

}  // namespace

Relaxation::Relaxation(const Problem& problem, std::string algorithm, int max_evaluations, int max_decisions)
    : problem_(&problem),
      algorithm_(std::move(algorithm)),
      max_evaluations_(max_evaluations),
      root_(problem.make_episode(problem.solver_seed())),
      scratch_(problem.make_episode(problem.solver_seed())) {
  algorithm_of(algorithm_);  // refuse an unknown name at construction
  for (const auto& dim : problem.actions().dims()) {
    const auto [lo, hi] = std::minmax_element(dim.values.begin(), dim.values.end());
    lo_.push_back(*lo);
    span_.push_back(*hi - *lo);
  }
  const auto n = problem.state_space().size();
  x_.resize(n);
  xn_.resize(n);
  u_.resize(lo_.size());
  info_.resize(problem.info_names().size());
  terms_.resize(problem.term_names().size());
  reward_info_.resize(problem.reward_info_names().size());
  reserve(max_decisions);
}

void Relaxation::reserve(int max_decisions) {
  const auto n = static_cast<std::size_t>(std::max(1, max_decisions));
  z_.resize(n * lo_.size());
  best_.resize(n);
  rounded_.resize(n);
  hinted_.resize(n);
}

double Relaxation::action_value(std::size_t dim, double z) const {
  return lo_[dim] + std::clamp(z, 0.0, 1.0) * span_[dim];
}

double Relaxation::relaxed_value(const double* z) {
  const Problem& p = *problem_;
  const auto& S = p.state_space();
  std::copy(root_.x.begin(), root_.x.end(), x_.begin());
  // The reward's own terms (the out_of_bounds term, when configured, is the problem's).
  const std::size_t nterms = terms_.size() - (p.has_out_of_bounds() ? 1 : 0);
  double v = 0.0, g = 1.0;
  int left = spec_.tail;
  for (const int b : spec_.blocks) left += b;
  bool absorbed = root_.absorbed;
  for (std::size_t d = 0; d < decisions_; ++d) {
    for (std::size_t k = 0; k < u_.size(); ++k) u_[k] = action_value(k, z[d * u_.size() + k]);
    const int steps = spec_.blocks[d] + (d + 1 == decisions_ ? spec_.tail : 0);
    for (int j = 0; j < steps; ++j, --left, g *= spec_.gamma) {
      if (absorbed) {
        v += g * p.out_of_bounds_penalty();
        continue;
      }
      p.transition().step(x_, u_, xn_, info_, scratch_.rng);
      // Leaving the state space counts as absorption here (an approximation of out_of_bounds).
      if (p.has_out_of_bounds() && !S.contains(xn_)) {
        absorbed = true;
        v += g * p.out_of_bounds_penalty();
        continue;
      }
      const double r = p.reward().evaluate(x_, u_, xn_, info_, std::span<double>(terms_.data(), nterms), reward_info_);
      if (!std::isfinite(r)) return -std::numeric_limits<double>::max();
      v += g * r;
      std::swap(x_, xn_);
      if (p.transition().is_terminal(x_)) return v;
    }
  }
  return v;
}

void Relaxation::round(const std::vector<double>& z, std::vector<std::size_t>& out) const {
  for (std::size_t d = 0; d < decisions_; ++d) {
    double values[16];
    for (std::size_t k = 0; k < u_.size() && k < 16; ++k) values[k] = action_value(k, z[d * u_.size() + k]);
    out[d] = problem_->actions().nearest(std::span<const double>(values, u_.size()));
  }
}

double Relaxation::exact_value(std::span<const std::size_t> sequence) {
  const Problem& p = *problem_;
  scratch_ = root_;
  double v = 0.0, g = 1.0;
  for (std::size_t d = 0; d < decisions_; ++d) {
    const int steps = spec_.blocks[d] + (d + 1 == decisions_ ? spec_.tail : 0);
    for (int j = 0; j < steps && !scratch_.terminated; ++j, g *= spec_.gamma)
      v += g * p.step(scratch_, sequence[d]).reward;
  }
  return v;
}

double Relaxation::search(const Episode& root, const PlanSpec& spec, std::span<const std::size_t> hint) {
  decisions_ = spec.blocks.size();
  if (decisions_ == 0 || decisions_ > best_.size()) return 0.0;
  if (u_.size() > 16) throw Error("mpc: method relaxation supports at most 16 action variables");
  root_ = root;
  spec_ = spec;
  const auto& A = problem_->actions();
  // The start point: the hint (the previous plan, padded with its last action), else the middle of
  // every range; the hint (else the rounded middle) is also the fallback.
  for (std::size_t d = 0; d < decisions_; ++d)
    for (std::size_t k = 0; k < u_.size(); ++k)
      z_[d * u_.size() + k] =
          hint.empty() || span_[k] == 0 ? 0.5 : (A.value(hint[std::min(d, hint.size() - 1)], k) - lo_[k]) / span_[k];
  round(z_, hinted_);
  const auto n = decisions_ * u_.size();
  std::vector<double> z(z_.begin(), z_.begin() + static_cast<std::ptrdiff_t>(n));
  nlopt::opt opt(algorithm_of(algorithm_), static_cast<unsigned>(n));
  opt.set_lower_bounds(std::vector<double>(n, 0.0));
  opt.set_upper_bounds(std::vector<double>(n, 1.0));
  opt.set_max_objective(objective, this);
  opt.set_maxeval(max_evaluations_);
  opt.set_initial_step(0.25);  // a quarter of every range: the search starts broad
  double f = 0.0;
  try {
    opt.optimize(z, f);
  } catch (const std::exception&) {
    // A stopped or round-off-limited run still leaves a usable point in z; it is checked below.
  }
  round(z, rounded_);
  const double hv = exact_value(std::span<const std::size_t>(hinted_.data(), decisions_));
  const double rv = exact_value(std::span<const std::size_t>(rounded_.data(), decisions_));
  const bool take_rounded =
      rv > hv || (rv == hv && std::lexicographical_compare(rounded_.begin(), rounded_.begin() + decisions_,
                                                           hinted_.begin(), hinted_.begin() + decisions_));
  std::copy_n(take_rounded ? rounded_.begin() : hinted_.begin(), decisions_, best_.begin());
  return take_rounded ? rv : hv;
}

}  // namespace mdp::mpc
