// Training into a folder: determinism, policy round trip, resume, stop, divergence, the command.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <stdexcept>
#include <thread>

#include "common.hpp"
#include "mdp/controller_spec.hpp"
#include "mdp/io.hpp"
#include "mdp/rl/checkpoint.hpp"
#include "mdp/rl/q_function.hpp"
#include "mdp/rl/train.hpp"

namespace mdp::rl {
namespace {

using test::train_options;

std::string bytes(const std::filesystem::path& f) { return read_file(f); }

TEST(Train, SameSeedSameBytes) {
  auto p = test::mountain_car({"solver.episodes=40"});
  const auto a = test::temp_dir("det_a"), b = test::temp_dir("det_b"), c = test::temp_dir("det_c");
  const auto ra = train_to_dir(*p, a, train_options(5));
  train_to_dir(*p, b, train_options(5));
  auto o = train_options(6);
  o.threads = 2;
  train_to_dir(*p, c, o);
  EXPECT_EQ(ra.episodes, 40);
  EXPECT_EQ(ra.policy_file, a / "policy.bin");
  EXPECT_EQ(bytes(a / "policy.bin"), bytes(b / "policy.bin"));
  EXPECT_EQ(bytes(a / "learning_curve.csv"), bytes(b / "learning_curve.csv"));
  EXPECT_NE(bytes(a / "policy.bin"), bytes(c / "policy.bin"));
  EXPECT_TRUE(std::filesystem::exists(a / "resolved.yaml"));
  // 4 rows + header; columns: episode, epsilon, train_return, then mean and ci95 per figure.
  const auto curve = bytes(a / "learning_curve.csv");
  EXPECT_EQ(std::count(curve.begin(), curve.end(), '\n'), 5);
  EXPECT_EQ(curve.rfind("episode,epsilon,train_return,mean_reward_mean,mean_reward_ci95,return_mean", 0), 0u);
}

TEST(Train, ThreadCountDoesNotChangeResults) {
  auto p = test::mountain_car({"solver.episodes=20"});
  const auto a = test::temp_dir("thr_a"), b = test::temp_dir("thr_b");
  train_to_dir(*p, a, train_options(3));
  auto o = train_options(3);
  o.threads = 0;
  train_to_dir(*p, b, o);
  EXPECT_EQ(bytes(a / "learning_curve.csv"), bytes(b / "learning_curve.csv"));
  EXPECT_EQ(bytes(a / "policy.bin"), bytes(b / "policy.bin"));
}

TEST(Train, ParallelTrainingsMatchSequentialOnes) {
  // What mdp compare / mdp sweep do: several trainings on threads, one const Problem.
  auto p = test::mountain_car({"solver.episodes=20"});
  std::vector<std::filesystem::path> seq, par;
  for (int s = 0; s < 3; ++s) {
    seq.push_back(test::temp_dir("seq" + std::to_string(s)));
    par.push_back(test::temp_dir("par" + std::to_string(s)));
    train_to_dir(*p, seq.back(), train_options(10 + s));
  }
  std::vector<std::thread> threads;
  for (int s = 0; s < 3; ++s) threads.emplace_back([&, s] { train_to_dir(*p, par[s], train_options(10 + s)); });
  for (auto& t : threads) t.join();
  for (int s = 0; s < 3; ++s) {
    EXPECT_EQ(bytes(seq[s] / "policy.bin"), bytes(par[s] / "policy.bin")) << s;
    EXPECT_EQ(bytes(seq[s] / "learning_curve.csv"), bytes(par[s] / "learning_curve.csv")) << s;
  }
}

TEST(Train, PolicyRoundTripGivesTheSameGreedyActions) {
  auto p = test::mountain_car({"solver.episodes=60"});
  const auto d = test::temp_dir("roundtrip");
  auto r = train_to_dir(*p, d, train_options(2));
  auto loaded = make_controller(*p, "policy:" + (d / "policy.bin").string());
  auto& g1 = dynamic_cast<GreedyPolicy&>(*r.policy);
  auto& g2 = dynamic_cast<GreedyPolicy&>(*loaded.controller);
  EXPECT_EQ(g1.q().weights, g2.q().weights);
  Rng rng(11);
  std::vector<double> x(2);
  std::vector<int> counts(3, 0);
  for (int i = 0; i < 10000; ++i) {
    x[0] = rng.uniform(-1.2, 0.5);
    x[1] = rng.uniform(-0.07, 0.07);
    const auto a1 = g1.act_state(x), a2 = g2.act_state(x);
    ASSERT_EQ(a1, a2) << "state " << x[0] << ", " << x[1];
    ++counts[a1];
  }
  EXPECT_GT(counts[0], 0);  // a learned policy uses more than one action
  EXPECT_GT(counts[2], 0);
}

TEST(Train, ResumeAfterStopIsByteIdentical) {
  auto p = test::mountain_car({"solver.episodes=40"});
  const auto full = test::temp_dir("full"), part = test::temp_dir("part");
  auto o = train_options(4);
  o.checkpoint_every = 10;
  train_to_dir(*p, full, o);
  // Stop after episode 23: a checkpoint is written at the boundary and no policy.
  std::atomic<bool> stop{false};
  auto s = o;
  s.stop = mdp::StopCondition(&stop);
  s.progress = [&](long done, long, const std::string&) {
    if (done == 23) stop = true;
  };
  auto r = train_to_dir(*p, part, s);
  EXPECT_EQ(r.status, mdp::SolveStatus::interrupted);
  EXPECT_EQ(r.episodes, 23);
  EXPECT_FALSE(std::filesystem::exists(part / "policy.bin"));
  auto c = o;
  c.resume = true;
  r = train_to_dir(*p, part, c);
  EXPECT_EQ(r.status, mdp::SolveStatus::completed);
  EXPECT_EQ(bytes(full / "policy.bin"), bytes(part / "policy.bin"));
  EXPECT_EQ(bytes(full / "learning_curve.csv"), bytes(part / "learning_curve.csv"));
}

TEST(Train, ResumeAfterCrashIsByteIdentical) {
  auto p = test::mountain_car({"solver.episodes=40"});
  const auto full = test::temp_dir("full2"), part = test::temp_dir("crash");
  auto o = train_options(8);
  o.checkpoint_every = 10;
  o.eval_every = 7;
  train_to_dir(*p, full, o);
  auto s = o;
  s.progress = [](long done, long, const std::string&) {
    if (done == 27) throw std::runtime_error("simulated crash");
  };
  EXPECT_THROW(train_to_dir(*p, part, s), std::runtime_error);
  auto c = o;
  c.resume = true;
  train_to_dir(*p, part, c);  // from the checkpoint at 20
  EXPECT_EQ(bytes(full / "policy.bin"), bytes(part / "policy.bin"));
  EXPECT_EQ(bytes(full / "learning_curve.csv"), bytes(part / "learning_curve.csv"));
}

TEST(Train, ResumeRefusesOtherSettings) {
  auto p = test::mountain_car({"solver.episodes=20"});
  const auto d = test::temp_dir("other");
  std::atomic<bool> stop{true};
  auto o = train_options(1);
  o.stop = mdp::StopCondition(&stop);
  train_to_dir(*p, d, o);
  ASSERT_TRUE(std::filesystem::exists(d / "checkpoint.bin"));
  auto q = test::mountain_car({"solver.episodes=20", "solver.lambda=0.8"});
  auto c = train_options(1);
  c.resume = true;
  try {
    train_to_dir(*q, d, c);
    FAIL() << "resumed with other settings";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("another configuration or seed"), std::string::npos) << e.what();
  }
  c.seed = 2;
  EXPECT_THROW(train_to_dir(*p, d, c), Error);
}

TEST(Train, PolicyForAnotherProblemIsRefused) {
  auto p = test::mountain_car({"solver.episodes=5"});
  const auto d = test::temp_dir("another");
  train_to_dir(*p, d, train_options(1));
  auto q = test::mountain_car({"state.0.min=-1.3"});
  try {
    make_controller(*q, "policy:" + (d / "policy.bin").string());
    FAIL() << "loaded a policy for other spaces";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("state and action spaces differ"), std::string::npos) << e.what();
  }
}

TEST(Train, DivergenceStopsWithAClearErrorAndWritesNoWeights) {
  auto p =
      test::mountain_car({"solver.episodes=50", "solver.alpha=40", "solver.traces=accumulating", "solver.lambda=0.99"});
  const auto d = test::temp_dir("diverge");
  auto o = train_options(1);
  o.checkpoint_every = 1;
  try {
    train_to_dir(*p, d, o);
    FAIL() << "did not diverge";
  } catch (const NumericError& e) {
    EXPECT_NE(std::string(e.what()).find("diverged"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(d / "policy.bin"));
  if (std::filesystem::exists(d / "checkpoint.bin")) {  // any checkpoint holds finite weights
    EXPECT_NO_THROW(parse_checkpoint(bytes(d / "checkpoint.bin"), "ck", 9 * 9 * 3 * 8));
  }
}

TEST(Train, EpsilonSchedule) {
  auto p = test::mountain_car({"solver.episodes=200", "solver.epsilon=0.16"});
  auto c = test::solver_config(*p);
  c.episodes = 200;
  c.epsilon = 0.16;
  EXPECT_EQ(c.epsilon_switch(), 190);
  EXPECT_EQ(c.epsilon_at(189), 0.16);
  EXPECT_EQ(c.epsilon_at(190), 0.0);
  c.epsilon_until_episode = 10;
  EXPECT_EQ(c.epsilon_at(9), 0.16);
  EXPECT_EQ(c.epsilon_at(10), 0.0);
  EXPECT_THROW(test::mountain_car({"solver.epsilon_until=0.5", "solver.epsilon_until_episode=3"}), ConfigError);
}

TEST(TrainCommand, TrainsAndTheResultLoadsInSimulate) {
  const auto d = test::temp_dir("cli");
  const std::string mdp = MDP_BINARY, yaml = std::string(MDP_SOURCE_DIR) + "/examples/mountaincar/mountaincar.yaml";
  const std::string train = mdp + " train " + yaml + " --episodes 20 --eval-every 10 --threads 1 --quiet --out " +
                            d.string() + " > " + (d / "out.txt").string() + " 2>&1";
  ASSERT_EQ(std::system(train.c_str()), 0) << bytes(d / "out.txt");
  EXPECT_TRUE(std::filesystem::exists(d / "policy.bin"));
  const std::string sim = mdp + " simulate " + yaml + " --controller policy:" + (d / "policy.bin").string() +
                          " --scenario 3 > " + (d / "sim.csv").string();
  ASSERT_EQ(std::system(sim.c_str()), 0);
  EXPECT_GT(bytes(d / "sim.csv").size(), 100u);
  // A bad --set key is reported before any training.
  const std::string bad = mdp + " train " + yaml + " --set solver.alpah=0.1 --quiet --out " + d.string() + " 2> " +
                          (d / "err.txt").string();
  EXPECT_NE(std::system(bad.c_str()), 0);
  EXPECT_NE(bytes(d / "err.txt").find("alpah"), std::string::npos);
}

TEST(TrainCommand, CtrlCWritesACheckpointAndExits) {
  const auto d = test::temp_dir("sigint");
  const std::string yaml = std::string(MDP_SOURCE_DIR) + "/examples/mountaincar/mountaincar.yaml";
  const int rc = test::interrupt_training(yaml + " --episodes 2000000 --threads 1 --quiet", d);
  ASSERT_TRUE(WIFEXITED(rc));
  EXPECT_EQ(WEXITSTATUS(rc), 130) << bytes(d / "err.txt");
  EXPECT_TRUE(std::filesystem::exists(d / "checkpoint.bin"));
  EXPECT_NE(bytes(d / "err.txt").find("--resume"), std::string::npos);
}

}  // namespace
}  // namespace mdp::rl
