// A solver's learning curve and timings as data (mdp/training_log.hpp): the CSV text round-trips
// exactly (the files a resumed training rewrites from its checkpoint must be the uninterrupted
// run's, byte for byte), rows follow the problem's figures, and bad text is an error naming the line.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "mdp/error.hpp"
#include "mdp/evaluate.hpp"
#include "mdp/plugins/all.hpp"
#include "mdp/problem.hpp"
#include "mdp/training_log.hpp"

namespace mdp {
namespace {

TEST(TrainingLog, CurveTextRoundTripsExactly) {
  LearningCurve c({"epsilon", "train_return", "x_mean", "x_ci95"});
  c.add(100, {0.1, -1234.5678901234567, 1.0 / 3.0, 0.0});
  c.add(200, {1e-300, -0.0, std::numeric_limits<double>::quiet_NaN(), 12345678.9});
  const auto text = c.csv();
  EXPECT_EQ(text.substr(0, text.find('\n')), "episode,epsilon,train_return,x_mean,x_ci95");
  const auto back = LearningCurve::parse(text, "curve");
  EXPECT_EQ(back.csv(), text);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back.episode(1), 200);
  EXPECT_EQ(back.value(0, 2), 1.0 / 3.0);  // shortest round-trip form: the same double
  EXPECT_TRUE(std::isnan(back.value(1, 2)));
  EXPECT_EQ(back.column("x_ci95"), 3);
  EXPECT_EQ(back.column("episode"), -1);
}

TEST(TrainingLog, RowsFollowTheProblemsFigures) {
  Registry reg;
  register_all_plugins(reg);
  const auto p = Problem::load(std::filesystem::path(MDP_SOURCE_DIR) / "examples/mountaincar/mountaincar.yaml", reg);
  LearningCurve c({"epsilon"}, *p);
  const auto figures = figure_names(*p);
  ASSERT_EQ(c.columns().size(), 1 + 2 * figures.size());
  EXPECT_EQ(c.columns()[1], figures[0] + "_mean");
  const auto coast = p->make_named_controller("coast");
  const std::vector<std::vector<double>> two(p->test_scenarios().begin(), p->test_scenarios().begin() + 2);
  const auto s = evaluate(*p, *coast, "coast", two, 1);
  const double own[] = {0.5};
  c.add(7, own, s);
  EXPECT_EQ(c.value(0, static_cast<std::size_t>(c.column("return_mean"))), s.at("return").mean);
  EXPECT_EQ(c.value(0, static_cast<std::size_t>(c.column("steps_ci95"))), s.at("steps").ci95);
  EXPECT_THROW(c.add(8, {1.0, 2.0}), Error);  // too few values for the columns
}

TEST(TrainingLog, TimingTextRoundTripsAndBadTextNamesTheLine) {
  const std::vector<TimingRow> rows{{10, 1000, 0.5, 0.75}, {20, 2100, 1.25, 1.5}};
  const auto text = timing_csv(rows);
  EXPECT_EQ(text, "episode,env_steps,cpu_seconds,wall_seconds\n10,1000,0.500000,0.750000\n20,2100,1.250000,1.500000\n");
  const auto back = parse_timing_csv(text, "t.csv");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[1].env_steps, 2100);
  EXPECT_EQ(timing_csv(back), text);
  try {
    (void)parse_timing_csv("episode,env_steps,cpu_seconds,wall_seconds\n10,1000,0.5,0.7\n20,x,1,1\n", "t.csv");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("t.csv:3: env_steps: not a number"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)LearningCurve::parse("epoch,a\n1,2\n", "c.csv"), Error);
  EXPECT_THROW((void)LearningCurve::parse("episode,a\n1,2,3\n", "c.csv"), Error);
}

}  // namespace
}  // namespace mdp
