// `mdp bench` on a problem whose tilings name a derived feature: its learning section builds the
// learner the solver would (the features included) and reports the steps it ran.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include "app_util.hpp"
#include "mdp/io.hpp"

namespace mdp::apptest {
namespace {

TEST(BenchCommand, LearningSectionTilesDerivedFeatures) {
  auto text = read_file(source_dir() / "examples/mountaincar/mountaincar.yaml");
  auto replace = [&](const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  };
  replace("  eval_every: 50\n", "  eval_every: 50\n  features:\n    speed2: {expr: \"velocity * 2\"}\n");
  replace("        velocity: {min: -0.07, max: 0.07, intervals: 8}\n",
          "        speed2: {min: -0.14, max: 0.14, intervals: 8}\n");
  TempDir tmp("bench");
  write_atomic(tmp / "mc.yaml", text);
  const auto r = run_mdp(fmt::format("bench {} --steps 20000 --repeat 1 --only sarsa-learn", quote(tmp / "mc.yaml")));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("sarsa-learn"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace mdp::apptest
