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

TEST(Layering, AppIncludesNoPluginHeaderButTheTwoNotYetMoved) {
  const std::set<std::string> plugin_modules{"cabin", "classic", "controllers", "dp", "mpc", "rl"};
  // Still to move (issue 25): compare's oracle options and policy (a generic solver call instead),
  // the benchmark's learning loop (a bench of the rl module). The test fails when one goes, so the
  // list shrinks with the code.
  const std::set<std::string> not_yet{"compare_stages.hpp: mdp/dp/oracle.hpp", "cmd_bench.cpp: mdp/rl/td_solver.hpp"};
  const std::regex include(R"(^\s*#\s*include\s*"mdp/([a-z_]+)/([^"]+)\")");
  std::set<std::string> found;
  for (const auto& e : std::filesystem::directory_iterator(source_dir() / "app")) {
    for (const auto& line : lines_of(slurp(e.path()))) {
      std::smatch m;
      if (std::regex_search(line, m, include) && plugin_modules.count(m[1]))
        found.insert(e.path().filename().string() + ": mdp/" + m[1].str() + "/" + m[2].str());
    }
  }
  EXPECT_EQ(found, not_yet);
}

TEST(Layering, PythonPackageCompilesNothingFromApp) {
  const auto cmake = slurp(source_dir() / "python/CMakeLists.txt");
  ASSERT_FALSE(cmake.empty());
  EXPECT_EQ(cmake.find("app/"), std::string::npos);
  EXPECT_EQ(cmake.find("/app"), std::string::npos);
}

}  // namespace
}  // namespace mdp::apptest
