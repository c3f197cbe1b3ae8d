// The out-of-tree example (examples/plugins/fan_noise) is built against the *installed* package,
// loaded by the problem file, and must change each step's reward by exactly its penalty.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <fmt/format.h>

#include "mdp/plugins/all.hpp"
#include "mdp/problem.hpp"

namespace fs = std::filesystem;

TEST(OutOfTreePlugin, FanNoisePenaltyChangesRewardsByItsAmount) {
  if (std::getenv("MDP_SANITIZED")) GTEST_SKIP() << "the installed-package build is checked in the plain build";
  const fs::path tmp = fs::temp_directory_path() / fmt::format("mdp-plugin-test-{}", ::getpid());
  fs::remove_all(tmp);
  const std::string install = fmt::format("'{}' --install '{}' --prefix '{}' > '{}/install.log' 2>&1", MDP_CMAKE,
                                          MDP_BUILD_DIR, (tmp / "prefix").string(), tmp.string());
  fs::create_directories(tmp);
  ASSERT_EQ(std::system(install.c_str()), 0) << "see " << tmp / "install.log";
  const std::string build = fmt::format(
      "'{0}' -S '{1}/examples/plugins/fan_noise' -B '{2}/b' -DCMAKE_PREFIX_PATH='{2}/prefix' "
      "-DCMAKE_BUILD_TYPE=Release "
      "> '{2}/configure.log' 2>&1 && '{0}' --build '{2}/b' > '{2}/build.log' 2>&1",
      MDP_CMAKE, MDP_SOURCE_DIR, tmp.string());
  ASSERT_EQ(std::system(build.c_str()), 0) << "see " << tmp / "configure.log"
                                           << " and " << tmp / "build.log";
  const auto lib = tmp / "b" / "libmdp_fan_noise.so";
  ASSERT_TRUE(fs::exists(lib));

  mdp::Registry registry;
  mdp::register_all_plugins(registry);
  const fs::path dir = fs::path(MDP_SOURCE_DIR) / "examples" / "cabin";
  auto base = mdp::Problem::load(dir / "paper.yaml", registry);
  auto noisy = mdp::Problem::load(dir / "fan-noise.yaml", registry,
                                  {mdp::parse_override(fmt::format("plugins=[{}]", lib.string()))});
  const auto& terms = noisy->term_names();
  ASSERT_NE(std::find(terms.begin(), terms.end(), "fan_noise"), terms.end());
  const std::size_t iv = noisy->actions().dim_index("v_i");
  EXPECT_NEAR(noisy->reward().worst(), base->reward().worst() - 0.1, 1e-12);  // (100/100)^2 * 0.1

  mdp::Rng pick(5);
  auto a = base->make_episode(), b = noisy->make_episode();
  for (std::size_t s = 0; s < 5; ++s) {
    base->reset(a, base->test_scenarios()[s]);
    noisy->reset(b, noisy->test_scenarios()[s]);
    for (int t = 0; t < 200; ++t) {
      const auto act = static_cast<std::size_t>(pick.below(base->actions().size()));
      const double ra = base->step(a, act).reward, rb = noisy->step(b, act).reward;
      if (a.absorbed) break;
      const double v = base->actions().value(act, iv);
      ASSERT_NEAR(rb - ra, -0.1 * (v / 100.0) * (v / 100.0), 1e-12) << "scenario " << s << " step " << t;
      ASSERT_EQ(a.x, b.x);
    }
  }
  fs::remove_all(tmp);
}

// find_package(libmdp) gives the plugin modules too: a program linking libmdp::plugins builds against
// the installed package and finds every bundled plugin.
TEST(InstalledPackage, ExportsEveryModule) {
  if (std::getenv("MDP_SANITIZED")) GTEST_SKIP() << "the installed-package build is checked in the plain build";
  const fs::path tmp = fs::temp_directory_path() / fmt::format("mdp-consumer-test-{}", ::getpid());
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  const std::string steps = fmt::format(
      "'{0}' --install '{1}' --prefix '{2}/prefix' > '{2}/install.log' 2>&1 && "
      "'{0}' -S '{3}/tests/plugin/consumer' -B '{2}/b' -DCMAKE_PREFIX_PATH='{2}/prefix' -DCMAKE_BUILD_TYPE=Release "
      "> '{2}/configure.log' 2>&1 && '{0}' --build '{2}/b' > '{2}/build.log' 2>&1 && "
      "'{2}/b/mdp_consumer' '{3}/examples/cabin/paper.yaml' > '{2}/run.log' 2>&1",
      MDP_CMAKE, MDP_BUILD_DIR, tmp.string(), MDP_SOURCE_DIR);
  ASSERT_EQ(std::system(steps.c_str()), 0) << "see the logs in " << tmp;
  std::ifstream in(tmp / "run.log");
  const std::string out((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const char* line : {"solver sarsa-lambda", "solver q-lambda", "solver dynamic-programming", "solver nlopt-tune",
                           "transition thermal-network", "transition mountain-car", "controller fuzzy",
                           "problem cabin-paper solver sarsa-lambda"})
    EXPECT_NE(out.find(line), std::string::npos) << line << " not in:\n" << out;
  fs::remove_all(tmp);
}
