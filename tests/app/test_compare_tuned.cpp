// mdp compare tunes the problem's learner whenever it tunes the controllers (issue 14): rows
// rl@tuned and rl@tuned-seed<k>, the budget-parity re-tunes NAME@parity, every tuning's cost side by
// side, and rl@tuned's paired difference against every tuned row. Checked against what the test
// recomputes from scenarios.csv and the files the run wrote, and the search's isolation from the
// test set by changing the test set.
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>
#include <nlohmann/json.hpp>

#include "app_util.hpp"

namespace mdp::apptest {
namespace {

using nlohmann::json;

int episodes() { return sanitized() ? 60 : 240; }

std::string tuned_args(const std::filesystem::path& out, const std::string& extra = "") {
  return fmt::format(
      "compare {} --out {} --quick --seeds 2 --threads 2 --no-alpha --no-optimal --tune-evals 4 "
      "--set solver.episodes={} --set scenarios.test.count=10 --set scenarios.train.count=20 {}",
      quote(cabin_file()), quote(out), episodes(), extra);
}

TEST(CompareTuned, TunedLearnerRowsParityCostsAndPairedDifferences) {
  TempDir tmp("tuned");
  const auto out = tmp / "out";
  const auto r = run_mdp(tuned_args(out, "--parity-budget cpu"));  // (the steps budget: test_compare_determinism)
  ASSERT_EQ(r.status, 0) << r.output;
  const auto j = json::parse(slurp(out / "results.json"));
  std::map<std::string, json> rows;
  for (const auto& c : j["controllers"]) rows[c["name"].get<std::string>()] = c;

  // --- the rows: rl@tuned is the per-scenario mean of its two seeds, trained with the tuned file --
  ASSERT_TRUE(rows.count("rl@tuned") && rows.count("rl@tuned-seed1") && rows.count("rl@tuned-seed2"));
  EXPECT_EQ(rows["rl@tuned"]["kind"], "learned_mean");
  EXPECT_EQ(rows["rl@tuned"]["statistics_seeds"], 2);
  const auto reward = per_scenario(out / "scenarios.csv", "mean_reward");
  const auto& s1 = reward.at("rl@tuned-seed1");
  const auto& s2 = reward.at("rl@tuned-seed2");
  double mean = 0;
  for (std::size_t i = 0; i < s1.size(); ++i) mean += (s1[i] + s2[i]) / 2 / static_cast<double>(s1.size());
  EXPECT_NEAR(rows["rl@tuned"]["mean_reward"].get<double>(), mean, 1e-9);
  const auto tuned = YAML::LoadFile((out / "tuned" / "rl.yaml").string())["solver"];
  ASSERT_TRUE(tuned.IsMap() && tuned.size() > 0);
  for (int k = 1; k <= 2; ++k) {
    const auto dir = out / "rl-tuned" / fmt::format("seed{}", k);
    ASSERT_TRUE(std::filesystem::exists(dir / "policy.bin")) << dir;
    const auto used = YAML::LoadFile((dir / "resolved.yaml").string())["solver"];
    EXPECT_EQ(used["episodes"].as<int>(), episodes()) << "rl@tuned trains at the full solver.episodes";
    for (const auto& kv : tuned) {
      const auto key = kv.first.as<std::string>();
      if (key.find('.') != std::string::npos) continue;  // (tile keys are paths: below)
      EXPECT_EQ(used[key].as<std::string>(), kv.second.as<std::string>()) << key;
    }
    // The second group's variables are a choice between layouts (T_c or the et feature): the
    // chosen map, written as flow YAML in the tuned file, is what the training tiled.
    std::set<std::string> chosen, tiled;
    for (const auto& v : YAML::Load(tuned["tiles.1.variables"].as<std::string>()))
      chosen.insert(v.first.as<std::string>());
    for (const auto& v : used["tiles"][1]["variables"]) tiled.insert(v.first.as<std::string>());
    EXPECT_EQ(chosen, tiled);
    EXPECT_TRUE(chosen.count("T_c") || chosen.count("et"));
  }

  // --- tuning costs side by side -----------------------------------------------------------------
  ASSERT_TRUE(j.contains("tuning_cost"));
  const auto& tc = j["tuning_cost"];
  const auto& times = j["timing_seconds"]["tuning_cost"];
  ASSERT_TRUE(tc.contains("rl@tuned"));
  EXPECT_EQ(tc["rl@tuned"]["kind"], "learner");
  EXPECT_EQ(tc["rl@tuned"]["trainings"], 9 + 3 + 1);  // --quick: 9 settings, eta 3, 3 rungs
  EXPECT_GT(tc["rl@tuned"]["env_steps"].get<long>(), 0);
  const double learner_cpu = times["rl@tuned"]["cpu_seconds"];
  EXPECT_GT(learner_cpu, 0.0);
  int parity = 0;
  for (const auto& [row, c] : tc.items()) {
    SCOPED_TRACE(row);
    EXPECT_FALSE(c.contains("cpu_seconds")) << "times belong under timing_seconds";
    if (c["kind"] == "controller") {
      EXPECT_TRUE(rows.count(row));
      EXPECT_LE(c["evaluations"].get<long>(), 4);
    }
    if (c["kind"] != "parity") continue;
    ++parity;
    ASSERT_EQ(row.substr(row.size() - 7), "@parity");
    EXPECT_TRUE(rows.count(row)) << "a parity tuning without its row";
    EXPECT_EQ(rows[row]["kind"], "parity");
    EXPECT_EQ(c["budget_unit"], "cpu_seconds");
    EXPECT_DOUBLE_EQ(times[row]["budget_cpu_seconds"].get<double>(), learner_cpu);
    EXPECT_LE(c["evaluations"].get<long>(), c["budget_evaluations"].get<long>()) << "(NLopt may converge first)";
    EXPECT_GE(c["evaluations"].get<long>(), 1);
    EXPECT_TRUE(std::filesystem::exists(out / "parity" / (row.substr(0, row.size() - 7) + ".yaml")));
  }
  EXPECT_EQ(parity, 3);
  const auto solvers = slurp(out / "solvers.md");
  EXPECT_NE(solvers.find("## Tuning costs"), std::string::npos) << solvers;
  EXPECT_NE(solvers.find("| rl@tuned | learner |"), std::string::npos) << solvers;

  // --- rl@tuned against every tuned row: paired differences, recomputed here -------------------
  const auto& d = j["tuned_learner_against_tuned"];
  EXPECT_EQ(d["row"], "rl@tuned");
  int tuned_rows = 0, won = 0;
  for (const auto& [name, c] : rows) {
    if (c["kind"] != "tuned") continue;
    ++tuned_rows;
    SCOPED_TRACE(name);
    ASSERT_TRUE(d["rows"].contains(name));
    const auto& rival = reward.at(name);
    double diff = 0;
    for (std::size_t i = 0; i < rival.size(); ++i)
      diff += ((s1[i] - rival[i]) + (s2[i] - rival[i])) / 2 / static_cast<double>(rival.size());
    const auto& e = d["rows"][name];
    EXPECT_NEAR(e["difference"]["estimate"].get<double>(), diff, 1e-9);
    const double lo = e["difference"]["ci95"][0], hi = e["difference"]["ci95"][1];
    EXPECT_LE(lo, diff + 1e-12);
    EXPECT_LE(diff, hi + 1e-12);
    EXPECT_EQ(e["won"].get<bool>(), diff > 0 && lo > 0);
    won += e["won"].get<bool>() ? 1 : 0;
  }
  EXPECT_EQ(tuned_rows, 12);
  EXPECT_EQ(d["rows"].size(), 12u);
  EXPECT_EQ(d["won_all"].get<bool>(), won == 12);
  const auto md = slurp(out / "table.md");
  EXPECT_NE(md.find(fmt::format("**It wins {} of 12.**", won)), std::string::npos) << md;

  // --- the learning curve shows the tuned learner --------------------------------------------------
  EXPECT_NE(slurp(out / "plots" / "learning_curve.gp").find("rl@tuned (mean of 2 seeds)"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(out / "plots" / "learning_curve_tuned.dat"));

  // --- the search never sees the test set: another test set, the same tuned file ------------------
  const auto other = tmp / "other";
  const auto r2 = run_mdp(tuned_args(other, "--set scenarios.test.seed=4242 --parity 0"));
  ASSERT_EQ(r2.status, 0) << r2.output;
  EXPECT_EQ(slurp(other / "tuned" / "rl.yaml"), slurp(out / "tuned" / "rl.yaml"));
  EXPECT_NE(slurp(other / "scenarios.csv"), slurp(out / "scenarios.csv")) << "the test set did not change";
  const auto j2 = json::parse(slurp(other / "results.json"));
  for (const auto& c : j2["controllers"]) EXPECT_NE(c["kind"], "parity") << "--parity 0 re-tunes nothing";
}

// Named variants of one solver type (--solvers NAME=TYPE): each trains with its own --solver-set;
// a variant with no settings of its own is the problem's solver and reuses rl's trainings.
TEST(CompareTuned, NamedSolverVariantsTrainWithTheirOwnSettings) {
  TempDir tmp("variants");
  const auto out = tmp / "out";
  const auto r = run_mdp(fmt::format(
      "compare {} --out {} --quick --seeds 1 --threads 2 --no-tune --no-alpha --no-optimal --set solver.episodes={} "
      "--set scenarios.test.count=4 --solvers low-lambda=sarsa-lambda,same=sarsa-lambda "
      "--solver-set low-lambda:solver.lambda=0.5",
      quote(cabin_file()), quote(out), sanitized() ? 20 : 60));
  ASSERT_EQ(r.status, 0) << r.output;
  const auto used = YAML::LoadFile((out / "solvers" / "low-lambda" / "seed1" / "resolved.yaml").string());
  EXPECT_DOUBLE_EQ(used["solver"]["lambda"].as<double>(), 0.5);
  EXPECT_FALSE(std::filesystem::exists(out / "solvers" / "same")) << "an unchanged variant retrained";
  const auto j = json::parse(slurp(out / "results.json"));
  std::map<std::string, json> rows;
  for (const auto& c : j["controllers"]) rows[c["name"].get<std::string>()] = c;
  ASSERT_TRUE(rows.count("low-lambda") && rows.count("low-lambda-seed1") && rows.count("same"));
  EXPECT_EQ(rows["same"]["mean_reward"], rows["rl"]["mean_reward"]);
  EXPECT_FALSE(rows.count("rl@tuned")) << "--no-tune tunes no learner either";

  for (const char* bad : {"rl=sarsa-lambda", "a@b=sarsa-lambda", "x=nlopt-tune", "=sarsa-lambda", "v=no-such"}) {
    const auto b =
        run_mdp(fmt::format("compare {} --out {} --quick --solvers {}", quote(cabin_file()), quote(tmp / "bad"), bad));
    EXPECT_NE(b.status, 0) << bad << "\n" << b.output;
    EXPECT_NE(b.output.find("--solvers"), std::string::npos) << bad << "\n" << b.output;
    EXPECT_FALSE(std::filesystem::exists(tmp / "bad" / "rl")) << bad;
  }
}

}  // namespace
}  // namespace mdp::apptest
