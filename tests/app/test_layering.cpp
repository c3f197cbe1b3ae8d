// The front ends' layering (issue 25): app/ reaches plugins through the registry and the core's
// interfaces, not their headers; the Python package compiles nothing from app/ (both link the
// runs library for what they share).
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "app_util.hpp"

namespace mdp::apptest {
namespace {

TEST(Layering, AppIncludesNoPluginHeader) {
  // Every module under plugins/ (each folder with an include/mdp/<module>/ of its own): app/ reaches
  // them through the registry and the core's interfaces (Solver::learning_loop, SolveResult's log,
  // evaluation and estimates), never their headers.
  std::set<std::string> plugin_modules;
  for (const auto& e : std::filesystem::directory_iterator(source_dir() / "plugins"))
    if (std::filesystem::is_directory(e.path() / "include" / "mdp" / e.path().filename()))
      plugin_modules.insert(e.path().filename().string());
  ASSERT_TRUE(plugin_modules.count("rl") && plugin_modules.count("dp")) << "the plugin modules are not where they were";
  const std::regex include(R"(^\s*#\s*include\s*[<"]mdp/([a-z_]+)/([^">]+)[">])");
  std::set<std::string> found;
  std::size_t files = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(source_dir() / "app")) {
    if (!e.is_regular_file()) continue;
    ++files;
    for (const auto& line : lines_of(slurp(e.path()))) {
      std::smatch m;
      if (std::regex_search(line, m, include) && plugin_modules.count(m[1]))
        found.insert(std::filesystem::relative(e.path(), source_dir()).string() + ": mdp/" + m[1].str() + "/" +
                     m[2].str());
    }
  }
  EXPECT_GT(files, 40u);
  EXPECT_EQ(found, std::set<std::string>{});
}

TEST(Layering, AppAndOptimNameNoProblemFigureOrFamily) {
  // The program and the optimiser know no problem, figure, controller family or learner by name,
  // not even in comments: those come from the problem file (its objective, report and experiment)
  // or from the core's defaults in libmdp/ (e.g. kMeanReward, the default reference's type).
  // (Still named in app/, not yet listed: the solver benchmark's `nlopt-tune` and
  // `dynamic-programming` entries, the MPC grid's horizon/block defaults, cmd_bench's sarsa-learn.)
  const std::vector<std::string> names = {
      "mean_reward",  "comfort_fraction", "mean_hvac_power_kw", "bang-bang",    "fuzzy",
      "proportional", "commercial",       "mountain",           "cabin",        "energy-pumping",
      "q-lambda",     "expected-sarsa",   "true-online",        "solver.alpha", "tiles3",
      "two-zone"};
  std::set<std::string> found;
  std::size_t files = 0;
  for (const char* dir : {"app", "optim"})
    for (const auto& e : std::filesystem::recursive_directory_iterator(source_dir() / dir)) {
      if (!e.is_regular_file()) continue;
      ++files;
      auto text = slurp(e.path());
      std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return std::tolower(c); });
      for (const auto& n : names)
        if (text.find(n) != std::string::npos)
          found.insert(std::filesystem::relative(e.path(), source_dir()).string() + ": " + n);
    }
  EXPECT_GT(files, 50u);
  EXPECT_EQ(found, std::set<std::string>{});
}

TEST(Layering, PythonPackageCompilesNothingFromApp) {
  const auto cmake = slurp(source_dir() / "python/CMakeLists.txt");
  ASSERT_FALSE(cmake.empty());
  EXPECT_EQ(cmake.find("app/"), std::string::npos);
  EXPECT_EQ(cmake.find("/app"), std::string::npos);
}

}  // namespace
}  // namespace mdp::apptest
