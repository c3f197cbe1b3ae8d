// mdp sweep end to end: a tiny grid, then resumability (a second run redoes nothing; a run after
// one point's result was removed redoes that point only, and the outputs come out the same bytes).
#include <chrono>
#include <map>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "app_util.hpp"

namespace mdp::apptest {
namespace {

using nlohmann::json;

std::map<std::filesystem::path, std::filesystem::file_time_type> done_files(const std::filesystem::path& out) {
  std::map<std::filesystem::path, std::filesystem::file_time_type> m;
  for (const auto& e : std::filesystem::recursive_directory_iterator(out / "points"))
    if (e.path().filename() == "done.json") m[e.path()] = std::filesystem::last_write_time(e.path());
  return m;
}

TEST(Sweep, TinyGridIsResumable) {
  TempDir tmp("sweep");
  const auto out = tmp / "out";
  const std::string args = fmt::format(
      "sweep {} --grid solver.alpha=0.01,0.02 --grid solver.lambda=0.9,0.98 --seeds 2 --threads 2 --eval-every 20 "
      "--set solver.episodes={} --set scenarios.test.count=5 --out {}",
      quote(cabin_file()), sanitized() ? 20 : 40, quote(out));
  const auto r1 = run_mdp(args);
  ASSERT_EQ(r1.status, 0) << r1.output;
  const auto j = json::parse(slurp(out / "sweep.json"), nullptr, false);
  ASSERT_FALSE(j.is_discarded());
  ASSERT_EQ(j["points"].size(), 4u);  // 2 x 2 grid
  for (const auto& p : j["points"]) {
    EXPECT_EQ(p["seeds"], 2);
    EXPECT_EQ(p["runs"].size(), 2u);
    EXPECT_TRUE(p["figures"]["mean_reward"]["mean"].is_number()) << p.dump();
  }
  EXPECT_EQ(lines_of(slurp(out / "sweep.csv")).size(), 5u);  // header + 4 points
  auto before = done_files(out);
  ASSERT_EQ(before.size(), 8u);  // 4 points x 2 seeds
  const auto sweep_json = slurp(out / "sweep.json"), sweep_csv = slurp(out / "sweep.csv");

  // Second run: every job is read back, none is redone.
  const auto r2 = run_mdp(args);
  ASSERT_EQ(r2.status, 0) << r2.output;
  EXPECT_EQ(done_files(out), before) << "a finished job was redone";
  EXPECT_EQ(slurp(out / "sweep.json"), sweep_json);
  EXPECT_EQ(slurp(out / "sweep.csv"), sweep_csv);

  // Remove one job's result: only that job runs again, and it comes out the same.
  const auto victim = before.begin()->first;
  const auto victim_figures = json::parse(slurp(victim))["figures"];
  std::filesystem::remove(victim);
  const auto r3 = run_mdp(args);
  ASSERT_EQ(r3.status, 0) << r3.output;
  auto after = done_files(out);
  ASSERT_EQ(after.size(), before.size());
  for (const auto& [f, t] : before)
    if (f != victim) {
      EXPECT_EQ(after[f], t) << f << " was redone";
    }
  EXPECT_EQ(json::parse(slurp(victim))["figures"], victim_figures) << "the redone job differs";  // (its timing may)
  EXPECT_EQ(slurp(out / "sweep.json"), sweep_json);
}

TEST(Sweep, BadGridFailsBeforeTraining) {
  TempDir tmp("sweep-bad");
  const auto r = run_mdp(fmt::format("sweep {} --grid solver.no_such_key=1,2 --set solver.episodes=5 --out {}",
                                     quote(cabin_file()), quote(tmp / "out")));
  EXPECT_NE(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("no_such_key"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(tmp / "out" / "points"));
}

// A solver parameter's grid values are checked against the range the solver declares (parameters()).
TEST(Sweep, SolverParameterOutsideItsDeclaredRangeFailsBeforeTraining) {
  TempDir tmp("sweep-range");
  const auto sweep = [&](const std::string& grid) {
    return run_mdp(fmt::format("sweep {} --grid {} --set solver.episodes=5 --out {}", quote(cabin_file()), grid,
                               quote(tmp / "out")));
  };
  auto r = sweep("solver.lambda=0.9,1.5");
  EXPECT_NE(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("--grid solver.lambda=0.9,1.5: 1.5 is out of range; sarsa-lambda's parameter 'lambda'"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("takes 0 to 1"), std::string::npos) << r.output;
  r = sweep("solver.episodes=10,12.5");
  EXPECT_NE(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("12.5 is not a whole number"), std::string::npos) << r.output;
  r = sweep("solver.alpha=0.01,fast");
  EXPECT_NE(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("'fast' is not a number"), std::string::npos) << r.output;
  r = sweep("solver.lamda=0.9");  // not a parameter nor a key: the configuration's did-you-mean
  EXPECT_NE(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("solver.lamda"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("did you mean 'solver.lambda'"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(tmp / "out" / "points"));
}

}  // namespace
}  // namespace mdp::apptest
