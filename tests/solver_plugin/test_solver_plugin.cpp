// A solver from outside the tree that writes no files (examples/plugins/hill_climb: hill climbing over
// the pumping law's gain, loaded through the problem's `plugins:`) gets its rows, its learning-curve
// CSV and its plot in `mdp compare`, from the curve and timings it returns as data (issue 25).
#include <gtest/gtest.h>

#include <set>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app_util.hpp"
#include "mdp/evaluate.hpp"
#include "mdp/plugins/all.hpp"
#include "mdp/problem.hpp"
#include "mdp/training_log.hpp"

namespace mdp::apptest {
namespace {

namespace fs = std::filesystem;

std::set<std::string> files_in(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

/// plots/learning_curve.dat's rows (comment lines skipped), as numbers.
std::vector<std::vector<double>> dat_rows(const fs::path& file) {
  std::vector<std::vector<double>> rows;
  for (const auto& line : lines_of(slurp(file))) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<double> r;
    for (const auto& cell : split(line, ' ')) r.push_back(std::stod(cell));
    rows.push_back(r);
  }
  return rows;
}

TEST(SolverPlugin, FilelessSolverGetsItsLearningCurveInCompare) {
  if (sanitized()) GTEST_SKIP() << "an end-to-end compare: Release only";
  mdp::test::TempDir tmp("solver-plugin");
  const auto problem = source_dir() / "tests/solver_plugin/hill-climb.yaml";
  const std::string plugins = fmt::format("plugins=[{}]", MDP_HILL_CLIMB), tests = "scenarios.test.count=10";
  const auto out = tmp / "out";
  const auto r =
      run_mdp(fmt::format("compare {} --out {} --quick --seeds 2 --threads 2 --no-optimal --no-alpha "
                          "--no-tune --set {} --set {}",
                          quote(problem), quote(out), quote(plugins), tests));
  ASSERT_EQ(r.status, 0) << r.output;
  const auto results = nlohmann::json::parse(slurp(out / "results.json"));
  std::map<std::string, nlohmann::json> rows;
  for (const auto& c : results["controllers"]) rows[c["name"].get<std::string>()] = c;

  // What the solver reports, found independently: the same trainings in-process through the core's
  // interface alone (seed k, a curve row every 300 episodes as compare --quick asks, one thread).
  Registry reg;
  register_all_plugins(reg);
  const auto p = Problem::load(problem, reg, {parse_override(plugins), parse_override(tests)});
  std::vector<LearningCurve> curves;
  for (int k = 1; k <= 2; ++k) {
    SCOPED_TRACE(fmt::format("seed {}", k));
    SolveOptions so;
    so.seed = static_cast<std::uint64_t>(k);
    so.eval_every = 300;
    so.threads = 1;
    std::vector<TrainingLog> reported;
    SolveHooks hooks;
    hooks.on_evaluation = [&](const TrainingLog& log) { reported.push_back(log); };
    const auto res = p->make_solver()->solve(*p, so, hooks);
    const auto& curve = res.log.curve;
    // (1 + 120 evaluations) x 10 episodes = 1210: a row at 300, 600, 900 and 1200, and the last.
    ASSERT_EQ(curve.size(), 5u);
    EXPECT_EQ(curve.episode(0), 300);
    EXPECT_EQ(curve.episode(4), 1210);
    ASSERT_EQ(reported.size(), 5u);
    EXPECT_EQ(reported.back().curve.csv(), curve.csv());
    // Hill climbing keeps the best: its training objective never falls.
    const auto train = static_cast<std::size_t>(curve.column("train_objective"));
    for (std::size_t i = 1; i < curve.size(); ++i) EXPECT_GE(curve.value(i, train), curve.value(i - 1, train));

    // The files are the core's, written from that data; the solver wrote none (no policy file,
    // no checkpoint): the folder holds what compare and the runs library write.
    const auto dir = out / "rl" / fmt::format("seed{}", k);
    EXPECT_EQ(files_in(dir),
              (std::set<std::string>{"done", "learning_curve.csv", "resolved.yaml", "timing.csv", "train_cost.json"}));
    EXPECT_EQ(slurp(dir / "learning_curve.csv"), curve.csv());
    const auto timing = parse_timing_csv(slurp(dir / "timing.csv"), (dir / "timing.csv").string());
    ASSERT_EQ(timing.size(), res.log.timing.size());
    for (std::size_t i = 0; i < timing.size(); ++i) {
      EXPECT_EQ(timing[i].episode, curve.episode(i));
      EXPECT_EQ(timing[i].env_steps, res.log.timing[i].env_steps);
    }
    // Its row is the policy it returned (in memory), evaluated on the test scenarios.
    const auto row = rows.at(fmt::format("rl-seed{}", k));
    EXPECT_EQ(row["return"].get<double>(), evaluate(*p, *res.policy, "x", p->test_scenarios(), 1).at("return").mean);
    curves.push_back(curve);
  }

  // The plot: each of the solver's rows, each seed's test return beside the mean.
  const auto plots = out / "plots";
  EXPECT_TRUE(fs::exists(plots / "learning_curve.gp"));
  EXPECT_NE(slurp(plots / "learning_curve.gp").find("hill-climb learning curve"), std::string::npos);
  const auto dat = dat_rows(plots / "learning_curve.dat");
  ASSERT_EQ(dat.size(), curves[0].size());
  const auto col = static_cast<std::size_t>(curves[0].column("return_mean"));
  for (std::size_t i = 0; i < dat.size(); ++i) {
    ASSERT_EQ(dat[i].size(), 6u) << "episode, 2 seeds, mean, lo, hi";
    EXPECT_EQ(dat[i][0], static_cast<double>(curves[0].episode(i)));
    EXPECT_EQ(dat[i][1], curves[0].value(i, col));
    EXPECT_EQ(dat[i][2], curves[1].value(i, col));
    EXPECT_DOUBLE_EQ(dat[i][3], 0.5 * (curves[0].value(i, col) + curves[1].value(i, col)));
  }
  // And the pumping law it learned from is a row of its own, so the table compares them.
  EXPECT_TRUE(rows.count("pump")) << "the named controller's row";
}

}  // namespace
}  // namespace mdp::apptest
