// q-lambda, expected-sarsa, true-online-sarsa: the lazy learners against textbook implementations
// with full trace vectors, exact identities with Sarsa(lambda), a hand-computed dutch-trace case,
// and Mountain Car learning.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include "common.hpp"
#include "mdp/rl/td_learner.hpp"
#include "mdp/rl/td_solver.hpp"

namespace mdp::rl {
namespace {

// S&B 2nd ed. with binary features and a full trace vector: §12.7 (Sarsa(lambda)), §12.10 (Watkins's
// Q(lambda)), §6.6 (Expected Sarsa, here with the Sarsa(lambda) trace), §12.8 (True Online
// Sarsa(lambda)). Same selection rule and generator use as the learners.
class NaiveTd {
 public:
  NaiveTd(const Problem& p, const TileCoder& c, const TdSettings& s, TdAlgorithm a)
      : p_(p), c_(c), s_(s), a_(a), memory_(c), w(c.size(), s.init), z_(c.size(), 0.0) {}

  double run_episode(Episode& ep, std::span<const double> x0, double eps, Rng& rng) {
    p_.reset(ep, x0);
    if (ep.terminated) return 0.0;
    std::fill(z_.begin(), z_.end(), 0.0);
    const double gl = s_.gamma * s_.lambda, alpha = s_.alpha;
    std::vector<TileCoder::Index> f(c_.tilings()), g(c_.tilings());
    Pick pk = select(ep.x, eps, rng, f);
    double ret = 0.0, q_old = 0.0;
    for (;;) {
      const auto out = p_.step(ep, pk.a);
      ret += out.reward;
      double q = 0.0;
      for (auto i : f) q += w[i];
      double delta = out.reward - q, q_next = 0.0;
      bool end = out.terminated;
      if (!out.terminated) {
        pk = select(ep.x, eps, rng, g);
        delta += s_.gamma * pk.target;
        q_next = pk.q;
        end = out.truncated;
      }
      if (a_ == TdAlgorithm::true_online_sarsa) {
        double zx = 0.0;
        for (auto i : f) zx += z_[i];
        for (auto& zi : z_) zi *= gl;
        for (auto i : f) z_[i] += 1.0 - alpha * gl * zx;
        for (std::size_t i = 0; i < w.size(); ++i) w[i] += alpha * (delta + q - q_old) * z_[i];
        for (auto i : f) w[i] -= alpha * (q - q_old);
        q_old = q_next;
      } else {
        for (auto i : f) z_[i] = s_.accumulating ? z_[i] + 1.0 : 1.0;
        for (std::size_t i = 0; i < w.size(); ++i) w[i] += alpha * delta * z_[i];
        if (!end) {
          if (a_ == TdAlgorithm::q_lambda && !pk.greedy)
            std::fill(z_.begin(), z_.end(), 0.0);
          else
            for (auto& zi : z_) zi *= gl;
        }
      }
      if (end) break;
      f = g;
    }
    return ret;
  }

  std::vector<double> q(std::span<const double> x) const {
    std::vector<std::uint64_t> sp(c_.tilings());
    c_.state_part(x, sp.data());
    memory_.find(sp.data());
    return q_at(sp.data());
  }

 private:
  std::vector<double> q_at(const std::uint64_t* sp) const {
    std::vector<double> out(c_.actions(), 0.0);
    std::vector<TileCoder::Index> f(c_.tilings());
    for (std::size_t a = 0; a < c_.actions(); ++a) {
      c_.features(sp, a, f.data());
      for (auto i : f) out[a] += w[i];
    }
    return out;
  }

  struct Pick {
    std::size_t a;
    double q, target;
    bool greedy;
  };
  Pick select(std::span<const double> x, double eps, Rng& rng, std::vector<TileCoder::Index>& f) {
    std::vector<std::uint64_t> sp(c_.tilings());
    c_.state_part(x, sp.data());
    memory_.assign(sp.data());  // (memory: groups) once per state, as the learner does
    const auto v = q_at(sp.data());
    const double best = *std::max_element(v.begin(), v.end());
    const double floor = best - tie_tolerance * (1.0 + std::fabs(best));
    std::vector<std::size_t> ties;
    for (std::size_t k = 0; k < v.size(); ++k)
      if (v[k] >= floor) ties.push_back(k);
    Pick p{};
    if (eps > 0.0 && rng.uniform() < eps)
      p.a = rng.below(c_.actions());
    else
      p.a = ties.size() > 1 ? ties[rng.below(ties.size())] : ties[0];
    p.q = v[p.a];
    p.greedy = v[p.a] >= floor;
    p.target = p.q;
    if (a_ == TdAlgorithm::q_lambda && !p.greedy) p.target = best;
    if (a_ == TdAlgorithm::expected_sarsa) {
      double mean_g = 0.0, mean = 0.0;
      for (auto k : ties) mean_g += v[k];
      mean_g /= static_cast<double>(ties.size());
      for (double y : v) mean += y / static_cast<double>(v.size());
      p.target = (1.0 - eps) * mean_g + eps * mean;
    }
    c_.features(sp.data(), p.a, f.data());
    return p;
  }

  const Problem& p_;
  const TileCoder& c_;
  TdSettings s_;
  TdAlgorithm a_;
  TileMemory memory_;

 public:
  std::vector<double> w;

 private:
  std::vector<double> z_;
};

struct Case {
  TdAlgorithm algo;
  double lambda, epsilon, alpha;
  bool accumulating;
  int horizon;
};

TdSettings settings_of(const Case& c) {
  TdSettings s;
  s.alpha = c.alpha / 8;
  s.gamma = 1.0;
  s.lambda = c.lambda;
  s.accumulating = c.accumulating;
  return s;
}

double max_abs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::fabs(x));
  return m;
}

double max_diff(const std::vector<double>& a, const std::vector<double>& b) {
  double m = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) m = std::max(m, std::fabs(a[i] - b[i]));
  return m;
}

class LazyTdVsNaive : public ::testing::TestWithParam<Case> {};

TEST_P(LazyTdVsNaive, SamePathsAndWeights) {
  const auto c = GetParam();
  auto p = test::mountain_car({"horizon=" + std::to_string(c.horizon)});
  const auto cfg = test::solver_config(*p);
  TileCoder coder(cfg.tiles, p->state_space(), p->actions());
  const auto s = settings_of(c);
  TdLearner lazy(*p, coder, s, c.algo);
  NaiveTd naive(*p, coder, s, c.algo);
  Rng starts(7), r1(8), r2(8);
  Episode e1 = p->make_episode(9), e2 = p->make_episode(9);
  std::vector<double> x0(2);
  for (int k = 0; k < 12; ++k) {
    p->sample_start(starts, x0);
    const double g1 = lazy.run_episode(e1, x0, c.epsilon, r1);
    const double g2 = naive.run_episode(e2, x0, c.epsilon, r2);
    ASSERT_EQ(g1, g2) << algorithm_name(c.algo) << ": episode " << k << " took a different path";
  }
  ASSERT_EQ(r1, r2);
  const double worst = max_diff(lazy.weights(), naive.w), scale = max_abs(naive.w);
  EXPECT_GT(scale, 1.0);
  EXPECT_LE(worst, 1e-12 * scale) << "max |w_lazy - w_naive| = " << worst << " with max |w| = " << scale;
  std::printf("%s lambda %.2f eps %.2f %s: %ld steps, %ld rebases, max |dw| %.3g (max |w| %.3g)\n",
              std::string(algorithm_name(c.algo)).c_str(), c.lambda, c.epsilon,
              c.accumulating ? "accumulating" : "replacing", lazy.stats().steps, lazy.stats().rebases, worst, scale);
}

constexpr auto Q = TdAlgorithm::q_lambda;
constexpr auto E = TdAlgorithm::expected_sarsa;
constexpr auto T = TdAlgorithm::true_online_sarsa;
INSTANTIATE_TEST_SUITE_P(Algorithms, LazyTdVsNaive,
                         ::testing::Values(Case{Q, 0.9, 0.1, 0.5, false, 5000}, Case{Q, 0.9, 0.2, 0.3, true, 5000},
                                           Case{Q, 0.95, 0.05, 0.5, false, 150}, Case{E, 0.0, 0.1, 0.5, false, 5000},
                                           Case{E, 0.9, 0.1, 0.5, false, 5000}, Case{E, 0.5, 0.2, 0.3, true, 400},
                                           Case{T, 0.9, 0.0, 0.5, false, 5000}, Case{T, 0.9, 0.1, 0.5, false, 5000},
                                           Case{T, 0.0, 0.1, 0.5, false, 5000}, Case{T, 1.0, 0.0, 0.2, false, 400},
                                           Case{T, 0.95, 0.05, 1.0, false, 150}));

/// Every learner (both trace kinds where it has them) over 8 seeded Mountain Car episodes: the lazy
/// learner takes the textbook one's paths and ends with its weights; `after` checks more per run.
void expect_every_learner_is_the_textbook_one(const Problem& p, const TileCoder& coder,
                                              const std::function<void(const TdLearner&)>& after = {}) {
  for (auto algo : {Q, E, T, TdAlgorithm::sarsa})
    for (bool acc : {false, true}) {
      if (acc && algo == T) continue;
      TdSettings s;
      s.alpha = 0.1 / 8;
      s.gamma = 1.0;
      s.lambda = 0.9;
      s.accumulating = acc;
      TdLearner lazy(p, coder, s, algo);
      NaiveTd naive(p, coder, s, algo);
      Rng starts(7), r1(8), r2(8);
      Episode e1 = p.make_episode(9), e2 = p.make_episode(9);
      std::vector<double> x0(2);
      for (int k = 0; k < 8; ++k) {
        p.sample_start(starts, x0);
        ASSERT_EQ(lazy.run_episode(e1, x0, 0.1, r1), naive.run_episode(e2, x0, 0.1, r2))
            << algorithm_name(algo) << " episode " << k;
      }
      if (after) after(lazy);
      const double worst = max_diff(lazy.weights(), naive.w), scale = max_abs(naive.w);
      EXPECT_GT(scale, 1.0);
      EXPECT_LE(worst, 1e-12 * scale) << algorithm_name(algo) << (acc ? " accumulating" : " replacing");
    }
}

TEST(LazyTdVsNaiveHashed, CollidingCellsWithinOneStep) {
  // A group hashed into 61 cells: the 8 tilings' features of one (state, action) often collide, so a
  // cell appears twice in x (x_i = 2); every learner must treat it as the textbook does.
  auto p = test::mountain_car({"horizon=400",
                               "solver.tiles=[{tilings: 8, hash: 61, variables: {position: {intervals: 8}, velocity: "
                               "{intervals: 8}, throttle: {intervals: 2}}}]"});
  const auto solver = p->make_solver();
  const auto& cfg = dynamic_cast<const TdSolver&>(*solver).config();
  TileCoder coder(cfg.tiles, p->state_space(), p->actions());
  ASSERT_TRUE(coder.hashed());
  {  // collisions within one feature vector do happen at this size
    std::vector<std::uint64_t> sp(coder.tilings());
    std::vector<TileCoder::Index> f(coder.tilings());
    const std::vector<double> x = {-0.5, 0.0};
    coder.state_part(x, sp.data());
    int with_duplicates = 0;
    for (std::size_t a = 0; a < coder.actions(); ++a) {
      coder.features(sp.data(), a, f.data());
      std::sort(f.begin(), f.end());
      with_duplicates += std::adjacent_find(f.begin(), f.end()) != f.end();
    }
    Rng r(5);
    for (int k = 0; k < 100; ++k) {
      const std::vector<double> y = {r.uniform(-1.2, 0.5), r.uniform(-0.07, 0.07)};
      coder.state_part(y, sp.data());
      coder.features(sp.data(), 0, f.data());
      std::sort(f.begin(), f.end());
      with_duplicates += std::adjacent_find(f.begin(), f.end()) != f.end();
    }
    EXPECT_GT(with_duplicates, 10);
  }
  expect_every_learner_is_the_textbook_one(*p, coder);
}

TEST(LazyTdVsNaiveMemory, FullIndexTable) {
  // A `memory:` group of 40 rows for 648 state cells: the table fills in the first episode, after
  // which cells share rows (within their tiling); every learner must still be the textbook one.
  auto p = test::mountain_car({"horizon=400",
                               "solver.tiles=[{tilings: 8, memory: 120, variables: {position: {intervals: 8}, "
                               "velocity: {intervals: 8}, throttle: {intervals: 2}}}]"});
  const auto solver = p->make_solver();
  const auto& cfg = dynamic_cast<const TdSolver&>(*solver).config();
  TileCoder coder(cfg.tiles, p->state_space(), p->actions());
  ASSERT_EQ(coder.memory_layout().size(), 1u);
  expect_every_learner_is_the_textbook_one(
      *p, coder, [](const TdLearner& lazy) { EXPECT_GT(lazy.memory().counts()[0].collisions, 1000u); });
}

// Runs `a` and Sarsa(lambda) side by side; returns max |dw| / max |w|.
double against_sarsa(TdAlgorithm a, TdSettings s, double epsilon, int episodes, bool expect_same = true) {
  auto p = test::mountain_car();
  const auto cfg = test::solver_config(*p);
  TileCoder coder(cfg.tiles, p->state_space(), p->actions());
  TdLearner td(*p, coder, s, a);
  TdLearner sarsa(*p, coder, s, TdAlgorithm::sarsa);
  Rng starts(3), r1(4), r2(4);
  Episode e1 = p->make_episode(5), e2 = p->make_episode(5);
  std::vector<double> x0(2);
  bool same_path = true;
  for (int k = 0; k < episodes; ++k) {
    p->sample_start(starts, x0);
    const double g1 = td.run_episode(e1, x0, epsilon, r1);
    const double g2 = sarsa.run_episode(e2, x0, epsilon, r2);
    if (expect_same) {
      EXPECT_EQ(g1, g2) << algorithm_name(a) << ": episode " << k;
    }
    same_path = same_path && g1 == g2;
  }
  if (expect_same) {
    EXPECT_EQ(r1, r2);
  }
  const double rel = max_diff(td.weights(), sarsa.weights()) / max_abs(sarsa.weights());
  std::printf("%s vs sarsa-lambda (lambda %.2f, eps %.2f): %s paths, max |dw| / max |w| = %.3g\n",
              std::string(algorithm_name(a)).c_str(), s.lambda, epsilon, same_path ? "same" : "different", rel);
  return rel;
}

TdSettings mc_settings(double lambda, bool accumulating = false, double alpha8 = 0.5) {
  TdSettings s;
  s.alpha = alpha8 / 8;
  s.gamma = 1.0;
  s.lambda = lambda;
  s.accumulating = accumulating;
  return s;
}

TEST(TdIdentities, QLambdaWithoutExplorationIsSarsaLambda) {
  // epsilon = 0: every action is greedy, so no trace is ever cut and max_a Q(S', a) = Q(S', A').
  EXPECT_LE(against_sarsa(Q, mc_settings(0.9), 0.0, 30), 1e-12);
  EXPECT_LE(against_sarsa(Q, mc_settings(0.8, true), 0.0, 20), 1e-12);
}

TEST(TdIdentities, ExpectedSarsaWithoutExplorationIsSarsa) {
  EXPECT_LE(against_sarsa(E, mc_settings(0.0), 0.0, 30), 1e-12);
  EXPECT_LE(against_sarsa(E, mc_settings(0.9), 0.0, 30), 1e-12);
}

TEST(TdIdentities, TrueOnlineWithLambdaZeroIsOneStepSarsa) {
  // z = x and w += alpha (delta + Q - Q_old) x - alpha (Q - Q_old) x = alpha delta x: for any epsilon.
  EXPECT_LE(against_sarsa(T, mc_settings(0.0), 0.0, 30), 1e-12);
  EXPECT_LE(against_sarsa(T, mc_settings(0.0), 0.1, 20), 1e-12);
}

TEST(TdIdentities, ExplorationMakesThemDiffer) {
  // Sanity: with exploration (and lambda > 0) the algorithms are really different.
  EXPECT_GT(against_sarsa(Q, mc_settings(0.9), 0.1, 10, false), 1e-6);
  EXPECT_GT(against_sarsa(E, mc_settings(0.9), 0.1, 10, false), 1e-6);
  EXPECT_GT(against_sarsa(T, mc_settings(0.9), 0.0, 10, false), 1e-6);
}

TEST(TrueOnline, HandComputedDutchTraces) {
  // One feature for every state and action (1 tiling of 1 x 1 tiles, throttle not tiled), two steps
  // of reward -1, the second at the horizon (bootstraps). alpha 0.25, gamma 0.9, lambda 0.5:
  //   step 1: Q = 0, Q' = 0, delta = -1, z = 1, w = alpha (delta + Q - Q_old) z - alpha (Q - Q_old) = -0.25
  //   step 2: Q = Q' = -0.25, delta = -1 + 0.9 (-0.25) + 0.25 = -0.975,
  //           z = 0.45 * 1 + (1 - 0.25 * 0.45 * 1) = 1.3375, Q_old = 0,
  //           w = -0.25 + 0.25 (-0.975 - 0.25) 1.3375 - 0.25 (-0.25) = -0.597109375
  // (replacing-trace Sarsa(lambda) gives -0.25 + 0.25 (-0.975) = -0.49375 instead).
  auto p = test::mountain_car(
      {"horizon=2", "solver.tiles=[{tilings: 1, variables: {position: {intervals: 1}, velocity: {intervals: 1}}}]"});
  const auto solver = p->make_solver();
  const auto& cfg = dynamic_cast<const TdSolver&>(*solver).config();
  TdSettings s;
  s.alpha = 0.25;
  s.gamma = 0.9;
  s.lambda = 0.5;
  TileCoder coder(cfg.tiles, p->state_space(), p->actions());
  ASSERT_EQ(coder.size(), 4u);  // (1 + 1) x (1 + 1) cells
  TdLearner to(*p, coder, s, T);
  TdLearner sarsa(*p, coder, s, TdAlgorithm::sarsa);
  Rng starts(1), r1(2), r2(2);
  Episode e1 = p->make_episode(3), e2 = p->make_episode(3);
  std::vector<double> x0(2);
  p->sample_start(starts, x0);
  EXPECT_EQ(to.run_episode(e1, x0, 0.0, r1), -2.0);
  EXPECT_EQ(sarsa.run_episode(e2, x0, 0.0, r2), -2.0);
  const auto i =
      static_cast<std::size_t>(std::max_element(to.weights().begin(), to.weights().end(),
                                                [](double a, double b) { return std::fabs(a) < std::fabs(b); }) -
                               to.weights().begin());
  EXPECT_NEAR(to.weights()[i], -0.597109375, 1e-15);
  EXPECT_NEAR(sarsa.weights()[i], -0.49375, 1e-15);
  for (std::size_t k = 0; k < 4; ++k)
    if (k != i) {
      EXPECT_EQ(to.weights()[k], 0.0);
    }
}

double mean_late_steps(TdAlgorithm a, double epsilon, double lambda) {
  auto p = test::mountain_car();
  const auto cfg = test::solver_config(*p);
  auto s = cfg.settings;
  s.lambda = lambda;
  TdLearner l(*p, TileCoder(cfg.tiles, p->state_space(), p->actions()), s, a);
  Rng starts(1), rng(2);
  Episode ep = p->make_episode(3);
  std::vector<double> x0(2);
  double first = 0, late = 0;
  for (int k = 0; k < 300; ++k) {
    p->sample_start(starts, x0);
    const long before = l.stats().steps;
    l.run_episode(ep, x0, epsilon, rng);
    const auto steps = static_cast<double>(l.stats().steps - before);
    if (k < 50) first += steps / 50;
    if (k >= 200) late += steps / 100;
  }
  std::printf("%s (epsilon %.2f, lambda %.2f): mean steps, episodes 1-50 %.1f, 201-300 %.1f\n",
              std::string(algorithm_name(a)).c_str(), epsilon, lambda, first, late);
  EXPECT_GT(first, late);
  return late;
}

TEST(TdMountainCar, QLambdaLearns) { EXPECT_LT(mean_late_steps(Q, 0.05, 0.9), 200.0); }
TEST(TdMountainCar, ExpectedSarsaLearns) { EXPECT_LT(mean_late_steps(E, 0.05, 0.0), 200.0); }
TEST(TdMountainCar, TrueOnlineSarsaLearns) { EXPECT_LT(mean_late_steps(T, 0.0, 0.9), 200.0); }

}  // namespace
}  // namespace mdp::rl
