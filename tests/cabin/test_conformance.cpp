// Every example problem in examples/: deterministic, legal and finite under random actions.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "cabin_fixture.hpp"

using namespace cabin_test;

namespace {

std::vector<std::string> example_problems() {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::recursive_directory_iterator(std::string(MDP_SOURCE_DIR) + "/examples")) {
    if (!e.is_regular_file() || e.path().extension() != ".yaml") continue;
    const YAML::Node y = YAML::LoadFile(e.path().string());
    if (!y.IsMap() || !y["state"] || !y["transition"]) continue;  // not a problem file
    out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

bool needs_plugin_library(const std::string& file) { return static_cast<bool>(YAML::LoadFile(file)["plugins"]); }

/// The example plugin is built with the tree (MDP_FAN_NOISE), wherever this build folder is.
std::vector<std::string> plugin_sets(const std::string& file) {
  if (!needs_plugin_library(file)) return {};
  return {fmt::format("plugins=[{}]", MDP_FAN_NOISE)};
}

// All test scenarios with seeded random actions, as CSV-like text.
std::string trajectories(const std::string& file, std::uint64_t seed) {
  auto P = load(file, plugin_sets(file));
  std::string out;
  auto ep = P->make_episode(seed);
  for (std::size_t sc = 0; sc < P->test_scenarios().size(); ++sc) {
    mdp::Rng rng(mdp::derive_seed(seed, sc));
    P->reset(ep, P->test_scenarios()[sc]);
    const int steps = std::min(P->horizon(), 500);
    for (int t = 0; t < steps; ++t) {
      const auto o = P->step(ep, static_cast<std::size_t>(rng.below(P->actions().size())));
      out += fmt::format("{},{}", sc, t);
      for (double v : ep.x) out += fmt::format(",{}", v);
      out += fmt::format(",{}", o.reward);
      for (double v : ep.terms) out += fmt::format(",{}", v);
      for (double v : ep.info) out += fmt::format(",{}", v);
      for (double v : ep.reward_info) out += fmt::format(",{}", v);
      out += '\n';
      if (o.terminated) break;
    }
  }
  return out;
}

}  // namespace

class ExampleProblem : public ::testing::TestWithParam<std::string> {};

TEST_P(ExampleProblem, SameSeedGivesIdenticalTrajectories) {
  const auto a = trajectories(GetParam(), 42), b = trajectories(GetParam(), 42);
  EXPECT_FALSE(a.empty());
  EXPECT_TRUE(a == b) << GetParam();
}

TEST_P(ExampleProblem, RandomActionsStayLegalAndFinite) {
  auto P = load(GetParam(), plugin_sets(GetParam()));
  const std::uint64_t seed = 2024;
  mdp::Rng rng(seed), starts(seed + 1);
  auto ep = P->make_episode(seed);
  std::vector<double> x0(P->state_space().size());
  P->sample_start(starts, x0);
  P->reset(ep, x0);
  for (int s = 0; s < 10000; ++s) {
    const auto o = P->step(ep, static_cast<std::size_t>(rng.below(P->actions().size())));
    ASSERT_TRUE(std::isfinite(o.reward)) << "seed " << seed << " step " << s;
    double sum = 0;
    for (double t : ep.terms) {
      ASSERT_TRUE(std::isfinite(t));
      sum += t;
    }
    ASSERT_NEAR(sum, o.reward, 1e-9 * (1 + std::fabs(o.reward)));
    ASSERT_GE(o.reward, P->reward().worst() - 1e-12) << "seed " << seed << " step " << s;
    ASSERT_TRUE(o.absorbed || P->state_space().contains(ep.x)) << "seed " << seed << " step " << s;
    if (o.terminated || o.truncated) {
      P->sample_start(starts, x0);
      P->reset(ep, x0);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Examples, ExampleProblem, ::testing::ValuesIn(example_problems()),
                         [](const ::testing::TestParamInfo<std::string>& i) {
                           std::string n = std::filesystem::path(i.param).parent_path().filename().string() + "_" +
                                           std::filesystem::path(i.param).stem().string();
                           for (auto& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });
