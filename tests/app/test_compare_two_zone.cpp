// `mdp compare examples/cabin/two-zone.yaml --quick` (issue 25): a multi-zone cabin gets untuned and
// tuned rows for its zoned controllers (each driving both zones' flows), learned rows and the
// stated reason it has no reference, grouped into the four laws' families by their declarations.
#include <map>
#include <set>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "app_util.hpp"

namespace mdp::apptest {
namespace {

using nlohmann::json;

TEST(CompareTwoZone, QuickRunGivesZonedTunedAndLearnedRowsAndSaysWhyNoOracle) {
  if (sanitized()) GTEST_SKIP() << "an end-to-end compare: Release only";
  TempDir tmp("two-zone");
  const auto out = tmp / "out";
  const auto r =
      run_mdp(fmt::format("compare {} --out {} --quick --seeds 1 --threads 2 --no-alpha --tune-evals 4 --parity 0 "
                          "--set solver.episodes=100 --set scenarios.test.count=10 --set scenarios.train.count=10",
                          quote(source_dir() / "examples/cabin/two-zone.yaml"), quote(out)));
  ASSERT_EQ(r.status, 0) << r.output;
  const auto j = json::parse(slurp(out / "results.json"));
  std::map<std::string, json> rows;
  for (const auto& c : j["controllers"]) rows[c["name"].get<std::string>()] = c;
  for (const char* law : {"bang-bang", "proportional", "commercial", "fuzzy"})
    for (const char* s : {"air", "avg", "et"}) {
      const auto name = fmt::format("{}-{}", law, s);
      ASSERT_TRUE(rows.count(name)) << name;
      ASSERT_TRUE(rows.count(name + "@tuned")) << name;
      EXPECT_EQ(rows[name]["kind"], "controller");
      EXPECT_EQ(rows[name + "@tuned"]["kind"], "tuned");
    }
  EXPECT_EQ(rows["rl"]["kind"], "learned_mean");
  EXPECT_EQ(rows["rl-seed1"]["kind"], "learned");
  EXPECT_EQ(rows["rl@tuned"]["kind"], "learned_mean");  // two-zone.yaml declares solver.tune
  // No reference: the DP grid over three moving temperatures is past compare's budget, and says so.
  EXPECT_FALSE(rows.count("optimal"));
  ASSERT_TRUE(j.contains("optimal_missing")) << r.output;
  EXPECT_NE(j["optimal_missing"].get<std::string>().find("T_f×26 × T_r×26 × T_m×26"), std::string::npos)
      << j["optimal_missing"];
  EXPECT_NE(slurp(out / "table.md").find("No `optimal` row: "), std::string::npos);
  // The relative-improvement table groups rows by their declared family (the law), not by name.
  std::set<std::string> families;
  for (const auto& [family, v] : j["rl_improvement"].items()) families.insert(family);
  EXPECT_EQ(families, (std::set<std::string>{"bang-bang", "proportional", "commercial", "fuzzy"}));
  // Each tuned file holds both zones' parameters.
  const auto tuned = slurp(out / "tuned" / "bang-bang-et.yaml");
  EXPECT_NE(tuned.find("front.target"), std::string::npos) << tuned;
  EXPECT_NE(tuned.find("rear.target"), std::string::npos) << tuned;
}

}  // namespace
}  // namespace mdp::apptest
