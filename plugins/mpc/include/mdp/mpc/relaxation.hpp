#pragma once
// The continuous relaxation for large action sets: every action variable's value per block is a
// continuous unknown within its listed values' range, optimised with a derivative-free NLopt
// algorithm on the transition and reward called directly (the transition must accept values
// between the listed ones), then rounded to the nearest listed values; the rounded sequence is
// evaluated exactly with Problem::step and kept only if it beats the hint (the previous plan).
// Approximate: not the exact optimum, and NLopt allocates inside each optimisation.
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "mdp/mpc/tree_search.hpp"
#include "mdp/problem.hpp"

namespace mdp::mpc {

class Relaxation {
 public:
  Relaxation(const Problem& problem, std::string algorithm, int max_evaluations, int max_decisions);
  void reserve(int max_decisions);

  /// Optimises from `root`; best() holds the chosen sequence. Returns its exact value.
  double search(const Episode& root, const PlanSpec& spec, std::span<const std::size_t> hint);
  std::span<const std::size_t> best() const { return {best_.data(), decisions_}; }

  /// The relaxed objective at normalised values z (each in [0, 1]), for NLopt.
  double relaxed_value(const double* z);

 private:
  double exact_value(std::span<const std::size_t> sequence);
  void round(const std::vector<double>& z, std::vector<std::size_t>& out) const;
  double action_value(std::size_t dim, double z) const;

  const Problem* problem_;
  std::string algorithm_;
  int max_evaluations_;
  std::vector<double> lo_, span_;  ///< per action variable: minimum and range of its values
  std::vector<double> z_, u_, x_, xn_, info_, terms_, reward_info_;
  std::vector<std::size_t> best_, rounded_, hinted_;
  Episode root_, scratch_;
  PlanSpec spec_;
  std::size_t decisions_ = 0;
};

}  // namespace mdp::mpc
