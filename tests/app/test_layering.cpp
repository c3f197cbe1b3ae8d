// The front ends' layering (issue 25): app/ reaches plugins through the registry and the core's
// interfaces, not their headers; the Python package compiles nothing from app/ (both link the
// runs library for what they share).
#include <filesystem>
#include <regex>
#include <set>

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

TEST(Layering, PythonPackageCompilesNothingFromApp) {
  const auto cmake = slurp(source_dir() / "python/CMakeLists.txt");
  ASSERT_FALSE(cmake.empty());
  EXPECT_EQ(cmake.find("app/"), std::string::npos);
  EXPECT_EQ(cmake.find("/app"), std::string::npos);
}

}  // namespace
}  // namespace mdp::apptest
