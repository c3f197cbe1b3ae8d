// The lazy Sarsa(lambda) against a textbook implementation, and Mountain Car learning.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "common.hpp"
#include "mdp/rl/td_solver.hpp"

namespace mdp::rl {
namespace {

// Sutton & Barto §12.7 (binary features) with a full trace vector: the reference. Same selection
// rule and generator use as TdLearner (epsilon draw, then uniform tie-breaking).
class NaiveSarsa {
 public:
  NaiveSarsa(const Problem& p, const TileCoder& c, const TdSettings& s)
      : p_(p), c_(c), s_(s), w(c.size(), s.init), z_(c.size(), 0.0) {}

  double run_episode(Episode& ep, std::span<const double> x0, double eps, Rng& rng) {
    p_.reset(ep, x0);
    if (ep.terminated) return 0.0;
    std::fill(z_.begin(), z_.end(), 0.0);
    std::vector<TileCoder::Index> f(c_.tilings()), g(c_.tilings());
    std::size_t a = select(ep.x, eps, rng, f);
    double ret = 0.0;
    for (;;) {
      const auto out = p_.step(ep, a);
      ret += out.reward;
      double delta = out.reward;
      for (auto i : f) delta -= w[i];
      for (auto i : f) z_[i] = s_.accumulating ? z_[i] + 1.0 : 1.0;
      bool end = out.terminated;
      if (!out.terminated) {
        a = select(ep.x, eps, rng, g);
        for (auto i : g) delta += s_.gamma * w[i];
        end = out.truncated;
      }
      for (std::size_t i = 0; i < w.size(); ++i) w[i] += s_.alpha * delta * z_[i];
      if (end) break;
      for (auto& zi : z_) zi *= s_.gamma * s_.lambda;
      f = g;
    }
    return ret;
  }

  std::vector<double> q(std::span<const double> x) const {
    std::vector<std::uint64_t> sp(c_.tilings());
    c_.state_part(x, sp.data());
    std::vector<double> out(c_.actions(), 0.0);
    std::vector<TileCoder::Index> f(c_.tilings());
    for (std::size_t a = 0; a < c_.actions(); ++a) {
      c_.features(sp.data(), a, f.data());
      for (auto i : f) out[a] += w[i];
    }
    return out;
  }

 private:
  std::size_t select(std::span<const double> x, double eps, Rng& rng, std::vector<TileCoder::Index>& f) {
    std::vector<std::uint64_t> sp(c_.tilings());
    c_.state_part(x, sp.data());
    std::size_t a = 0;
    if (eps > 0.0 && rng.uniform() < eps) {
      a = rng.below(c_.actions());
    } else {
      const auto v = q(x);
      const double best = *std::max_element(v.begin(), v.end());
      std::vector<std::size_t> ties;
      for (std::size_t k = 0; k < v.size(); ++k)
        if (v[k] >= best - tie_tolerance * (1.0 + std::fabs(best))) ties.push_back(k);
      a = ties.size() > 1 ? ties[rng.below(ties.size())] : ties[0];
    }
    c_.features(sp.data(), a, f.data());
    return a;
  }

  const Problem& p_;
  const TileCoder& c_;
  TdSettings s_;

 public:
  std::vector<double> w;

 private:
  std::vector<double> z_;
};

struct Case {
  double lambda, epsilon, alpha;
  bool accumulating;
  int horizon;
};

class LazyVsNaive : public ::testing::TestWithParam<Case> {};

TEST_P(LazyVsNaive, SameWeights) {
  const auto c = GetParam();
  auto p = test::mountain_car({"horizon=" + std::to_string(c.horizon)});
  const auto cfg = test::solver_config(*p);
  TileCoder coder(cfg.tiles, p->state_space(), p->actions());
  TdSettings s;
  s.alpha = c.alpha / 8;
  s.gamma = 1.0;
  s.lambda = c.lambda;
  s.accumulating = c.accumulating;
  TdLearner lazy(*p, coder, s, TdAlgorithm::sarsa);
  NaiveSarsa naive(*p, coder, s);
  Rng starts(7), r1(8), r2(8);
  Episode e1 = p->make_episode(9), e2 = p->make_episode(9);
  std::vector<double> x0(2);
  const int episodes = 12;
  for (int k = 0; k < episodes; ++k) {
    p->sample_start(starts, x0);
    const double g1 = lazy.run_episode(e1, x0, c.epsilon, r1);
    const double g2 = naive.run_episode(e2, x0, c.epsilon, r2);
    ASSERT_EQ(g1, g2) << "episode " << k << " took a different path";
  }
  ASSERT_EQ(r1, r2);
  double worst = 0.0, scale = 0.0;
  for (std::size_t i = 0; i < naive.w.size(); ++i) {
    worst = std::max(worst, std::fabs(lazy.weights()[i] - naive.w[i]));
    scale = std::max(scale, std::fabs(naive.w[i]));
  }
  EXPECT_GT(scale, 1.0);
  EXPECT_LE(worst, 1e-12 * scale) << "max |w_lazy - w_naive| = " << worst << " with max |w| = " << scale;
  RecordProperty("max_abs_difference", std::to_string(worst));
  std::printf("lambda %.2f eps %.2f %s: %ld steps, %ld rebases, max |dw| %.3g (max |w| %.3g)\n", c.lambda, c.epsilon,
              c.accumulating ? "accumulating" : "replacing", lazy.stats().steps, lazy.stats().rebases, worst, scale);
}

INSTANTIATE_TEST_SUITE_P(Traces, LazyVsNaive,
                         ::testing::Values(Case{0.9, 0.0, 0.5, false, 5000}, Case{0.95, 0.1, 0.5, false, 5000},
                                           Case{0.9, 0.1, 0.3, true, 5000}, Case{0.0, 0.0, 0.5, false, 5000},
                                           Case{0.9, 0.05, 0.5, false, 150}, Case{1.0, 0.0, 0.2, false, 400}));

TEST(Sarsa, MountainCarLearns) {
  // S&B settings (mountaincar.yaml): mean steps over episodes 400-500 well below 200 (they report
  // about 115-140 in Figure 10.2's range). 300 episodes here to stay quick; 200-300 is as good.
  auto p = test::mountain_car();
  const auto cfg = test::solver_config(*p);
  TdLearner l(*p, TileCoder(cfg.tiles, p->state_space(), p->actions()), cfg.settings, TdAlgorithm::sarsa);
  Rng starts(1), rng(2);
  Episode ep = p->make_episode(3);
  std::vector<double> x0(2);
  double first = 0, late = 0;
  for (int k = 0; k < 300; ++k) {
    p->sample_start(starts, x0);
    const double steps = -l.run_episode(ep, x0, 0.0, rng);
    if (k < 50) first += steps / 50;
    if (k >= 200) late += steps / 100;
  }
  EXPECT_LT(late, 200.0);
  EXPECT_GT(first, late);
  std::printf("mean steps: episodes 1-50 %.1f, 201-300 %.1f\n", first, late);
}

}  // namespace
}  // namespace mdp::rl
