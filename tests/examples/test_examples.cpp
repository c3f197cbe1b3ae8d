// Every problem file in examples/ works after `make build` with no extra step, and the problem
// that loads an out-of-tree plugin survives every path that loads a problem more than once
// (compare's front and solver runs, a sweep's points): loading a plugin library is idempotent.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "app_util.hpp"

namespace mdp::apptest {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> example_problems() {
  std::vector<fs::path> out;
  for (const auto& e : fs::recursive_directory_iterator(source_dir() / "examples"))
    if (e.is_regular_file() && e.path().extension() == ".yaml") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

bool fan_noise_built() { return std::string(MDP_FAN_NOISE) == (source_dir() / "build/libmdp_fan_noise.so").string(); }

/// The example plugins sit beside the `mdp` of the README's build (build/), where the example
/// problems name them; this tree may be another: then its own, by --set.
std::string plugin_override(const fs::path& problem) {
  const std::map<std::string, std::string> built{{"fan-noise.yaml", MDP_FAN_NOISE},
                                                 {"hill-climb.yaml", MDP_HILL_CLIMB}};
  const auto it = built.find(problem.filename().string());
  if (it == built.end() || it->second == (source_dir() / "build" / fs::path(it->second).filename()).string()) return {};
  return fmt::format(" --set 'plugins=[{}]'", it->second);
}

TEST(Examples, EveryProblemFileValidates) {
  const auto files = example_problems();
  ASSERT_GE(files.size(), 4u);  // paper, two-zone, fan-noise, mountaincar
  for (const auto& f : files) {
    const auto r = run_mdp("validate " + quote(f) + plugin_override(f));
    EXPECT_EQ(r.status, 0) << f << ":\n" << r.output;
  }
}

class FanNoise : public ::testing::Test {
 protected:
  std::string problem() const {
    const auto f = quote(source_dir() / "examples/cabin/fan-noise.yaml");
    return fan_noise_built() ? f : f + fmt::format(" --set 'plugins=[{}]'", MDP_FAN_NOISE);
  }
  TempDir dir{"examples"};
};

TEST_F(FanNoise, CompareQuickWithTheFrontLoadsThePluginProblemRepeatedly) {
  const auto out = dir / "compare";
  const auto r = run_mdp(fmt::format("compare {} --out {} --quick --front --threads 2 --seeds 1 {}", problem(),
                                     quote(out), sanitized() ? "--no-tune --no-alpha --set solver.episodes=40" : ""));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(fs::exists(out / "results.json"));
  EXPECT_TRUE(fs::exists(out / "table.md"));
  EXPECT_EQ(r.output.find("registered twice"), std::string::npos) << r.output;
}

TEST_F(FanNoise, ATwoPointSweepLoadsThePluginProblemPerPoint) {
  const auto out = dir / "sweep";
  const auto r = run_mdp(fmt::format(
      "sweep {} --grid reward.base.energy_weight=10000,30000 --set solver.episodes=50 --set scenarios.test.count=5 "
      "--out {}",
      problem(), quote(out)));
  ASSERT_EQ(r.status, 0) << r.output;
  std::size_t points = 0;
  for (const auto& e : fs::recursive_directory_iterator(out))
    if (e.path().filename() == "policy.bin") ++points;
  EXPECT_EQ(points, 2u) << r.output;
}

}  // namespace
}  // namespace mdp::apptest
