// NLopt tuning: improves the training objective, never returns worse than the defaults, is
// reproducible with a seed (same bytes, any thread count, concurrent tunings), honours evaluation
// and time budgets, and works as the nlopt-tune solver. Small budgets and 20 training scenarios.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <thread>

#include "../common/temp_dir.hpp"
#include "mdp/controller_spec.hpp"
#include "mdp/evaluate.hpp"
#include "mdp/io.hpp"
#include "mdp/optim/tune.hpp"
#include "mdp/plugins/all.hpp"
#include "mdp/problem.hpp"

namespace mdp::test {
namespace {

class TuneTest : public ::testing::Test {
 protected:
  void SetUp() override {
    register_all_plugins(registry);
    problem = Problem::load(std::string(MDP_SOURCE_DIR) + "/examples/cabin/paper.yaml", registry);
  }
  optim::TuneOptions small(long evals = 30) const {
    optim::TuneOptions o;
    o.max_evals = evals;
    o.train_scenarios = 20;
    o.threads = 2;
    return o;
  }
  std::filesystem::path tmp(const std::string& name) const { return tmp_dir / name; }
  TempDir tmp_dir{"optim"};  ///< removed after each test
  std::string tuned_bytes(const std::string& name, const optim::TuneOptions& o, const std::string& file) {
    const auto r = optim::tune_controller(*problem, name, o);
    write_tuned_file(tmp(file), r, o);
    return read_file(tmp(file));
  }
  Registry registry;
  std::shared_ptr<const Problem> problem;
};

TEST_F(TuneTest, ImprovesTheTrainingObjective) {
  for (const char* name : {"bang-bang-air", "proportional-et", "commercial-avg"}) {
    const auto r = optim::tune_controller(*problem, name, small(40));
    EXPECT_GT(r.train_after, r.train_before + 0.01) << name;
    EXPECT_EQ(r.evals, 40) << name;
    // The reported optimum is what the tuned controller scores (same scenarios, recomputed).
    auto c = problem->make_named_controller(name);
    c->set_parameters(r.best.values());
    const std::vector<std::vector<double>> train(problem->train_scenarios().begin(),
                                                 problem->train_scenarios().begin() + 20);
    EXPECT_DOUBLE_EQ(evaluate(*problem, *c, name, train, 1).at("mean_reward").mean, r.train_after) << name;
  }
}

TEST_F(TuneTest, AGridEvaluatesEveryPointAndKeepsTheBest) {
  // An MPC's (horizon, block) pairs: each point evaluated once after the defaults, the best kept;
  // recomputed here point by point. (A short look-ahead keeps the test quick.)
  auto o = small();
  o.train_scenarios = 2;
  o.grid = {{{"horizon", 2}, {"block", 1}}, {{"horizon", 3}, {"block", 3}}, {{"horizon", 4}, {"block", 2}}};
  const auto r = optim::tune_controller(*problem, "mpc", o);
  EXPECT_EQ(r.evals, 4);
  EXPECT_EQ(r.status, SolveStatus::converged);
  const std::vector<std::vector<double>> train(problem->train_scenarios().begin(),
                                               problem->train_scenarios().begin() + 2);
  double best = -1e300;
  std::vector<double> best_values;
  for (const auto& point : o.grid) {
    auto c = problem->make_named_controller("mpc");
    auto values = c->parameters().values();
    for (const auto& [k, v] : point) values[*c->parameters().find(k)] = v;
    c->set_parameters(values);
    const double f = evaluate(*problem, *c, "mpc", train, 1).at("mean_reward").mean;
    if (f > best) {
      best = f;
      best_values = c->parameters().values();
    }
  }
  EXPECT_DOUBLE_EQ(r.train_after, std::max(best, r.train_before));
  if (best > r.train_before) {
    EXPECT_EQ(r.best.values(), best_values);
  }
  write_tuned_file(tmp("grid.yaml"), r, o);
  EXPECT_NE(read_file(tmp("grid.yaml")).find("tuned by a grid of 3 points, 4 evaluations"), std::string::npos);
  // A point naming no parameter, or a value out of its range, is refused.
  o.grid = {{{"horizn", 2}}};
  EXPECT_THROW(optim::tune_controller(*problem, "mpc", o), Error);
  o.grid = {{{"horizon", 1000}}};
  EXPECT_THROW(optim::tune_controller(*problem, "mpc", o), Error);
}

TEST_F(TuneTest, DefaultsFirstAndNeverWorse) {
  auto o = small(1);
  const auto r = optim::tune_controller(*problem, "fuzzy-air", o);
  EXPECT_EQ(r.evals, 1);
  EXPECT_EQ(r.train_after, r.train_before);
  EXPECT_EQ(r.best.values(), r.defaults.values());
  for (const char* algo : {"GN_CRS2_LM", "GN_ESCH", "GN_ISRES", "GN_DIRECT_L"}) {
    auto p = small(12);
    p.global = algo;
    const auto q = optim::tune_controller(*problem, "bang-bang-avg", p);
    EXPECT_GE(q.train_after, q.train_before) << algo;
    EXPECT_LE(q.evals, 12) << algo;
  }
}

TEST_F(TuneTest, SameSeedSameFileAnyThreadCount) {
  auto o = small(25);
  o.global = "GN_CRS2_LM";  // randomised: the seed matters
  o.seed = 7;
  const auto a = tuned_bytes("proportional-air", o, "a.yaml");
  o.threads = 1;
  const auto b = tuned_bytes("proportional-air", o, "b.yaml");
  EXPECT_EQ(a, b);
  o.seed = 8;
  o.threads = 2;
  const auto c = tuned_bytes("proportional-air", o, "c.yaml");
  EXPECT_NE(a, c);  // another seed explores elsewhere
}

TEST_F(TuneTest, ConcurrentTuningsMatchSequentialOnes) {
  auto o1 = small(20), o2 = small(20);
  o1.global = o2.global = "GN_ISRES";
  o1.seed = 3;
  o2.seed = 4;
  o1.threads = o2.threads = 1;
  const auto s1 = optim::tune_controller(*problem, "bang-bang-et", o1);
  const auto s2 = optim::tune_controller(*problem, "bang-bang-et", o2);
  optim::TuneResult c1, c2;
  std::thread t1([&] { c1 = optim::tune_controller(*problem, "bang-bang-et", o1); });
  std::thread t2([&] { c2 = optim::tune_controller(*problem, "bang-bang-et", o2); });
  t1.join();
  t2.join();
  EXPECT_EQ(c1.best.values(), s1.best.values());
  EXPECT_EQ(c2.best.values(), s2.best.values());
  EXPECT_EQ(c1.train_after, s1.train_after);
  EXPECT_EQ(c2.train_after, s2.train_after);
}

TEST_F(TuneTest, EvaluationBudget) {
  for (long n : {2L, 9L, 31L}) {
    const auto r = optim::tune_controller(*problem, "commercial-et", small(n));
    EXPECT_EQ(r.evals, n);
    EXPECT_EQ(r.status, mdp::SolveStatus::evaluation_budget);
  }
  auto o = small(9);
  o.local = "none";
  EXPECT_EQ(optim::tune_controller(*problem, "commercial-et", o).evals, 9);
  o.local = "LN_BOBYQA";
  o.global = "none";
  EXPECT_LE(optim::tune_controller(*problem, "commercial-et", o).evals, 9);
}

TEST_F(TuneTest, TimeBudget) {
  auto o = small(1000000);
  o.stop = mdp::StopCondition(nullptr, 0.4);
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = optim::tune_controller(*problem, "bang-bang-air", o);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.status, mdp::SolveStatus::time_budget);
  EXPECT_GT(r.evals, 1);
  // At most one evaluation (well under a second here, even under sanitizers) past the limit.
  const double per_eval = r.seconds / static_cast<double>(r.evals);
  EXPECT_LE(r.seconds, 0.4 + 2 * per_eval + 0.05) << per_eval;
  EXPECT_LE(wall, r.seconds + 0.5);
  EXPECT_GE(r.train_after, r.train_before);
}

TEST_F(TuneTest, StopFlagReturnsTheBestSoFar) {
  std::atomic<bool> stop{true};
  auto o = small(50);
  o.stop = mdp::StopCondition(&stop);
  const auto r = optim::tune_controller(*problem, "bang-bang-air", o);
  EXPECT_EQ(r.evals, 1);
  EXPECT_EQ(r.status, mdp::SolveStatus::interrupted);
  EXPECT_EQ(r.best.values(), r.defaults.values());
}

TEST_F(TuneTest, FixedParametersStay) {
  auto o = small(25);
  o.fixed = {"target", "band"};
  const auto r = optim::tune_controller(*problem, "bang-bang-air", o);
  EXPECT_EQ(r.best[*r.best.find("target")].value, 24);
  EXPECT_EQ(r.best[*r.best.find("band")].value, 1);
}

TEST_F(TuneTest, BadOptionsAreErrors) {
  auto o = small(5);
  o.global = "GN_NOPE";
  EXPECT_THROW(optim::tune_controller(*problem, "bang-bang-air", o), Error);
  o.global = "LD_MMA";  // needs gradients
  EXPECT_THROW(optim::tune_controller(*problem, "bang-bang-air", o), Error);
  o = small(5);
  o.fixed = {"nope"};
  EXPECT_THROW(optim::tune_controller(*problem, "bang-bang-air", o), Error);
  EXPECT_THROW(optim::tune_controller(*problem, "no-such-controller", small(5)), Error);
  EXPECT_THROW(optim::tune_controller(*problem, "bang-bang-air", small(0)), Error);
}

TEST_F(TuneTest, SolverWritesALoadablePolicy) {
  std::vector<Override> ov{parse_override("solver.controller=bang-bang-avg"), parse_override("solver.max_evals=12"),
                           parse_override("solver.train_scenarios=20"), parse_override("solver.algorithm=GN_CRS2_LM")};
  auto p = Problem::load(std::string(MDP_SOURCE_DIR) + "/examples/cabin/paper.yaml", registry, ov);
  auto solver = p->make_solver("nlopt-tune");
  SolveOptions so;
  so.seed = 5;
  so.threads = 2;
  so.out_dir = tmp("solve");
  long last = 0;
  SolveHooks hooks;
  hooks.progress = [&](long done, long, const std::string&) { last = done; };
  auto r = solver->solve(*p, so, hooks);
  EXPECT_EQ(last, 12);
  EXPECT_EQ(r.episodes, 12);
  EXPECT_EQ(r.env_steps, 12L * 20 * 500);
  ASSERT_TRUE(std::filesystem::exists(r.policy_file));
  auto named = make_controller(*p, "bang-bang-avg@" + r.policy_file.string());
  EXPECT_EQ(named.name, "bang-bang-avg@tuned");
  EXPECT_EQ(named.controller->parameters().values(), r.policy->parameters().values());
  // The same seed through the short form's function gives the same parameters.
  optim::TuneOptions o = small(12);
  o.global = "GN_CRS2_LM";
  o.seed = 5;
  EXPECT_EQ(optim::tune_controller(*p, "bang-bang-avg", o).best.values(), r.policy->parameters().values());
  std::vector<Override> bad{parse_override("solver.controller=bang-bang-nose")};
  auto q = Problem::load(std::string(MDP_SOURCE_DIR) + "/examples/cabin/paper.yaml", registry, bad);
  EXPECT_THROW(q->make_solver("nlopt-tune"), ConfigError);
}

}  // namespace
}  // namespace mdp::test
