// NAME@FILE.yaml: tuned parameters round-trip through write_parameter_file, rows show as NAME@tuned,
// and bad files are refused with FILE:LINE:COL and the key.
#include <filesystem>

#include "../common/temp_dir.hpp"
#include "cabin_fixture.hpp"
#include "mdp/controller_spec.hpp"
#include "mdp/io.hpp"

namespace mdp::test {
namespace {

/// A file in this test program's own temporary folder (removed when the program exits).
std::filesystem::path tmp(const std::string& name) {
  static const TempDir dir("controllers");
  return dir / name;
}

TEST_F(CabinTest, ParameterFileRoundTrip) {
  auto c = problem->make_named_controller("proportional-avg");
  auto ps = c->parameters();
  auto v = ps.values();
  v[*ps.find("fan_scale")] = 3.25;
  v[*ps.find("target")] = 23.125;
  c->set_parameters(v);
  const auto file = tmp("prop.yaml");
  write_parameter_file(file, "proportional-avg", c->parameters(), "test");
  auto named = make_controller(*problem, "proportional-avg@" + file.string());
  EXPECT_EQ(named.name, "proportional-avg@tuned");
  EXPECT_EQ(named.controller->parameters().values(), c->parameters().values());
}

void expect_error(const Problem& p, const std::string& spec, const std::vector<std::string>& parts) {
  try {
    make_controller(p, spec);
    ADD_FAILURE() << "no error for " << spec;
  } catch (const Error& e) {
    for (const auto& s : parts)
      EXPECT_NE(std::string(e.what()).find(s), std::string::npos) << e.what() << " lacks " << s;
  }
}

TEST_F(CabinTest, BadParameterFiles) {
  const auto f1 = tmp("bad1.yaml");
  write_atomic(f1, "controller: bang-bang-air\nparameters:\n  target: 24\n  bandd: 1\n");
  expect_error(*problem, "bang-bang-air@" + f1.string(), {f1.string() + ":4:", "bandd"});
  const auto f2 = tmp("bad2.yaml");
  write_atomic(f2, "controller: bang-bang-air\nparameters:\n  band: 50\n");
  expect_error(*problem, "bang-bang-air@" + f2.string(), {f2.string() + ":3:9", "parameters.band"});
  const auto f3 = tmp("bad3.yaml");
  write_atomic(f3, "controller: fuzzy-air\nparameters:\n  band: 1\n");
  expect_error(*problem, "bang-bang-air@" + f3.string(), {f3.string() + ":1:", "controller", "fuzzy-air"});
  const auto f4 = tmp("bad4.yaml");
  write_atomic(f4, "controller: bang-bang-air\nparameters:\n  band: [1\n");
  expect_error(*problem, "bang-bang-air@" + f4.string(), {f4.string() + ":"});
  const auto f5 = tmp("bad5.yaml");
  write_atomic(f5, "controller: bang-bang-air\nparameters:\n  band: .nan\n");
  expect_error(*problem, "bang-bang-air@" + f5.string(), {f5.string() + ":3:", "band"});
  expect_error(*problem, "bang-bang-air@" + tmp("missing.yaml").string(), {"missing.yaml"});
}

}  // namespace
}  // namespace mdp::test
