// The walkthrough's problem (docs/new-problem.md): `mdp compare examples/room/fan-coil.yaml --quick`
// as the page runs it, checked against what the run's rows must satisfy whatever the numbers: every
// kind of row is there, each tuning is no worse than its defaults on the scenarios it tuned on
// (re-measured here with `mdp evaluate`), the dynamic-programming reference is the best row, and
// the learner beats every untuned controller; the declared study runs one point per value.
#include <gtest/gtest.h>

#include <map>
#include <set>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app_util.hpp"

namespace mdp::apptest {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

fs::path room_file() { return source_dir() / "examples/room/fan-coil.yaml"; }

/// NAME -> mean reward of an `mdp evaluate --json` summary.
std::map<std::string, double> mean_rewards(const fs::path& file) {
  std::map<std::string, double> out;
  const auto j = json::parse(slurp(file));
  for (const auto& c : j["controllers"]) out[c["name"].get<std::string>()] = c["mean_reward"].get<double>();
  return out;
}

TEST(RoomFanCoil, QuickCompareRunsEveryStageAndItsRowsAreConsistent) {
  if (sanitized()) GTEST_SKIP() << "an end-to-end compare: Release only";
  TempDir tmp("room");
  const auto out = tmp / "compare";
  const auto r = run_mdp(fmt::format("compare {} --quick --out {} --threads 2", quote(room_file()), quote(out)));
  ASSERT_EQ(r.status, 0) << r.output;
  const auto j = json::parse(slurp(out / "results.json"));
  std::map<std::string, json> rows;
  std::set<std::string> kinds;
  for (const auto& c : j["controllers"]) {
    rows[c["name"].get<std::string>()] = c;
    kinds.insert(c["kind"].get<std::string>());
  }
  for (const char* k : {"controller", "tuned", "learned", "learned_mean", "oracle"})
    EXPECT_TRUE(kinds.count(k)) << "no row of kind " << k;
  for (const char* name : {"thermostat", "bang-bang-air", "proportional-et", "thermostat@tuned", "rl", "optimal"})
    EXPECT_TRUE(rows.count(name)) << name;
  EXPECT_EQ(j["objective"]["figure"], "mean_reward");

  // Every tuning starts from its defaults and keeps the best point seen: on the training scenarios
  // it searched (--quick: the first 50), its parameters do at least as well as the defaults.
  std::string args;
  for (const auto& [name, row] : rows) {
    if (row["kind"] != "tuned") continue;
    const auto base = name.substr(0, name.size() - std::string("@tuned").size());
    args += fmt::format(" --controller {} --controller {}", base,
                        quote(base + "@" + (out / "tuned" / (base + ".yaml")).string()));
  }
  ASSERT_FALSE(args.empty());
  const auto train_json = tmp / "train.json";
  const auto e = run_mdp(fmt::format("evaluate {} --scenarios train --set scenarios.train.count=50 --json {}{}",
                                     quote(room_file()), quote(train_json), args));
  ASSERT_EQ(e.status, 0) << e.output;
  const auto train = mean_rewards(train_json);
  for (const auto& [name, row] : rows) {
    if (row["kind"] != "tuned") continue;
    const auto base = name.substr(0, name.size() - std::string("@tuned").size());
    ASSERT_TRUE(train.count(base) && train.count(name)) << name;
    EXPECT_GE(train.at(name), train.at(base)) << name << " on its training scenarios";
  }

  // The reference: no row of the test set does better than the dynamic-programming oracle, and the
  // learner, after its quick training, beats every controller as declared.
  const double optimal = rows.at("optimal")["mean_reward"].get<double>();
  const double rl = rows.at("rl")["mean_reward"].get<double>();
  for (const auto& [name, row] : rows) {
    EXPECT_LE(row["mean_reward"].get<double>(), optimal) << name << " beats the DP reference";
    if (row["kind"] == "controller") EXPECT_GT(rl, row["mean_reward"].get<double>()) << name;
  }
  EXPECT_TRUE(j.contains("optimal_grid_estimate"));

  // And the report the page shows: the table, the learning curve, both declared mornings and the
  // declared study, one point per value.
  for (const char* f :
       {"table.md", "report.html", "plots/learning_curve.gp", "plots/winter.gp", "plots/summer.gp", "plots/alpha.gp"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const auto alpha = json::parse(slurp(out / "alpha.json"));
  EXPECT_EQ(alpha.size(), 5u) << alpha.dump();
}

}  // namespace
}  // namespace mdp::apptest
