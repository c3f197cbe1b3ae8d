// Tuning a learning solver (issue 14, section 1): the `solver.tune` search space is read strictly
// (FILE:LINE:COL errors), successive halving is reproducible (same seed, same file bytes, on any
// thread count), never depends on the test set (another test set gives the same bytes), counts its
// cost exactly, and treats a diverging setting as the worst score instead of aborting.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>

#include <fmt/format.h>

#include "../common/temp_dir.hpp"
#include "mdp/evaluate.hpp"
#include "mdp/io.hpp"
#include "mdp/optim/learner_tune.hpp"
#include "mdp/plugins/all.hpp"

using namespace mdp;

namespace {

std::filesystem::path example(const char* rel) { return std::filesystem::path(MDP_SOURCE_DIR) / "examples" / rel; }

/// Mountain Car with `tune_lines` inserted into its solver section (after `eval_every`).
std::string mc_with_tune(const std::string& tune_lines) {
  auto text = read_file(example("mountaincar/mountaincar.yaml"));
  const std::string anchor = "  eval_every: 50\n";
  const auto at = text.find(anchor);
  EXPECT_NE(at, std::string::npos);
  return text.insert(at + anchor.size(), "  tune:\n" + tune_lines);
}

struct Tuning {
  std::shared_ptr<const Problem> base;
  optim::ProblemLoader load;
};

Tuning make_tuning(Registry& reg, const std::filesystem::path& file, std::vector<std::string> sets) {
  auto overrides = [sets](const std::vector<Override>& extra) {
    std::vector<Override> ov = extra;  // (the first override of a key wins: the trial's)
    for (const auto& s : sets) ov.push_back(parse_override(s));
    return ov;
  };
  auto mu = std::make_shared<std::mutex>();
  Tuning t;
  t.base = Problem::load(file, reg, overrides({}));
  t.load = [&reg, file, overrides, mu](const std::vector<Override>& extra) {
    std::lock_guard lock(*mu);
    return Problem::load(file, reg, overrides(extra));
  };
  return t;
}

optim::LearnerTuneOptions small(int threads) {
  optim::LearnerTuneOptions o;
  o.max_episodes = 27;
  o.first_rung = 9;
  o.eta = 3;
  o.rungs = 3;  // 9 settings x 3 episodes, 3 x 9, 1 x 27
  o.seed = 7;
  o.threads = threads;
  o.train_scenarios = 4;
  return o;
}

const std::string kMcSpace = "    alpha: {range: [0.1, 0.9], scale: log}\n    lambda: [0.5, 0.95]\n";

}  // namespace

TEST(SearchSpace, BadDeclarationsFailAtTheirPosition) {
  Registry reg;
  register_all_plugins(reg);
  mdp::test::TempDir tmp("search-space");
  struct Case {
    std::string lines, message;
  };
  const std::vector<Case> cases{
      {"    alpha: [0.5, 0.1]\n", "min 0.5 must be less than max 0.1"},
      {"    alpha: [0.5, 0.5]\n", "min 0.5 must be less than max 0.5"},
      {"    alpha: {range: [0, 1], scale: log}\n", "a log range needs min > 0"},
      {"    alpha: {range: [-1, 1], scale: log}\n", "a log range needs min > 0"},
      {"    alpha: {range: [0.1, 1], scale: cubic}\n", "'cubic' is not one of: linear, log"},
      {"    traces: {choices: []}\n", "an empty list of choices"},
      {"    alpha: {range: [0.1, 1], scael: log}\n", "scael"},
      {"    alhpa: [0.1, 0.5]\n", "the sarsa-lambda solver has no setting 'alhpa'"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.lines);
    const auto text = mc_with_tune(c.lines);
    const auto file = tmp / "mc.yaml";
    write_atomic(file, text);
    // The line of the entry (1-based): the one after "  tune:".
    std::istringstream in(text);
    std::string line;
    int n = 0, tune_line = 0;
    while (std::getline(in, line))
      if (++n && line == "  tune:") tune_line = n;
    try {
      (void)Problem::load(file, reg);
      ADD_FAILURE() << "no error";
    } catch (const ConfigError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(fmt::format("{}:{}:", file.string(), tune_line + 1)), std::string::npos) << what;
      EXPECT_NE(what.find(c.message), std::string::npos) << what;
    }
  }
}

TEST(LearnerTune, SameSeedSameBytesOnAnyThreadsAndTheTestSetNeverMatters) {
  Registry reg;
  register_all_plugins(reg);
  mdp::test::TempDir tmp("learner-tune");
  const auto file = tmp / "mc.yaml";
  write_atomic(file, mc_with_tune(kMcSpace));
  auto run = [&](const std::vector<std::string>& sets, int threads, const std::string& name) {
    const auto t = make_tuning(reg, file, sets);
    const auto opts = small(threads);
    const auto r = optim::tune_learner(*t.base, t.load, opts);
    optim::write_tuned_solver(tmp / name, r, opts);
    return std::make_pair(r, read_file(tmp / name));
  };
  const auto [r1, a] = run({}, 2, "a.yaml");
  const auto [r2, b] = run({}, 1, "b.yaml");
  const auto [r3, c] = run({"scenarios.test.seed=4242", "scenarios.test.count=3"}, 2, "c.yaml");
  EXPECT_EQ(a, b) << "1 and 2 threads";
  EXPECT_EQ(a, c) << "another test set changed the tuning: it saw the test set";
  EXPECT_NE(a.find("solver:"), std::string::npos) << a;

  // 9 + 3 + 1 trainings; setting 0 is the file's own (alpha 0.5, lambda 0.9).
  EXPECT_EQ(r1.trainings, 13);
  EXPECT_EQ(optim::planned_trainings(small(1)), 13);
  ASSERT_EQ(r1.settings.size(), 9u);
  EXPECT_EQ(r1.settings[0], (SearchPoint{{"alpha", "0.5"}, {"lambda", "0.9"}}));
  for (std::size_t i = 1; i < r1.settings.size(); ++i) {
    const double alpha = std::stod(r1.settings[i][0].second), lambda = std::stod(r1.settings[i][1].second);
    EXPECT_TRUE(alpha >= 0.1 && alpha <= 0.9) << alpha;
    EXPECT_TRUE(lambda >= 0.5 && lambda <= 0.95) << lambda;
  }
  // Each rung keeps the best third of the one before and trains it three times longer.
  std::vector<int> per_rung(3);
  for (const auto& t : r1.trials) {
    ++per_rung.at(static_cast<std::size_t>(t.rung));
    EXPECT_EQ(t.episodes, t.rung == 0 ? 3 : t.rung == 1 ? 9 : 27);
  }
  EXPECT_EQ(per_rung, (std::vector<int>{9, 3, 1}));
  std::set<double> scores;  // (scored by the return, which differs between settings: equal bytes mean something)
  for (const auto& t : r1.trials) scores.insert(t.score);
  EXPECT_GE(scores.size(), 3u);
  const auto& last = r1.trials.back();
  EXPECT_EQ(last.setting, r1.best);
  EXPECT_EQ(last.score, r1.best_score);
  // The file applies as --set overrides: its solver section is the best setting.
  const auto ov = optim::read_tuned_solver(tmp / "a.yaml");
  ASSERT_EQ(ov.size(), 2u);
  EXPECT_EQ(ov[0].path, "solver.alpha");
  EXPECT_EQ(ov[0].text, r1.settings[r1.best][0].second);
  EXPECT_EQ(ov[1].path, "solver.lambda");
}

TEST(LearnerTune, CostIsCountedExactly) {
  // The cabin's episodes always run the whole horizon (500 steps; leaving the bounds absorbs), so
  // the steps are known: each training's episodes x 500, plus the scoring rollouts of its greedy
  // policy on the 4 training scenarios, run twice (the solver's own end-of-training measurement and
  // the tuner's score).
  Registry reg;
  register_all_plugins(reg);
  const auto t =
      make_tuning(reg, example("cabin/paper.yaml"), {"solver.tune={alpha: [0.005, 0.02]}", "solver.episodes=9"});
  optim::LearnerTuneOptions o;
  o.max_episodes = 9;
  o.first_rung = 3;
  o.eta = 3;
  o.rungs = 2;  // 3 settings x 3 episodes, then 1 x 9
  o.train_scenarios = 4;
  o.threads = 2;
  const auto r = optim::tune_learner(*t.base, t.load, o);
  EXPECT_EQ(r.trainings, 4);
  EXPECT_EQ(r.train_scenarios, 4);
  long steps = 0;
  for (const auto& x : r.trials) {
    EXPECT_EQ(x.env_steps, 500 * x.episodes + 2 * 4 * 500) << x.setting;
    EXPECT_GT(x.cpu_seconds, 0.0);
    steps += x.env_steps;
  }
  EXPECT_EQ(r.env_steps, steps);
  EXPECT_EQ(r.env_steps, 500 * (3 * 3 + 9) + 4 * 2 * 4 * 500);
}

TEST(LearnerTune, DivergingSettingsScoreWorstAndTheSearchGoesOn) {
  Registry reg;
  register_all_plugins(reg);
  const auto t = make_tuning(reg, example("mountaincar/mountaincar.yaml"),
                             {"solver.tune={alpha: {range: [0.5, 1e7], scale: log}}"});
  auto o = small(2);
  const auto r = optim::tune_learner(*t.base, t.load, o);
  int diverged = 0, rung1 = 0;
  for (const auto& x : r.trials) {
    rung1 += x.rung == 1;
    if (x.diverged) {
      ++diverged;
      EXPECT_TRUE(std::isinf(x.score) && x.score < 0);
      EXPECT_FALSE(x.error.empty());
      EXPECT_EQ(x.rung, 0) << "a diverged setting was promoted";
    }
  }
  EXPECT_GE(diverged, 1) << "no setting diverged: the test shows nothing";
  // The second rung takes the best third of the first among those that did not diverge.
  EXPECT_EQ(rung1, std::min(3, 9 - diverged));
  EXPECT_FALSE(std::isinf(r.best_score));
  EXPECT_EQ(r.trainings, static_cast<long>(r.trials.size()));
}

TEST(LearnerTune, NoSearchSpaceIsAClearError) {
  Registry reg;
  register_all_plugins(reg);
  const auto t = make_tuning(reg, example("mountaincar/mountaincar.yaml"), {});
  try {
    (void)optim::tune_learner(*t.base, t.load, small(1));
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no solver.tune section"), std::string::npos) << e.what();
  }
}

TEST(LearnerTune, SolversMeasureThemselvesWhereTheyAreTold) {
  // What keeps a tuning's trainings off the test set: SolveOptions::eval_scenarios. The learning
  // curve's last row is the greedy policy's mean reward on exactly those scenarios.
  Registry reg;
  register_all_plugins(reg);
  const auto p = Problem::load(example("mountaincar/mountaincar.yaml"), reg, {parse_override("solver.episodes=20")});
  mdp::test::TempDir tmp("eval-scenarios");
  const std::vector<std::vector<double>> two(p->train_scenarios().begin(), p->train_scenarios().begin() + 2);
  SolveOptions so;
  so.out_dir = tmp.path();
  so.eval_every = 20;
  so.eval_scenarios = &two;
  auto res = p->make_solver()->solve(*p, so, SolveHooks{});
  const auto& curve = res.log.curve;  // (the solver returns its curve; it writes no curve file)
  ASSERT_FALSE(curve.empty());
  const int k = curve.column("return_mean");
  ASSERT_GE(k, 0);
  const double curve_return = curve.value(curve.size() - 1, static_cast<std::size_t>(k));
  EXPECT_DOUBLE_EQ(curve_return, evaluate(*p, *res.policy, "x", two, 1).at("return").mean);
  EXPECT_NE(evaluate(*p, *res.policy, "x", p->test_scenarios(), 1).at("return").mean, curve_return)
      << "(the test set happens to give the same figure: pick other scenarios)";
}
