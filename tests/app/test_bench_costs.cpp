// The solver benchmark's cost reader: timing.csv when a training wrote one, otherwise the run's
// totals (train_cost.json) spread over the learning-curve rows in proportion to their episodes.
#include <cmath>
#include <fstream>

#include <gtest/gtest.h>

#include "app_util.hpp"
#include "compare_solvers.hpp"

namespace mdp::apptest {
namespace {

void put(const std::filesystem::path& f, const std::string& text) {
  std::ofstream o(f);
  o << text;
}

const char* curve =
    "episode,epsilon,train_return,mean_reward_mean,mean_reward_ci95\n"
    "100,0.1,-300,-0.8,0.01\n200,0.1,-250,-0.6,0.01\n400,0,-200,-0.5,0.01\n";

TEST(BenchCosts, TimingCsvGivesEveryPoint) {
  TempDir d("timing");
  put(d / "learning_curve.csv", curve);
  put(d / "timing.csv",
      "episode,env_steps,cpu_seconds,wall_seconds\n100,50000,0.5,1\n200,99000,1.25,2.5\n400,190000,3,7\n");
  const auto t = app::read_training(d.path(), "mean_reward");
  ASSERT_TRUE(t.measured);
  ASSERT_EQ(t.curve.size(), 3u);
  EXPECT_EQ(t.curve[1].episode, 200);
  EXPECT_EQ(t.curve[1].env_steps, 99000);
  EXPECT_EQ(t.curve[1].cpu_seconds, 1.25);
  EXPECT_EQ(t.curve[1].wall_seconds, 2.5);
  EXPECT_EQ(t.curve[2].value, -0.5);
  EXPECT_EQ(t.total.env_steps, 190000);
  EXPECT_EQ(t.total.cpu_seconds, 3);
  EXPECT_EQ(t.total.episodes, 400);
}

TEST(BenchCosts, WithoutTimingCsvCostsArePerEpisode) {
  TempDir d("fallback");
  put(d / "learning_curve.csv", curve);
  app::RunCost c;
  c.wall_seconds = 8, c.cpu_seconds = 4, c.env_steps = 200000, c.episodes = 400;
  app::write_cost(d / "train_cost.json", c);
  const auto t = app::read_training(d.path(), "mean_reward");
  EXPECT_FALSE(t.measured);
  ASSERT_EQ(t.curve.size(), 3u);
  EXPECT_DOUBLE_EQ(t.curve[0].env_steps, 50000);  // 100 of 400 episodes
  EXPECT_DOUBLE_EQ(t.curve[0].cpu_seconds, 1);
  EXPECT_DOUBLE_EQ(t.curve[1].wall_seconds, 4);
  EXPECT_DOUBLE_EQ(t.curve[2].env_steps, 200000);
  EXPECT_EQ(t.total.cpu_seconds, 4);
}

TEST(BenchCosts, NothingKnownReadsAsUnknown) {
  TempDir d("unknown");
  put(d / "learning_curve.csv", curve);
  const auto t = app::read_training(d.path(), "mean_reward");
  EXPECT_FALSE(t.measured);
  ASSERT_EQ(t.curve.size(), 3u);
  EXPECT_TRUE(std::isnan(t.curve[0].cpu_seconds));
  EXPECT_TRUE(std::isnan(t.total.wall_seconds));
  EXPECT_LT(t.total.env_steps, 0);
  const auto j = app::cost_json(t.total);
  EXPECT_TRUE(j["cpu_seconds"].is_null());
  EXPECT_TRUE(j["env_steps"].is_null());
  // A damaged cost file is unknown too, never an exception.
  put(d / "train_cost.json", "{\"cpu_seconds\": ");
  EXPECT_TRUE(std::isnan(app::read_cost(d / "train_cost.json").cpu_seconds));
}

}  // namespace
}  // namespace mdp::apptest
