// Issue 7, items 2 and 10 at the process level: two trainings with the same seed give
// byte-identical policy files and learning curves (also with another thread count); NLopt tuning
// with a seed is reproducible, and its budgets in evaluations and in time are honoured.
#include <gtest/gtest.h>

#include <chrono>
#include <regex>

#include "process.hpp"

using namespace mdp::reliability;

namespace {

std::vector<std::string> train(const std::filesystem::path& dir, const std::string& seed, const std::string& threads) {
  return {"train",        mountaincar().string(),
          "--out",        dir.string(),
          "--set",        "solver.episodes=15",
          "--set",        "horizon=400",
          "--set",        "scenarios.test.count=4",
          "--eval-every", "5",
          "--seed",       seed,
          "--threads",    threads,
          "--quiet"};
}

std::vector<std::string> tune(const std::filesystem::path& out, const std::string& seed, const std::string& evals,
                              const std::string& seconds = "0") {
  return {"tune",
          cabin().string(),
          "--controller",
          "bang-bang-air",
          "--out",
          out.string(),
          "--max-evals",
          evals,
          "--max-seconds",
          seconds,
          "--seed",
          seed,
          "--train-scenarios",
          "4",
          "--threads",
          "1",
          "--set",
          "horizon=60",
          "--no-test",
          "--quiet"};
}

long evaluations(const std::string& log) {
  static const std::regex re(R"(bang-bang-air: (\d+) evaluations)");
  std::smatch m;
  return std::regex_search(log, m, re) ? std::stol(m[1]) : -1;
}

}  // namespace

TEST(Determinism, SameSeedGivesIdenticalPolicyAndCurveBytes) {
  TempDir tmp("determinism");
  ASSERT_EQ(run_mdp(train(tmp / "a", "11", "1"), tmp / "a.log"), 0) << slurp(tmp / "a.log");
  ASSERT_EQ(run_mdp(train(tmp / "b", "11", "2"), tmp / "b.log"), 0) << slurp(tmp / "b.log");
  ASSERT_EQ(run_mdp(train(tmp / "c", "12", "1"), tmp / "c.log"), 0) << slurp(tmp / "c.log");
  const auto pa = slurp(tmp / "a/policy.bin"), pb = slurp(tmp / "b/policy.bin"), pc = slurp(tmp / "c/policy.bin");
  ASSERT_FALSE(pa.empty());
  EXPECT_TRUE(pa == pb) << "same seed, 1 and 2 threads: policy files differ";
  EXPECT_EQ(slurp(tmp / "a/learning_curve.csv"), slurp(tmp / "b/learning_curve.csv"));
  EXPECT_EQ(slurp(tmp / "a/resolved.yaml"), slurp(tmp / "b/resolved.yaml"));
  EXPECT_FALSE(pa == pc) << "another seed must give another policy";
}

TEST(Tuning, SameSeedGivesIdenticalFiles) {
  TempDir tmp("tune");
  ASSERT_EQ(run_mdp(tune(tmp / "a.yaml", "5", "30"), tmp / "a.log"), 0) << slurp(tmp / "a.log");
  ASSERT_EQ(run_mdp(tune(tmp / "b.yaml", "5", "30"), tmp / "b.log"), 0) << slurp(tmp / "b.log");
  const auto a = slurp(tmp / "a.yaml");
  ASSERT_FALSE(a.empty());
  EXPECT_EQ(a, slurp(tmp / "b.yaml"));
}

TEST(Tuning, EvaluationBudgetIsHonoured) {
  TempDir tmp("tune-evals");
  for (const char* budget : {"7", "25"}) {
    const auto log = tmp / (std::string(budget) + ".log");
    ASSERT_EQ(run_mdp(tune(tmp / "t.yaml", "5", budget), log), 0) << slurp(log);
    const long n = evaluations(slurp(log));
    EXPECT_GT(n, 0) << slurp(log);
    EXPECT_LE(n, std::stol(budget)) << slurp(log);
    std::printf("[ figure ] --max-evals %s: %ld evaluations\n", budget, n);
  }
}

TEST(Tuning, TimeBudgetIsHonoured) {
  TempDir tmp("tune-time");
  const double budget = 1.0;
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(run_mdp(tune(tmp / "t.yaml", "5", "1000000", "1"), tmp / "log"), 0) << slurp(tmp / "log");
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_NE(slurp(tmp / "log").find("stopped by time"), std::string::npos) << slurp(tmp / "log");
  // The budget plus loading and one evaluation in flight (generous under sanitizers).
  EXPECT_LT(wall, budget + (sanitized() ? 20.0 : 5.0)) << slurp(tmp / "log");
  std::printf("[ figure ] --max-seconds 1: stopped by time, %.2f s wall for the whole command\n", wall);
}
