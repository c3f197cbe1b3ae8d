// The shared training harness with every learning solver: determinism, resume, fingerprints,
// divergence, strict configuration, timing.csv, version-1 checkpoints, the command line.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "common.hpp"
#include "mdp/controller_spec.hpp"
#include "mdp/io.hpp"
#include "mdp/rl/checkpoint.hpp"
#include "mdp/rl/q_function.hpp"
#include "mdp/rl/td_learner.hpp"
#include "mdp/rl/train.hpp"

namespace mdp::rl {
namespace {

using test::train_options;

std::string bytes(const std::filesystem::path& f) { return read_file(f); }

// Mountain Car with the given solver type (the file's sarsa-lambda section, its traces key fitted).
std::shared_ptr<const Problem> mc(const std::string& type, std::vector<std::string> sets = {}) {
  sets.push_back("solver.type=" + type);
  if (type == "true-online-sarsa") sets.push_back("solver.traces=dutch");
  if (type != "sarsa-lambda") sets.push_back("solver.epsilon=0.05");  // exploration makes them differ from Sarsa
  return test::mountain_car(sets);
}

const std::vector<std::string> solvers = {"q-lambda", "expected-sarsa", "true-online-sarsa"};

std::vector<std::string> lines(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

class EverySolver : public ::testing::TestWithParam<std::string> {};

TEST_P(EverySolver, SameSeedSameBytesOtherSeedOtherBytes) {
  const auto& name = GetParam();
  auto p = mc(name, {"solver.episodes=30"});
  const auto a = test::temp_dir("tdet_a" + name), b = test::temp_dir("tdet_b" + name),
             c = test::temp_dir("tdet_c" + name);
  const auto r = train_to_dir(*p, a, train_options(5));
  train_to_dir(*p, b, train_options(5));
  train_to_dir(*p, c, train_options(6));
  EXPECT_EQ(r.episodes, 30);
  EXPECT_EQ(bytes(a / "policy.bin"), bytes(b / "policy.bin"));
  EXPECT_EQ(bytes(a / "learning_curve.csv"), bytes(b / "learning_curve.csv"));
  EXPECT_NE(bytes(a / "policy.bin"), bytes(c / "policy.bin"));
  // The policy loads as a controller and names its solver.
  auto loaded = make_controller(*p, "policy:" + (a / "policy.bin").string());
  EXPECT_EQ(dynamic_cast<GreedyPolicy&>(*loaded.controller).q().weights,
            dynamic_cast<GreedyPolicy&>(*r.policy).q().weights);
  EXPECT_NE(bytes(a / "policy.bin").find(name + ": 8 tilings"), std::string::npos);
}

TEST_P(EverySolver, ResumeAfterStopAndAfterCrashIsByteIdentical) {
  const auto& name = GetParam();
  auto p = mc(name, {"solver.episodes=40"});
  const auto full = test::temp_dir("tfull" + name), part = test::temp_dir("tpart" + name),
             crash = test::temp_dir("tcrash" + name);
  auto o = train_options(4);
  o.checkpoint_every = 10;
  train_to_dir(*p, full, o);
  std::atomic<bool> stop{false};
  auto s = o;
  s.stop = mdp::StopCondition(&stop);
  s.progress = [&](long done, long, const std::string&) {
    if (done == 23) stop = true;
  };
  auto r = train_to_dir(*p, part, s);
  EXPECT_EQ(r.status, mdp::SolveStatus::interrupted);
  EXPECT_EQ(r.episodes, 23);
  auto c = o;
  c.resume = true;
  train_to_dir(*p, part, c);
  EXPECT_EQ(bytes(full / "policy.bin"), bytes(part / "policy.bin"));
  EXPECT_EQ(bytes(full / "learning_curve.csv"), bytes(part / "learning_curve.csv"));
  auto k = o;
  k.progress = [](long done, long, const std::string&) {
    if (done == 27) throw std::runtime_error("simulated crash");
  };
  EXPECT_THROW(train_to_dir(*p, crash, k), std::runtime_error);
  train_to_dir(*p, crash, c);  // from the checkpoint at 20
  EXPECT_EQ(bytes(full / "policy.bin"), bytes(crash / "policy.bin"));
  EXPECT_EQ(bytes(full / "learning_curve.csv"), bytes(crash / "learning_curve.csv"));
  // timing.csv: one row per curve row, episodes and steps as the curve's, times non-decreasing.
  const auto curve = lines(bytes(crash / "learning_curve.csv")), timing = lines(bytes(crash / "timing.csv"));
  ASSERT_EQ(timing.size(), curve.size());
  EXPECT_EQ(timing[0], "episode,env_steps,cpu_seconds,wall_seconds");
  double last_cpu = 0, last_wall = 0;
  for (std::size_t i = 1; i < timing.size(); ++i) {
    long ep = 0, steps = 0;
    double cpu = 0, wall = 0;
    ASSERT_EQ(std::sscanf(timing[i].c_str(), "%ld,%ld,%lf,%lf", &ep, &steps, &cpu, &wall), 4) << timing[i];
    EXPECT_EQ(std::to_string(ep), curve[i].substr(0, curve[i].find(',')));
    EXPECT_GT(steps, 0);
    EXPECT_GE(cpu, last_cpu);
    EXPECT_GE(wall, last_wall);
    last_cpu = cpu;
    last_wall = wall;
  }
  EXPECT_GT(last_wall, 0.0);
}

TEST_P(EverySolver, DivergenceIsAClearError) {
  const auto& name = GetParam();
  std::vector<std::string> sets = {"solver.episodes=50", "solver.alpha=40", "solver.lambda=0.99"};
  if (name != "true-online-sarsa") sets.push_back("solver.traces=accumulating");
  auto p = mc(name, sets);
  const auto d = test::temp_dir("tdiv" + name);
  try {
    train_to_dir(*p, d, train_options(1));
    FAIL() << "did not diverge";
  } catch (const NumericError& e) {
    EXPECT_NE(std::string(e.what()).find(name + " diverged"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(d / "policy.bin"));
}

TEST_P(EverySolver, ConfigurationIsStrict) {
  const auto& name = GetParam();
  // A misspelt key given with --set is unused after the solver is built (what mdp train checks).
  auto p = mc(name, {"solver.alpah=0.1"});
  p->make_solver();
  EXPECT_THROW(ConfigNode::check_overrides_used(p->config()), Error);
  EXPECT_THROW(mc(name, {"solver.lambda=1.5"}), ConfigError);
  // An unknown key in the file's solver section.
  std::string text = read_file(std::string(MDP_SOURCE_DIR) + "/examples/mountaincar/mountaincar.yaml");
  const auto at = text.find("type: sarsa-lambda");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 18, "type: " + name + "\n  trace_cut: 0.5");
  if (name == "true-online-sarsa") text.replace(text.find("traces: replacing"), 17, "traces: dutch");
  const auto file = test::temp_dir("tstrict" + name) / "mc.yaml";
  write_atomic(file, text);
  try {
    Problem::load(file, test::registry());
    FAIL() << "accepted an unknown key";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("trace_cut"), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(Solvers, EverySolver, ::testing::ValuesIn(solvers), [](const auto& info) {
  std::string s = info.param;
  std::replace(s.begin(), s.end(), '-', '_');
  return s;
});

TEST(TdSolvers, KeysPerSolver) {
  EXPECT_THROW(test::mountain_car({"solver.type=true-online-sarsa"}), ConfigError);  // traces: replacing
  EXPECT_NO_THROW(test::mountain_car({"solver.type=q-lambda", "solver.traces=accumulating"}));
  auto p = test::mountain_car({"solver.type=expected-sarsa"});
  const auto s = p->make_solver();
  EXPECT_EQ(dynamic_cast<const TdSolver&>(*s).algorithm(), TdAlgorithm::expected_sarsa);
  EXPECT_EQ(dynamic_cast<const TdSolver&>(*s).config().settings.lambda, 0.9);  // the file's
}

TEST(TdSolvers, CheckpointsDoNotCrossSolvers) {
  // Same keys, other algorithm: the checkpoint is refused (the fingerprint includes the algorithm).
  const auto d = test::temp_dir("tcross");
  std::atomic<bool> stop{true};
  auto o = train_options(1);
  o.stop = mdp::StopCondition(&stop);
  auto p = test::mountain_car({"solver.episodes=20"});
  train_to_dir(*p, d, o);
  ASSERT_TRUE(std::filesystem::exists(d / "checkpoint.bin"));
  for (const std::string type : {"q-lambda", "expected-sarsa"}) {
    auto q = test::mountain_car({"solver.episodes=20", "solver.type=" + type});
    auto c = train_options(1);
    c.resume = true;
    try {
      train_to_dir(*q, d, c);
      FAIL() << type << " resumed a sarsa-lambda checkpoint";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("another configuration or seed"), std::string::npos) << e.what();
    }
  }
}

TEST(TdSolvers, VersionOneCheckpointsResume) {
  // A checkpoint without times (version 1, as written before timing.csv) resumes byte-identically;
  // its earlier timing rows are unknown, later ones are written.
  auto p = test::mountain_car({"solver.episodes=30"});
  const auto full = test::temp_dir("tv1full"), part = test::temp_dir("tv1part");
  auto o = train_options(2);
  o.checkpoint_every = 10;
  train_to_dir(*p, full, o);
  auto k = o;
  k.progress = [](long done, long, const std::string&) {
    if (done == 15) throw std::runtime_error("simulated crash");
  };
  EXPECT_THROW(train_to_dir(*p, part, k), std::runtime_error);
  const std::size_t n = 9 * 9 * 3 * 8;
  auto ck = parse_checkpoint(bytes(part / "checkpoint.bin"), "ck", n);
  EXPECT_EQ(ck.version, 2u);
  EXPECT_EQ(ck.episodes, 10);
  EXPECT_GT(ck.wall_seconds, 0.0);
  EXPECT_EQ(lines(ck.timing).size(), 2u);  // header and the row at episode 10
  write_atomic(part / "checkpoint.bin", checkpoint_bytes(ck, 1));
  const auto v1 = parse_checkpoint(bytes(part / "checkpoint.bin"), "ck", n);
  EXPECT_EQ(v1.version, 1u);
  EXPECT_EQ(v1.timing, "");
  EXPECT_EQ(v1.cpu_seconds, 0.0);
  EXPECT_EQ(v1.weights, ck.weights);
  auto c = o;
  c.resume = true;
  train_to_dir(*p, part, c);
  EXPECT_EQ(bytes(full / "policy.bin"), bytes(part / "policy.bin"));
  EXPECT_EQ(bytes(full / "learning_curve.csv"), bytes(part / "learning_curve.csv"));
  EXPECT_EQ(lines(bytes(part / "timing.csv")).size(), 3u);  // header, episodes 20 and 30
}

TEST(TdSolvers, TrainCommandWithEachSolver) {
  const std::string mdp = MDP_BINARY, yaml = std::string(MDP_SOURCE_DIR) + "/examples/mountaincar/mountaincar.yaml";
  for (const auto& name : solvers) {
    const auto d = test::temp_dir("tcli" + name);
    std::string cmd = mdp + " train " + yaml + " --set solver.type=" + name +
                      (name == "true-online-sarsa" ? " --set solver.traces=dutch" : "") +
                      " --episodes 20 --eval-every 10 --threads 1 --quiet --out " + d.string() + " > " +
                      (d / "out.txt").string() + " 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << bytes(d / "out.txt");
    EXPECT_TRUE(std::filesystem::exists(d / "policy.bin"));
    EXPECT_EQ(lines(bytes(d / "timing.csv")).size(), 3u);
    // --solver NAME: another solver than the file's, its keys from --set only.
    const auto e = test::temp_dir("tcli2" + name);
    cmd = mdp + " train " + yaml + " --solver " + name +
          " --set 'solver.tiles=[{tilings: 2, variables: {position: {intervals: 4}, velocity: {intervals: 4}, "
          "throttle: {intervals: 2}}}]' --episodes 10 --eval-every 5 --threads 1 --quiet --out " +
          e.string() + " > " + (e / "out.txt").string() + " 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << bytes(e / "out.txt");
    EXPECT_NE(bytes(e / "policy.bin").find(name + ": 2 tilings"), std::string::npos);
  }
}

TEST(TdSolvers, CtrlCWritesACheckpoint) {
  const auto d = test::temp_dir("tsigint");
  const std::string yaml = std::string(MDP_SOURCE_DIR) + "/examples/mountaincar/mountaincar.yaml";
  const int rc = test::interrupt_training(
      yaml + " --set solver.type=true-online-sarsa --set solver.traces=dutch --threads 1 --quiet --episodes 2000000",
      d);
  ASSERT_TRUE(WIFEXITED(rc));
  EXPECT_EQ(WEXITSTATUS(rc), 130) << bytes(d / "err.txt");
  const auto ck = parse_checkpoint(bytes(d / "checkpoint.bin"), "ck", 9 * 9 * 3 * 8);
  EXPECT_GT(ck.episodes, 0);
  EXPECT_GT(ck.wall_seconds, 0.0);
  EXPECT_NE(bytes(d / "err.txt").find("--resume"), std::string::npos);
}

}  // namespace
}  // namespace mdp::rl

namespace mdp::rl {
namespace {

TEST(TdSolvers, ScheduleIsTheEpsilonSwitch) {
  auto cabin = Problem::load(std::string(MDP_SOURCE_DIR) + "/examples/cabin/paper.yaml", test::registry());
  const auto events = cabin->make_solver()->schedule();
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].episode, 190000);  // epsilon_until 0.95 of 200,000 episodes
  EXPECT_EQ(events[0].label, "ε 0.16 → 0");
  auto fixed = test::mountain_car({"solver.type=q-lambda", "solver.epsilon_until_episode=40", "solver.episodes=100",
                                   "solver.epsilon=0.2", "solver.epsilon_after=0.05"});
  const auto e = fixed->make_solver()->schedule();
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].episode, 40);
  EXPECT_EQ(e[0].label, "ε 0.2 → 0.05");
  // Mountain Car explores with 0 throughout: no switch to mark.
  EXPECT_TRUE(test::mountain_car()->make_solver()->schedule().empty());
}

TEST(TdSolvers, ParametersAreTheKeysWithTheirRanges) {
  // Every parameter is a solver key that accepts its own value and refuses values just outside its
  // range, for every solver (the names and ranges tuning and sweeps rely on).
  for (const char* type : {"sarsa-lambda", "q-lambda", "expected-sarsa", "true-online-sarsa"}) {
    std::vector<std::string> base = {std::string("solver.type=") + type};
    if (std::string(type) == "true-online-sarsa") base.push_back("solver.traces=dutch");
    const auto params = test::mountain_car(base)->make_solver()->parameters();
    for (const char* name : {"alpha", "lambda", "gamma", "epsilon", "epsilon_until", "epsilon_after", "episodes"})
      EXPECT_TRUE(params.find(name)) << type << ": " << name;
    for (const auto& q : params) {
      auto with = [&](double v) {
        auto o = base;
        o.push_back(fmt::format("solver.{}={}", q.name, v));
        return o;
      };
      EXPECT_NO_THROW(test::mountain_car(with(q.value))) << type << ": " << q.name << " = " << q.value;
      EXPECT_LE(q.min, q.value) << q.name;
      EXPECT_LE(q.value, q.max) << q.name;
      if (std::isfinite(q.max)) {
        EXPECT_THROW(test::mountain_car(with(q.max + 1)), Error) << type << ": " << q.name;
      }
      if (std::isfinite(q.min)) {
        EXPECT_THROW(test::mountain_car(with(q.min - 1)), Error) << type << ": " << q.name;
      }
      if (q.min > 0.0 && q.min < 1e-300) {  // "> 0"
        EXPECT_THROW(test::mountain_car(with(0.0)), Error) << type << ": " << q.name;
      }
    }
  }
}

}  // namespace
}  // namespace mdp::rl
