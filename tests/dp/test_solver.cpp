// The solver plugin: strict options, policy files (round trip, refusal, damage), the named controller.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "mdp/controller_spec.hpp"
#include "mdp/dp/oracle.hpp"
#include "mdp/error.hpp"
#include "mdp/io.hpp"
#include "tiny_problem.hpp"

namespace mdp::dp {
namespace {

namespace fs = std::filesystem;
using testing::tiny_yaml;

struct Solver : ::testing::Test {
  Registry registry;
  fs::path dir;
  void SetUp() override {
    testing::register_test_plugins(registry);
    dir = fs::temp_directory_path() /
          fmt::format("mdp_dp_test_{}_{}", ::getpid(), ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }
  std::shared_ptr<const Problem> load(const std::string& yaml, std::vector<std::string> sets = {},
                                      const std::string& solver_type = {}) {
    std::vector<Override> ov;
    for (const auto& s : sets) ov.push_back(parse_override(s));
    return Problem::load_string(yaml, "tiny.yaml", registry, std::move(ov), {}, solver_type);
  }
  std::string error_of(const std::function<void()>& f) {
    try {
      f();
    } catch (const Error& e) {
      return e.what();
    }
    return "(no error)";
  }
  const std::vector<std::vector<double>> starts{{0.3, 6.3}, {8.8, 2.2}, {5.0, 15.0}};
};

TEST_F(Solver, OptionsAreStrict) {
  const std::string base = tiny_yaml();
  EXPECT_NE(error_of([&] {
              load(base + "solver: {type: dynamic-programming, grid: {y: 3}}\n");
            }).find("'y' is not a state variable"),
            std::string::npos);
  EXPECT_NE(error_of([&] { load(base + "solver: {type: dynamic-programming}\n"); }).find("solver.grid"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              load(base + "solver: {type: dynamic-programming, grid: {x: 11}, hold: 8}\n");
            }).find("longer than the horizon"),
            std::string::npos);
  EXPECT_NE(error_of([&] { load(base + "solver: {type: dynamic-programming, grid: {x: 1}}\n"); }).find("out of range"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              load(base + "solver: {type: dynamic-programming, grid: {x: 11}, holds: 2}\n");
            }).find("unknown key 'holds'"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              load(base + "solver: {type: dynamic-programming, grid: {x: 11}, constants: grid}\n");
            }).find("needs a point count for 'c'"),
            std::string::npos);
  // --set solver.grid.VAR works with --solver when the file has no solver section: the type given
  // at load builds the solver then, so its keys count as used.
  auto p = load(base, {"solver.grid.x=11", "solver.hold=2"}, "dynamic-programming");
  EXPECT_NO_THROW(p->make_solver());
  EXPECT_NO_THROW(ConfigNode::check_overrides_used(p->config()));
}

TEST_F(Solver, PolicyFileRoundTripAndRefusal) {
  auto p = load(tiny_yaml(0.37, 9), {"solver.grid.x=21", "solver.hold=2"});
  auto solver = p->make_solver("dynamic-programming");
  SolveOptions so;
  so.out_dir = dir;
  long calls = 0;
  SolveHooks hooks;
  hooks.progress = [&](long, long, const std::string&) { ++calls; };
  const auto res = solver->solve(*p, so, hooks);
  ASSERT_TRUE(res.policy);
  EXPECT_GT(calls, 0);
  EXPECT_EQ(res.policy_file, dir / "policy.bin");
  EXPECT_TRUE(fs::exists(dir / "dp.yaml"));
  EXPECT_GT(res.env_steps, 0);

  const auto loaded = make_controller(*p, "policy:" + res.policy_file.string());
  const auto a = evaluate(*p, *res.policy, "solved", starts, 1),
             b = evaluate(*p, *loaded.controller, "loaded", starts, 1);
  for (std::size_t i = 0; i < starts.size(); ++i) EXPECT_EQ(a.scenarios[i].values, b.scenarios[i].values);

  // Another horizon, another model constant, other spaces: refused, saying why.
  auto longer = load(tiny_yaml(0.37, 10));
  EXPECT_NE(error_of([&] { longer->registry().load_policy(*longer, res.policy_file); }).find("horizon of 9"),
            std::string::npos);
  auto other_gain = load(tiny_yaml(0.5, 9));
  EXPECT_NE(error_of([&] { other_gain->registry().load_policy(*other_gain, res.policy_file); }).find("another model"),
            std::string::npos);
  std::string yaml = tiny_yaml(0.37, 9);
  yaml.replace(yaml.find("[-1, 0, 1]"), 10, "[-1, 1]");
  auto other_space = load(yaml);
  EXPECT_NE(error_of([&] { other_space->registry().load_policy(*other_space, res.policy_file); }).find("spaces"),
            std::string::npos);

  // Damage: a flipped byte fails the checksum; a truncated file too.
  std::string bytes = read_file(res.policy_file);
  bytes[bytes.size() / 2] ^= 0x20;
  write_atomic(dir / "flipped.bin", bytes);
  EXPECT_NE(error_of([&] { p->registry().load_policy(*p, dir / "flipped.bin"); }).find("checksum"), std::string::npos);
  write_atomic(dir / "short.bin", read_file(res.policy_file).substr(0, 20));
  EXPECT_NE(error_of([&] { p->registry().load_policy(*p, dir / "short.bin"); }).find("checksum"), std::string::npos);
}

TEST_F(Solver, ConstantGridSolverStopsWhenAsked) {
  auto p = load(tiny_yaml(), {"solver.grid.x=11", "solver.constants=grid", "solver.constant_grid.c=5"});
  auto solver = p->make_solver("dynamic-programming");
  std::atomic<bool> stop{true};
  SolveHooks hooks;
  hooks.stop = StopCondition(&stop);
  const auto res = solver->solve(*p, SolveOptions{}, hooks);
  EXPECT_EQ(res.status, SolveStatus::interrupted);
  EXPECT_FALSE(res.policy);
  stop = false;
  const auto ok = solver->solve(*p, SolveOptions{}, hooks);
  EXPECT_EQ(ok.status, SolveStatus::completed);
  ASSERT_TRUE(ok.policy);
}

TEST_F(Solver, NamedControllerIsTheSamePolicy) {
  auto p = load(tiny_yaml(0.37, 9) + "controllers: {optimal: {type: dynamic-programming, grid: {x: 21}, hold: 3}}\n");
  DpOptions o;
  o.grid = {{"x", 21}};
  o.hold = 3;
  const auto r = solve_optimal(*p, o, starts, 1);
  const auto c = evaluate(*p, *p->make_named_controller("optimal"), "optimal", starts, 1);
  for (std::size_t i = 0; i < starts.size(); ++i) EXPECT_EQ(c.scenarios[i].values, r.rollout.scenarios[i].values);
}

}  // namespace
}  // namespace mdp::dp
