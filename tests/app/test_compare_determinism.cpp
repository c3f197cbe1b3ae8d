// Two runs of the same compare write the same results.json apart from `timing_seconds` (issue 24):
// the budget-parity re-tunes count their budget in environment steps, so their evaluations, rows,
// statistics and every probability of improvement against them repeat. Before, they bought
// evaluations with measured CPU seconds (1,267 in one run, 1,278 in the next, on these settings).
#include <cmath>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "app_util.hpp"

namespace mdp::apptest {
namespace {

using nlohmann::json;

/// The cheapest compare that still re-tunes at parity: one seed, 60 episodes, 2 evaluations per
/// tuning, 10 training and 5 test scenarios.
json run_once(const std::filesystem::path& out) {
  const auto r =
      run_mdp(fmt::format("compare {} --out {} --quick --seeds 1 --threads 2 --no-alpha --no-optimal --tune-evals 2 "
                          "--set solver.episodes=60 --set scenarios.test.count=5 --set scenarios.train.count=10",
                          quote(cabin_file()), quote(out)));
  EXPECT_EQ(r.status, 0) << r.output;
  auto j = json::parse(slurp(out / "results.json"));
  j.erase("timing_seconds");
  return j;
}

TEST(CompareDeterminism, TwoRunsWriteTheSameResultsParityRowsIncluded) {
  if (sanitized()) GTEST_SKIP() << "two end-to-end compares: Release only";
  TempDir tmp("determinism");
  const auto a = run_once(tmp / "a");
  const auto b = run_once(tmp / "b");
  ASSERT_FALSE(a.is_null());

  // The parity budget: the learner tuning's steps at each controller's steps per evaluation.
  const auto& tc = a["tuning_cost"];
  const long budget = tc["rl@tuned"]["env_steps"].get<long>();
  int parity = 0;
  for (const auto& [row, c] : tc.items()) {
    if (c["kind"] != "parity") continue;
    ++parity;
    SCOPED_TRACE(row);
    EXPECT_EQ(c["budget_unit"], "env_steps");
    EXPECT_EQ(c["budget_env_steps"].get<long>(), budget);
    const auto first = tc[row.substr(0, row.size() - 7) + "@tuned"];
    const double per_eval = first["env_steps"].get<double>() / first["evaluations"].get<double>();
    EXPECT_DOUBLE_EQ(c["budget_per_evaluation_env_steps"].get<double>(), per_eval);
    const long evals = std::max(2L, std::lround(static_cast<double>(budget) / per_eval));
    EXPECT_EQ(c["budget_evaluations"].get<long>(), evals);
    EXPECT_LE(c["evaluations"].get<long>(), evals) << "(NLopt may converge before the budget is spent)";
  }
  EXPECT_EQ(parity, 3);

  // Everything else repeats, value for value (a diff names the first path that differs).
  const auto diff = json::diff(a, b);
  EXPECT_TRUE(diff.empty()) << diff.dump(1).substr(0, 2000);
}

}  // namespace
}  // namespace mdp::apptest
