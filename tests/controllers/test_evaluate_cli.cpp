// mdp evaluate end to end: the table, JSON keys and per-scenario CSV (a few scenarios, short horizon).
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../common/temp_dir.hpp"
#include "mdp/io.hpp"

namespace {

TEST(EvaluateCli, JsonTableAndCsv) {
  const mdp::test::TempDir dir("evaluate-cli");
  const auto json = dir / "e.json", csv = dir / "e.csv", out = dir / "out.txt";
  const std::string cmd =
      std::string(MDP_BINARY) + " evaluate " + MDP_SOURCE_DIR +
      "/examples/cabin/paper.yaml --set scenarios.test.count=6 --set horizon=50"
      " --controller bang-bang-air --controller fuzzy-et --controller constant:v_i=1,T_i=20.25,A_r=1"
      " --threads 2 --json " +
      json.string() + " --csv " + csv.string() + " > " + out.string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << mdp::read_file(out);
  const auto j = nlohmann::json::parse(mdp::read_file(json));
  EXPECT_EQ(j["problem"], "cabin-paper");
  EXPECT_EQ(j["scenarios"], 6);
  ASSERT_EQ(j["controllers"].size(), 3u);
  EXPECT_EQ(j["controllers"][0]["name"], "bang-bang-air");
  for (const char* k : {"mean_reward", "mean_reward_ci95", "comfort_fraction", "comfort_fraction_ci95",
                        "mean_hvac_power_kw", "mean_hvac_power_kw_ci95", "time_to_comfort_s", "discomfort_Kh"})
    EXPECT_TRUE(j["controllers"][1].contains(k)) << k;
  const double cf = j["controllers"][0]["comfort_fraction"];
  EXPECT_GE(cf, 0.0);
  EXPECT_LE(cf, 1.0);
  const auto text = mdp::read_file(out);
  EXPECT_NE(text.find("fuzzy-et"), std::string::npos) << text;
  EXPECT_NE(text.find("comfort_fraction"), std::string::npos) << text;
  std::ifstream in(csv);
  std::string line;
  int lines = 0;
  while (std::getline(in, line)) ++lines;
  EXPECT_EQ(lines, 1 + 3 * 6);
}

TEST(EvaluateCli, UnknownControllerIsAnError) {
  const std::string cmd = std::string(MDP_BINARY) + " evaluate " + MDP_SOURCE_DIR +
                          "/examples/cabin/paper.yaml --controller bang-bang-nose > /dev/null 2>&1";
  EXPECT_NE(std::system(cmd.c_str()), 0);
}

}  // namespace
