// Bad controller sections are ConfigErrors naming FILE:LINE:COL and the key.
#include <gtest/gtest.h>

#include <regex>

#include "mpc_fixture.hpp"

namespace mdp::mpc {
namespace {

using testing::Fixture;

std::string error_of(const std::string& section) {
  Fixture f;
  try {
    f.tiny(section);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

void expect_error(const std::string& section, const std::string& key, const std::string& words) {
  const auto what = error_of(section);
  SCOPED_TRACE(section + " -> " + what);
  EXPECT_TRUE(std::regex_search(what, std::regex(R"(tiny\.yaml:\d+:\d+)")));
  EXPECT_NE(what.find(key), std::string::npos);
  EXPECT_NE(what.find(words), std::string::npos);
}

TEST(MpcConfig, BlockLongerThanHorizon) {
  expect_error("type: mpc, horizon: 5, block: 6", "controllers.mpc.block", "longer than the horizon");
}

TEST(MpcConfig, HorizonMustBePositive) {
  expect_error("type: mpc, horizon: 0", "controllers.mpc.horizon", "");
  expect_error("type: mpc, horizon: -3, block: 1", "controllers.mpc.horizon", "");
  expect_error("type: mpc, horizon: 2.5", "controllers.mpc.horizon", "");
}

TEST(MpcConfig, UnknownKeys) {
  expect_error("type: mpc, horizn: 5", "horizn", "");
  expect_error("type: mpc, terminal: {hodl: 3}", "hodl", "");
  expect_error("type: mpc, method: relaxation, relaxation: {algo: sbplx}", "algo", "");
}

TEST(MpcConfig, BadValues) {
  expect_error("type: mpc, method: annealing", "controllers.mpc.method", "");
  expect_error("type: mpc, block: 0", "controllers.mpc.block", "");
  expect_error("type: mpc, terminal: {hold: -1}", "controllers.mpc.terminal.hold", "");
  expect_error("type: mpc, relaxation: {algorithm: sbplx}", "controllers.mpc.relaxation", "only used with method");
  expect_error("type: mpc, step_reward_bound: [1]", "controllers.mpc.step_reward_bound", "");
  expect_error("type: mpc, reachable_bound: 3", "controllers.mpc.reachable_bound", "");
  // The tiny integrator cannot bound itself over boxes of states.
  expect_error("type: mpc, reachable_bound: true", "controllers.mpc.reachable_bound", "cannot bound themselves");
}

TEST(MpcConfig, DefaultsAndParameters) {
  Fixture f;
  auto p = f.tiny("type: mpc");
  auto c = p->make_named_controller("mpc");
  const auto params = c->parameters();
  ASSERT_EQ(params.size(), 2u);
  EXPECT_EQ(params[0].name, "horizon");
  EXPECT_EQ(params[1].name, "block");
  EXPECT_TRUE(params[0].integer && params[1].integer);
  EXPECT_EQ(params[0].min, 1);
  EXPECT_EQ(params[0].max, 200);
  EXPECT_EQ(params[1].max, 50);
}

}  // namespace
}  // namespace mdp::mpc
