// mdp::stats against hand-computed values, the bootstrap's coverage of a known mean, and the
// stratification over seeds (libmdp/include/mdp/stats.hpp, docs/statistics.md).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "mdp/error.hpp"
#include "mdp/rng.hpp"
#include "mdp/stats.hpp"
#include "test_util.hpp"

using namespace mdp;
using namespace mdp::stats;
using mdp::test::error_of;

namespace {

constexpr double nan_v = std::numeric_limits<double>::quiet_NaN();

bool sanitized() {
  const char* v = std::getenv("MDP_SANITIZED");
  return v && std::string(v) == "1";
}

/// Standard normal by Box-Muller from mdp::Rng (portable, unlike std::normal_distribution).
double normal(Rng& rng) {
  const double u1 = 1.0 - rng.uniform(), u2 = rng.uniform();  // u1 in (0, 1]
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

}  // namespace

TEST(Stats, MeanMedianOfSmallSamples) {
  const std::vector<double> odd{5, 1, 4}, even{7, 1, 3, 10};
  EXPECT_DOUBLE_EQ(mean(odd), 10.0 / 3);
  EXPECT_EQ(median(odd), 4.0);   // sorted 1 4 5
  EXPECT_EQ(median(even), 5.0);  // sorted 1 3 7 10: (3 + 7) / 2
  EXPECT_EQ(median(std::vector<double>{2}), 2.0);
  EXPECT_EQ(to_string(Statistic::optimality_gap), "optimality_gap");
  EXPECT_EQ(to_string(Statistic::iqm), "iqm");
}

TEST(Stats, InterquartileMeanTrimsAQuarterEachSide) {
  // 1..8: floor(8/4) = 2 dropped each side, mean of 3 4 5 6 = 4.5.
  std::vector<double> x{8, 3, 1, 6, 2, 7, 5, 4};
  EXPECT_EQ(iqm(x), 4.5);
  // n = 10: floor(2.5) = 2 dropped each side: 1 2 | 3 4 5 6 7 100 | 200 300 -> (3+4+5+6+7+100)/6 = 125/6.
  std::vector<double> ten{300, 7, 1, 100, 3, 200, 5, 2, 6, 4};
  EXPECT_DOUBLE_EQ(iqm(ten), 125.0 / 6);
  // n = 3: nothing dropped, the mean. n = 5: one dropped each side: 2 3 4 -> 3.
  EXPECT_DOUBLE_EQ(iqm(std::vector<double>{1, 2, 9}), 4.0);
  EXPECT_EQ(iqm(std::vector<double>{9, 2, 3, 4, -50}), 3.0);
  // Ties straddling the cut: 0 0 | 0 1 1 1 | 1 1 -> 3/4 (the kept copies of each tied value count).
  EXPECT_EQ(iqm(std::vector<double>{1, 0, 1, 0, 1, 1, 0, 1}), 0.75);
  EXPECT_EQ(iqm(std::vector<double>{2, 2, 2, 2, 2}), 2.0);
}

TEST(Stats, OptimalityGapIsTheMeanShortfall) {
  const std::vector<double> x{0.5, 1.2, 0.9};
  EXPECT_DOUBLE_EQ(optimality_gap(x), (0.5 + 0 + 0.1) / 3);
  EXPECT_DOUBLE_EQ(optimality_gap(x, 2.0), (1.5 + 0.8 + 1.1) / 3);
  EXPECT_DOUBLE_EQ(statistic(Statistic::optimality_gap, x), (0.5 + 0 + 0.1) / 3);
}

TEST(Stats, RunsArePooledOverSeeds) {
  const Runs runs{{1, 2, 3, 4}, {5, 6, 7, 8}};
  EXPECT_EQ(statistic(Statistic::mean, runs), 4.5);
  EXPECT_EQ(statistic(Statistic::median, runs), 4.5);
  EXPECT_EQ(statistic(Statistic::iqm, runs), 4.5);  // 3..6
  // Ragged seeds pool to 1 2 | 3 5 6 7 | 8 100: 21 / 4.
  EXPECT_EQ(statistic(Statistic::iqm, Runs{{1, 2, 3}, {100, 5, 6, 7, 8}}), 5.25);
}

TEST(Stats, BootstrapIsDeterministicForTheSeed) {
  Rng rng(3);
  Runs runs(5, std::vector<double>(30));
  for (auto& seed : runs)
    for (auto& v : seed) v = rng.uniform();
  for (Statistic s : {Statistic::mean, Statistic::median, Statistic::iqm, Statistic::optimality_gap}) {
    const Interval a = bootstrap(runs, s, {500, 11, 0.95}), b = bootstrap(runs, s, {500, 11, 0.95});
    const Interval c = bootstrap(runs, s, {500, 12, 0.95});
    EXPECT_EQ(a.estimate, b.estimate) << to_string(s);
    EXPECT_EQ(a.lo, b.lo) << to_string(s);
    EXPECT_EQ(a.hi, b.hi) << to_string(s);
    EXPECT_EQ(a.estimate, c.estimate) << to_string(s);  // the estimate is on the data
    EXPECT_TRUE(a.lo != c.lo || a.hi != c.hi) << to_string(s);
    EXPECT_LE(a.lo, a.estimate) << to_string(s);
    EXPECT_GE(a.hi, a.estimate) << to_string(s);
    EXPECT_EQ(a.estimate, statistic(s, runs)) << to_string(s);
  }
}

TEST(Stats, BootstrapIntervalPinnedAcrossPlatforms) {
  // Pins the resampling scheme and the generator: these bits must be the same on every platform.
  const Runs runs{{0.1, 0.7, 0.3, 0.9}, {0.2, 0.4, 0.8, 0.6}, {0.5, 0.35, 0.65, 0.05}};
  const Interval i = bootstrap(runs, Statistic::iqm, {200, 7, 0.9});
  std::printf("pinned iqm interval: %a %a %a\n", i.estimate, i.lo, i.hi);
  // 12 values, 3 dropped each side: (.3 + .35 + .4 + .5 + .6 + .65) / 6 = 2.8 / 6.
  EXPECT_DOUBLE_EQ(i.estimate, 2.8 / 6);
  EXPECT_EQ(i.lo, 0x1.3b4e81b4e81b5p-2);
  EXPECT_EQ(i.hi, 0x1.55c28f5c28f59p-1);
}

TEST(Stats, PercentileBootstrapCoversAKnownMean) {
  // n = 200 standard normal draws per replication; the 95 % interval of the mean should contain 0 in
  // 95 % of replications, up to 3 Monte-Carlo standard errors.
  const int replications = sanitized() ? 500 : 2000, n = 200;
  const auto start = std::chrono::steady_clock::now();
  int covered = 0;
  Runs runs(1, std::vector<double>(n));
  for (int rep = 0; rep < replications; ++rep) {
    Rng rng(derive_seed(2021, static_cast<std::uint64_t>(rep)));
    for (auto& v : runs[0]) v = normal(rng);
    const Interval i = bootstrap(runs, Statistic::mean, {1000, static_cast<std::uint64_t>(rep), 0.95});
    covered += i.lo <= 0.0 && 0.0 <= i.hi;
  }
  const double rate = static_cast<double>(covered) / replications;
  const double tolerance = 3 * std::sqrt(0.95 * 0.05 / replications);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf(
      "[ figure ] bootstrap 95%% interval of the mean, n = %d normal draws, 1000 resamples: covered %d of %d "
      "(%.4f; 0.95 +- %.4f) in %.2f s\n",
      n, covered, replications, rate, tolerance, seconds);
  EXPECT_NEAR(rate, 0.95, tolerance);
}

TEST(Stats, BootstrapResamplesSeedsNotOnlyScenarios) {
  // Seed 0 scores 0 everywhere, seed 1 scores 1: a resample drawing one seed twice has mean 0 or 1
  // (probability 1/4 each), so the 95 % interval reaches both ends.
  const Runs two{std::vector<double>(100, 0.0), std::vector<double>(100, 1.0)};
  const Interval wide = bootstrap(two, Statistic::mean, {2000, 5, 0.95});
  EXPECT_EQ(wide.estimate, 0.5);
  EXPECT_EQ(wide.lo, 0.0);
  EXPECT_EQ(wide.hi, 1.0);
  // The same 200 values as one seed: scenario resampling only, half-width about 1.96 * 0.5 / sqrt(200) = 0.07.
  Runs one{two[0]};
  one[0].insert(one[0].end(), two[1].begin(), two[1].end());
  const Interval narrow = bootstrap(one, Statistic::mean, {2000, 5, 0.95});
  EXPECT_EQ(narrow.estimate, 0.5);
  EXPECT_GT(narrow.lo, 0.4);
  EXPECT_LT(narrow.hi, 0.6);
  EXPECT_LT(narrow.lo, 0.5);
  EXPECT_GT(narrow.hi, 0.5);
}

TEST(Stats, ProbabilityOfImprovementExtremes) {
  const Runs x{{5, 6, 7}, {5.5, 6.5, 7.5}}, y{{1, 2, 3}, {1.5, 2.5, 3.5}};
  for (bool paired : {true, false}) {
    const Interval better = probability_of_improvement(x, y, paired, {500, 1, 0.95});
    EXPECT_EQ(better.estimate, 1.0);
    EXPECT_EQ(better.lo, 1.0);
    EXPECT_EQ(better.hi, 1.0);
    const Interval same = probability_of_improvement(x, x, paired, {500, 1, 0.95});
    EXPECT_EQ(same.estimate, 0.5);
    const Interval worse = probability_of_improvement(y, x, paired, {500, 1, 0.95});
    EXPECT_EQ(worse.hi, 0.0);
  }
}

TEST(Stats, ProbabilityOfImprovementHandCounts) {
  // 2 seeds x 3 scenarios. Paired, per scenario over the 4 seed pairs:
  //   scenario 0: x {1, 3} vs y {2, 0}: 1>0, 3>2, 3>0 -> 3/4
  //   scenario 1: x {2, 0} vs y {2, 1}: 2=2 (1/2), 2>1 -> 1.5/4
  //   scenario 2: x {3, 3} vs y {1, 4}: 3>1 twice -> 2/4
  //   mean (0.75 + 0.375 + 0.5) / 3 = 1.625 / 3.
  // Unpaired over the 36 pooled pairs: x=1 beats {0} and ties {1, 1}: 2; x=2 beats {1, 0, 1}, ties
  // {2, 2}: 4; each of three x=3 beats 5: 15; x=0 ties {0}: 0.5 -> 21.5 / 36.
  const Runs x{{1, 2, 3}, {3, 0, 3}}, y{{2, 2, 1}, {0, 1, 4}};
  const Interval paired = probability_of_improvement(x, y, true, {1000, 3, 0.95});
  EXPECT_DOUBLE_EQ(paired.estimate, 1.625 / 3);
  EXPECT_LE(paired.lo, paired.estimate);
  EXPECT_GE(paired.hi, paired.estimate);
  const Interval unpaired = probability_of_improvement(x, y, false, {1000, 3, 0.95});
  EXPECT_DOUBLE_EQ(unpaired.estimate, 21.5 / 36);
  EXPECT_LE(unpaired.lo, unpaired.estimate);
  EXPECT_GE(unpaired.hi, unpaired.estimate);
  // Pairing is by scenario: y with its scenarios shuffled changes the paired figure, not the unpaired.
  const Runs y_shuffled{{1, 2, 2}, {4, 0, 1}};
  EXPECT_NE(probability_of_improvement(x, y_shuffled, true, {10, 3, 0.95}).estimate, paired.estimate);
  EXPECT_DOUBLE_EQ(probability_of_improvement(x, y_shuffled, false, {10, 3, 0.95}).estimate, 21.5 / 36);
}

TEST(Stats, PerformanceProfileCountsRunsAboveTau) {
  // Pooled 0.1 0.3 0.5 0.5 0.9 1.2: > 0: 6, > 0.5: 2 (0.9, 1.2), > 1: 1, > 1.5: 0 of 6.
  const Runs scores{{0.1, 0.5, 0.9}, {0.3, 0.5, 1.2}};
  const std::vector<double> taus{0.0, 0.5, 1.0, 1.5};
  const Profile p = performance_profile(scores, taus, {500, 2, 0.95});
  ASSERT_EQ(p.tau, taus);
  ASSERT_EQ(p.fraction.size(), 4u);
  EXPECT_EQ(p.fraction[0].estimate, 1.0);
  EXPECT_DOUBLE_EQ(p.fraction[1].estimate, 2.0 / 6);
  EXPECT_DOUBLE_EQ(p.fraction[2].estimate, 1.0 / 6);
  EXPECT_EQ(p.fraction[3].estimate, 0.0);
  EXPECT_EQ(p.fraction[0].lo, 1.0);  // every resample of values all above 0
  EXPECT_EQ(p.fraction[3].hi, 0.0);
}

TEST(Stats, PerformanceProfileIsMonotoneWithBands) {
  Rng rng(9);
  Runs scores(5, std::vector<double>(50));
  for (auto& seed : scores)
    for (auto& v : seed) v = rng.uniform() * rng.uniform() * 2;
  const std::vector<double> taus = linspace(0, 2, 41);
  const Profile p = performance_profile(scores, taus, {1000, 4, 0.95});
  for (std::size_t t = 0; t < taus.size(); ++t) {
    const Interval& f = p.fraction[t];
    EXPECT_LE(f.lo, f.estimate) << "tau " << taus[t];
    EXPECT_GE(f.hi, f.estimate) << "tau " << taus[t];
    if (t == 0) continue;
    // Each resample's fraction is non-increasing in tau, so its quantiles are too.
    EXPECT_LE(f.estimate, p.fraction[t - 1].estimate) << "tau " << taus[t];
    EXPECT_LE(f.lo, p.fraction[t - 1].lo) << "tau " << taus[t];
    EXPECT_LE(f.hi, p.fraction[t - 1].hi) << "tau " << taus[t];
  }
  EXPECT_GT(p.fraction[10].hi - p.fraction[10].lo, 0.0);
  EXPECT_EQ(p.fraction.back().estimate, 0.0);  // all scores < 2
}

TEST(Stats, LinspaceIsInclusive) {
  const auto v = linspace(0.0, 1.0, 5);
  ASSERT_EQ(v.size(), 5u);
  EXPECT_EQ(v[0], 0.0);
  EXPECT_EQ(v[2], 0.5);
  EXPECT_EQ(v[4], 1.0);
  EXPECT_EQ(linspace(0.1, 0.7, 7).back(), 0.7);
}

TEST(Stats, BadInputsNameTheProblem) {
  const Runs ok{{1, 2}, {3, 4}};
  const BootstrapOptions o{};
  auto has = [](const std::string& msg, const std::string& part) {
    EXPECT_NE(msg.find(part), std::string::npos) << "message: " << msg << "\nexpected: " << part;
  };
  has(error_of([] { mean(std::vector<double>{}); }), "x is empty");
  has(error_of([] { iqm(std::vector<double>{1, nan_v}); }), "x[1] is NaN");
  has(error_of([] { optimality_gap(std::vector<double>{1}, nan_v); }), "threshold is NaN");
  has(error_of([&] { bootstrap(Runs{}, Statistic::mean, o); }), "empty runs");
  has(error_of([&] { bootstrap(Runs{{1}, {}}, Statistic::mean, o); }), "seed 1 has no scenarios");
  has(error_of([&] { bootstrap(Runs{{1, 2}, {3, nan_v}}, Statistic::mean, o); }), "runs[1][1] is NaN");
  has(error_of([&] { bootstrap(ok, Statistic::mean, {0, 0, 0.95}); }), "resamples must be >= 1");
  has(error_of([&] { bootstrap(ok, Statistic::mean, {10, 0, 0.0}); }), "confidence must lie in (0, 1)");
  has(error_of([&] { bootstrap(ok, Statistic::mean, {10, 0, 1.0}); }), "confidence must lie in (0, 1)");
  has(error_of([&] { bootstrap(ok, Statistic::mean, {10, 0, nan_v}); }), "confidence must lie in (0, 1)");
  has(error_of([&] { probability_of_improvement(Runs{{1, 2}, {3}}, ok, true, o); }), "seeds of different lengths");
  has(error_of([&] { probability_of_improvement(ok, Runs{{1, 2, 3}}, true, o); }), "seeds of different lengths");
  has(error_of([&] { probability_of_improvement(ok, Runs{}, false, o); }), "y has no seeds");
  has(error_of([&] { performance_profile(ok, std::vector<double>{nan_v}, o); }), "taus[0] is NaN");
  has(error_of([] { linspace(0, 1, 1); }), "n >= 2");
  // Infinities of both signs make resampled means NaN, which cannot be ordered.
  const double inf = std::numeric_limits<double>::infinity();
  has(error_of([&] { bootstrap(Runs{{inf, -inf}}, Statistic::mean, o); }), "resampled statistic is NaN");
  // Unpaired comparisons do not need equal lengths.
  EXPECT_NO_THROW(probability_of_improvement(Runs{{1, 2}, {3}}, ok, false, {10, 0, 0.95}));
}
