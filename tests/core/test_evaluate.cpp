// evaluate(), aggregate(), parallel_for(): results independent of the thread count, CIs checked
// against a hand computation, worker exceptions reach the caller.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

#include "mdp/controller_spec.hpp"
#include "mdp/evaluate.hpp"
#include "mdp/parallel.hpp"
#include "mdp/plugins/all.hpp"
#include "test_plugins.hpp"
#include "test_util.hpp"

using namespace mdp;

namespace {

// A controller whose choice depends on the observation only (so any clone acts the same).
struct Bang final : Controller {
  std::size_t act(const Observation& o) override { return o.state[0] > 0 ? 0 : 2; }
  std::unique_ptr<Controller> clone() const override { return std::make_unique<Bang>(*this); }
};

bool bitwise_equal(const EvalSummary& a, const EvalSummary& b) {
  if (a.scenarios.size() != b.scenarios.size()) return false;
  for (std::size_t i = 0; i < a.scenarios.size(); ++i) {
    const auto& x = a.scenarios[i].values;
    const auto& y = b.scenarios[i].values;
    if (x.size() != y.size() || std::memcmp(x.data(), y.data(), x.size() * sizeof(double)) != 0) return false;
  }
  return true;
}

}  // namespace

TEST(Evaluate, SameResultsWithOneThreadAndAllCores) {
  Registry reg;
  register_all_plugins(reg);
  mdp::test::register_test_plugins(reg);
  // Noisy transitions draw from the episode's generator: per-scenario seeding is what is tested.
  auto p = Problem::load_string(mdp::test::drift_problem("{type: test-drift, noise: 0.05}", "{type: test-reward}",
                                                         "scenarios: {test: {count: 64, seed: 5}}\n"),
                                "drift.yaml", reg);
  Bang c;
  const auto one = evaluate(*p, c, "bang", p->test_scenarios(), 1);
  const auto all = evaluate(*p, c, "bang", p->test_scenarios(), 0);
  const auto odd = evaluate(*p, c, "bang", p->test_scenarios(), 7);
  EXPECT_TRUE(bitwise_equal(one, all));
  EXPECT_TRUE(bitwise_equal(one, odd));
  ASSERT_EQ(one.scenarios.size(), 64u);
  // The noise matters (otherwise the test proves nothing): scenarios differ from a noise-free run.
  auto q = Problem::load_string(mdp::test::drift_problem("{type: test-drift}", "{type: test-reward}",
                                                         "scenarios: {test: {count: 64, seed: 5}}\n"),
                                "drift.yaml", reg);
  EXPECT_FALSE(bitwise_equal(one, evaluate(*q, c, "bang", q->test_scenarios(), 1)));
  for (std::size_t f = 0; f < one.aggregates.size(); ++f) {
    EXPECT_EQ(one.aggregates[f].mean, all.aggregates[f].mean);
    EXPECT_EQ(one.aggregates[f].ci95, all.aggregates[f].ci95);
  }
}

TEST(Evaluate, MountainCarFiguresAndNames) {
  Registry reg;
  register_all_plugins(reg);
  auto p = Problem::load(mdp::test::mountaincar_file(), reg, {parse_override("horizon=200")});
  auto c = make_controller(*p, "coast");
  const auto s = evaluate(*p, *c.controller, c.name, p->test_scenarios(), 0);
  EXPECT_EQ(s.figure_names, (std::vector<std::string>{"mean_reward", "return", "steps", "r_step", "final_position"}));
  EXPECT_EQ(s.at("return").mean, -200.0);  // coasting never reaches the goal: every episode is truncated
  EXPECT_EQ(s.at("return").ci95, 0.0);
  EXPECT_EQ(s.at("steps").mean, 200.0);
  EXPECT_THROW(s.index("nope"), Error);
}

TEST(Aggregate, MatchesAHandComputedStudentTInterval) {
  const std::vector<double> v{1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  const auto a = aggregate(v);
  // mean 5.5; sample variance 82.5 / 9; t(0.975, 9) = 2.262157 (tables give 2.262).
  const double sd = std::sqrt(82.5 / 9.0);
  EXPECT_DOUBLE_EQ(a.mean, 5.5);
  EXPECT_DOUBLE_EQ(a.stddev, sd);
  EXPECT_NEAR(a.ci95, 2.262157 * sd / std::sqrt(10.0), 1e-6);
  EXPECT_NEAR(a.ci95 / (sd / std::sqrt(10.0)), 2.262, 5e-4);
  // n = 2: t(0.975, 1) = 12.7062.
  const std::vector<double> two{0, 1};
  EXPECT_NEAR(aggregate(two).ci95, 12.7062 * std::sqrt(0.5) / std::sqrt(2.0), 1e-4);
  const std::vector<double> single{3};
  EXPECT_EQ(aggregate(single).mean, 3.0);
  EXPECT_EQ(aggregate(single).ci95, 0.0);
  EXPECT_EQ(aggregate(std::vector<double>{}).mean, 0.0);
}

TEST(ParallelFor, EachIndexExactlyOnce) {
  for (int threads : {1, 2, 3, 8, 0}) {
    std::vector<std::atomic<int>> hits(1000);
    parallel_for(hits.size(), threads, [&](std::size_t i, int w) {
      EXPECT_GE(w, 0);
      hits[i].fetch_add(1);
    });
    for (const auto& h : hits) EXPECT_EQ(h.load(), 1) << threads;
  }
  parallel_for(0, 4, [](std::size_t, int) { ADD_FAILURE() << "called for n = 0"; });
}

TEST(ParallelFor, ExceptionsReachTheCallerAndStopTheWork) {
  // The other items sleep, so the throwing worker gets the CPU and the test does not race it: with
  // the work abandoned, a few dozen items run; without, all 2,000 (0.1 s on 4 threads). Trivial
  // items could all finish while a sanitizer build is still unwinding the exception.
  constexpr int n = 2000;
  for (int threads : {1, 4}) {
    std::atomic<int> calls{0};
    try {
      parallel_for(n, threads, [&](std::size_t i, int) {
        calls.fetch_add(1);
        if (i == 37) throw NumericError("scenario 37 diverged");
        std::this_thread::sleep_for(std::chrono::microseconds(200));
      });
      ADD_FAILURE() << "no exception";
    } catch (const NumericError& e) {
      EXPECT_STREQ(e.what(), "scenario 37 diverged");
    }
    EXPECT_LT(calls.load(), n) << threads;  // the remaining work was abandoned
    if (threads == 1) {
      EXPECT_EQ(calls.load(), 38);  // in order: the items up to and including the throwing one
    }
  }
  // The first of several exceptions wins; the type survives.
  EXPECT_THROW(parallel_for(50, 4,
                            [](std::size_t i, int) {
                              if (i % 2) throw std::out_of_range("odd");
                            }),
               std::out_of_range);
}

TEST(ParallelFor, ExceptionsFromEvaluateCarryTheMessage) {
  Registry reg;
  register_all_plugins(reg);
  mdp::test::register_test_plugins(reg);
  auto p = Problem::load_string(mdp::test::drift_problem("{type: test-drift, nan_at: 3}"), "drift.yaml", reg);
  Bang c;
  for (int threads : {1, 4}) {
    const auto msg = mdp::test::error_of([&] { evaluate(*p, c, "bang", p->test_scenarios(), threads); });
    EXPECT_NE(msg.find("step 2: state 'x' became nan"), std::string::npos) << msg;
  }
}
