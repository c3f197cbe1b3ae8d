// Loading a plugin library is idempotent per file: a problem naming one loads any number of
// times into one registry, and the same library named by a second path (a symlink) registers once.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include <fmt/format.h>

#include "../common/temp_dir.hpp"
#include "mdp/plugins/all.hpp"
#include "mdp/problem.hpp"

namespace mdp::test {
namespace {

namespace fs = std::filesystem;

std::shared_ptr<const Problem> load_fan_noise(Registry& registry, const fs::path& library) {
  return Problem::load(fs::path(MDP_SOURCE_DIR) / "examples/cabin/fan-noise.yaml", registry,
                       {parse_override(fmt::format("plugins=[{}]", library.string()))});
}

TEST(PluginLoading, AProblemNamingALibraryLoadsRepeatedlyIntoOneRegistry) {
  Registry registry;
  register_all_plugins(registry);
  const auto a = load_fan_noise(registry, MDP_FAN_NOISE);
  const auto b = load_fan_noise(registry, MDP_FAN_NOISE);  // threw "registered twice" before
  EXPECT_EQ(a->resolved_yaml(), b->resolved_yaml());
  EXPECT_EQ(registry.catalogue().at("reward").count("fan-noise"), 1u);
}

TEST(PluginLoading, TheSameLibraryByAnotherPathRegistersOnce) {
  TempDir dir("plugin-link");
  fs::create_symlink(MDP_FAN_NOISE, dir / "alias.so");
  Registry registry;
  register_all_plugins(registry);
  EXPECT_NO_THROW(load_fan_noise(registry, MDP_FAN_NOISE));
  EXPECT_NO_THROW(load_fan_noise(registry, dir / "alias.so"));
  EXPECT_NO_THROW(registry.load_library(dir / "alias.so"));
}

TEST(PluginLoading, AMissingLibraryIsAnErrorAtTheProblemsPluginsKey) {
  Registry registry;
  register_all_plugins(registry);
  try {
    load_fan_noise(registry, "/nonexistent/libnothing.so");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("plugins"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("cannot load plugin library"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mdp::test
