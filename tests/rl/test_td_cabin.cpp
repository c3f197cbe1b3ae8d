// The lazy learners on the cabin (paper.yaml: 30 tilings, 60 actions sharing cells, absorbing
// states, the horizon) against a textbook Expected Sarsa(lambda) / Sarsa(lambda) with a dense
// trace vector, at the paper's exploration rate.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common.hpp"
#include "mdp/rl/td_learner.hpp"
#include "mdp/rl/td_solver.hpp"

namespace mdp::rl {
namespace {

// S&B 2nd ed. §12.7 (Sarsa(lambda)) and §6.6 / §12.9 (Expected Sarsa with the on-policy trace),
// binary features, z a dense vector over every weight (only its nonzero entries are visited, which
// changes no value: 0 * anything stays 0). Same selection rule and generator use as TdLearner.
class TextbookTd {
 public:
  TextbookTd(const Problem& p, const TileCoder& c, const TdSettings& s, bool expected)
      : p_(p), c_(c), s_(s), expected_(expected), w(c.size(), s.init), z_(c.size(), 0.0) {}

  double run_episode(Episode& ep, std::span<const double> x0, double eps, Rng& rng) {
    p_.reset(ep, x0);
    if (ep.terminated) return 0.0;
    for (auto i : nz_) z_[i] = 0.0;
    nz_.clear();
    std::vector<TileCoder::Index> f(c_.tilings()), g(c_.tilings());
    double target = 0.0;
    std::size_t a = select(ep.x, eps, rng, f, target);
    double ret = 0.0;
    for (;;) {
      double q = 0.0;
      for (auto i : f) q += w[i];
      for (auto i : f) {
        if (z_[i] == 0.0) nz_.push_back(i);
        z_[i] = s_.accumulating ? z_[i] + 1.0 : 1.0;
      }
      const auto out = p_.step(ep, a);
      ret += out.reward;
      double delta = out.reward - q;
      bool end = true;
      if (out.terminated) {
      } else if (out.absorbed) {
        const int m = p_.horizon() - ep.t;
        double g1 = 1.0;
        for (int k = 0; k < m; ++k) {
          g1 *= s_.gamma;
          delta += g1 * p_.out_of_bounds_penalty();
        }
        ret += m * p_.out_of_bounds_penalty();
      } else {
        a = select(ep.x, eps, rng, g, target);
        delta += s_.gamma * target;
        end = out.truncated;
      }
      for (auto i : nz_) w[i] += s_.alpha * delta * z_[i];
      if (end) break;
      std::size_t keep = 0;  // entries that decay to exactly 0 (lambda = 0) leave the list
      for (auto i : nz_)
        if ((z_[i] *= s_.gamma * s_.lambda) != 0.0) nz_[keep++] = i;
      nz_.resize(keep);
      f = g;
    }
    return ret;
  }

 private:
  std::size_t select(std::span<const double> x, double eps, Rng& rng, std::vector<TileCoder::Index>& f,
                     double& target) {
    std::vector<std::uint64_t> sp(c_.tilings());
    c_.state_part(x, sp.data());
    std::vector<double> v(c_.actions(), 0.0);
    for (std::size_t k = 0; k < c_.actions(); ++k) {
      c_.features(sp.data(), k, f.data());
      for (auto i : f) v[k] += w[i];
    }
    const double best = *std::max_element(v.begin(), v.end());
    const double floor = best - tie_tolerance * (1.0 + std::fabs(best));
    std::vector<std::size_t> ties;
    for (std::size_t k = 0; k < v.size(); ++k)
      if (v[k] >= floor) ties.push_back(k);
    std::size_t a;
    if (eps > 0.0 && rng.uniform() < eps)
      a = rng.below(c_.actions());
    else
      a = ties.size() > 1 ? ties[rng.below(ties.size())] : ties[0];
    if (expected_) {
      // sum_a pi(a|S') Q(S', a) with pi(a) = eps/|A| + (1 - eps)/|G| on G, eps/|A| elsewhere.
      target = 0.0;
      for (std::size_t k = 0; k < v.size(); ++k) {
        const bool in_g = v[k] >= floor;
        const double pi =
            eps / static_cast<double>(v.size()) + (in_g ? (1.0 - eps) / static_cast<double>(ties.size()) : 0.0);
        target += pi * v[k];
      }
    } else {
      target = v[a];
    }
    c_.features(sp.data(), a, f.data());
    return a;
  }

  const Problem& p_;
  const TileCoder& c_;
  TdSettings s_;
  bool expected_;

 public:
  std::vector<double> w;

 private:
  std::vector<double> z_;
  std::vector<TileCoder::Index> nz_;
};

double max_abs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::fabs(x));
  return m;
}

struct CabinCase {
  TdAlgorithm algo;
  double lambda, epsilon;
  int warmup;
};

class CabinVsTextbook : public ::testing::TestWithParam<CabinCase> {};

TEST_P(CabinVsTextbook, SamePathsAndWeights) {
  const auto c = GetParam();
  auto p = Problem::load(std::string(MDP_SOURCE_DIR) + "/examples/cabin/paper.yaml", test::registry());
  const auto cfg = test::solver_config(*p);
  TileCoder coder(cfg.tiles, p->state_space(), p->actions());
  auto s = cfg.settings;  // the paper's: alpha 0.01, gamma 0.99, replacing traces
  s.lambda = c.lambda;
  TdLearner lazy(*p, coder, s, c.algo);
  TextbookTd book(*p, coder, s, c.algo == TdAlgorithm::expected_sarsa);
  Rng starts(11), r1(12), r2(12);
  Episode e1 = p->make_episode(13), e2 = p->make_episode(13);
  std::vector<double> x0(p->state_space().size());
  // First some learning by the lazy learner alone, so that the comparison starts from weights of the
  // regime where Expected Sarsa(0.98) stops improving (values spread over actions, ties rare).
  for (int k = 0; k < c.warmup; ++k) {
    p->sample_start(starts, x0);
    lazy.run_episode(e1, x0, c.epsilon, r1);
  }
  book.w = lazy.weights();
  r2 = r1;
  e2 = e1;
  double worst = 0.0;
  for (int k = 0; k < 6; ++k) {
    p->sample_start(starts, x0);
    const double g1 = lazy.run_episode(e1, x0, c.epsilon, r1);
    const double g2 = book.run_episode(e2, x0, c.epsilon, r2);
    ASSERT_EQ(g1, g2) << algorithm_name(c.algo) << ": episode " << k << " took a different path";
    for (std::size_t i = 0; i < book.w.size(); ++i) worst = std::max(worst, std::fabs(lazy.weights()[i] - book.w[i]));
  }
  ASSERT_EQ(r1, r2);
  const double scale = max_abs(book.w);
  EXPECT_GT(scale, 0.1);
  EXPECT_LE(worst, 1e-12 * scale) << "max |w_lazy - w_book| = " << worst << " with max |w| = " << scale;
  std::printf("cabin %s lambda %.2f eps %.2f, after %d episodes: %ld steps, max |dw| %.3g (max |w| %.3g)\n",
              std::string(algorithm_name(c.algo)).c_str(), c.lambda, c.epsilon, c.warmup, lazy.stats().steps, worst,
              scale);
}

INSTANTIATE_TEST_SUITE_P(Paper, CabinVsTextbook,
                         ::testing::Values(CabinCase{TdAlgorithm::expected_sarsa, 0.98, 0.16, 0},
                                           CabinCase{TdAlgorithm::expected_sarsa, 0.98, 0.16, 300},
                                           CabinCase{TdAlgorithm::expected_sarsa, 0.0, 0.16, 300},
                                           CabinCase{TdAlgorithm::sarsa, 0.98, 0.16, 300}));

}  // namespace
}  // namespace mdp::rl
