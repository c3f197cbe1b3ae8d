// The `mdp` program as users run it: exit codes of validate, the CSV of simulate.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "test_util.hpp"

using mdp::test::run_mdp;
using mdp::test::TempDir;

namespace {

std::string mc() { return "'" + mdp::test::mountaincar_file().string() + "'"; }

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string l;
  while (std::getline(ss, l)) out.push_back(l);
  return out;
}

std::vector<double> fields(const std::string& line) {
  std::vector<double> out;
  std::stringstream ss(line);
  std::string f;
  while (std::getline(ss, f, ',')) out.push_back(std::stod(f));
  return out;
}

}  // namespace

TEST(Validate, GoodProblemExitsZeroWithASummary) {
  const auto r = run_mdp("validate " + mc());
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("problem   mountain-car"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("actions   3 (1 dimensions)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("horizon = 5000 steps"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("\nok\n"), std::string::npos) << r.output;
}

TEST(Validate, BadInputExitsNonZeroWithTheMessage) {
  auto r = run_mdp("validate /nonexistent/p.yaml");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.output, "error: /nonexistent/p.yaml: no such file\n");
  r = run_mdp("validate " + mc() + " --set horizon=0");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.output, "error: --set horizon=0: horizon: 0 is out of range [1, 100000000]\n");
  r = run_mdp("validate " + mc() + " --set no.such.key=1");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("--set no.such.key=1: no such key 'no.such.key'"), std::string::npos) << r.output;
  r = run_mdp("validate " + mc() + " --set broken");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.output, "error: --set broken: expected key.path=value\n");
  TempDir dir;
  std::ofstream(dir / "bad.yaml") << "name: x\nname: y\n";
  r = run_mdp("validate '" + (dir / "bad.yaml").string() + "'");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.output, "error: " + (dir / "bad.yaml").string() + ":2:1: name: duplicate key 'name'\n");
}

TEST(Validate, UsageErrorsExitNonZero) {
  EXPECT_NE(run_mdp("").status, 0);
  EXPECT_NE(run_mdp("validate").status, 0);
  EXPECT_NE(run_mdp("validate " + mc() + " --no-such-option").status, 0);
  EXPECT_NE(run_mdp("no-such-command").status, 0);
  EXPECT_EQ(run_mdp("list").status, 0);
}

TEST(Validate, ListsTheSolversParametersWithValueAndRange) {
  const auto r = run_mdp("validate " + mc());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("solver    sarsa-lambda\n"), std::string::npos) << r.output;
  bool lambda = false, episodes = false;
  for (const auto& l : lines(r.output)) {
    if (l.starts_with("          lambda "))
      lambda = l.find(" 0.9 ") != std::string::npos && l.find("0 to 1") != std::string::npos;
    if (l.starts_with("          episodes "))
      episodes = l.find(" 500 ") != std::string::npos && l.find("whole numbers 1 to") != std::string::npos;
  }
  EXPECT_TRUE(lambda) << r.output;
  EXPECT_TRUE(episodes) << r.output;
}

// CLI11's own checks print "Value abc not in range 0.000000 to 1797693134862315..." (300 digits).
TEST(Cli, BadNumbersGiveShortMessagesNamingTheOption) {
  struct Case {
    std::string args, message;
  };
  const std::vector<Case> cases{
      {"train " + mc() + " --out x --episodes abc", "--episodes: expected a positive whole number, got 'abc'"},
      {"train " + mc() + " --out x --episodes 0", "--episodes: expected a positive whole number, got '0'"},
      {"train " + mc() + " --out x --seed 1.5", "--seed: expected a whole number, 0 or more, got '1.5'"},
      {"evaluate " + mc() + " --threads=-2", "--threads: expected a whole number, 0 or more, got '-2'"},
      {"simulate " + mc() + " --controller coast --scenario x", "--scenario: expected a whole number, 0 or more"},
      {"sweep " + mc() + " --grid solver.alpha=0.1 --out x --seeds 0",
       "--seeds: expected a whole number from 1 to 1000, got '0'"},
      {"tune " + mc() + " --controller coast --global-share 2",
       "--global-share: expected a number from 0 to 1, got '2'"},
      {"tune " + mc() + " --controller coast --max-seconds inf",
       "--max-seconds: expected a number, 0 or more, got 'inf'"},
  };
  for (const auto& c : cases) {
    const auto r = run_mdp(c.args);
    EXPECT_NE(r.status, 0) << c.args;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << c.args << "\n" << r.output;
    EXPECT_LT(r.output.size(), 200u) << r.output;
  }
}

TEST(Cli, WholeNumbersMayBeWrittenWithAnExponent) {
  TempDir dir;
  const auto csv = dir / "run.csv";
  const auto r = run_mdp("simulate " + mc() + " --controller coast --steps 1e1 --csv '" + csv.string() + "'");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(lines(mdp::read_file(csv)).size(), 11u);  // the header and 10 steps
}

TEST(Simulate, MountainCarCsvColumnsAndRows) {
  TempDir dir;
  const auto csv = dir / "run.csv";
  const auto r = run_mdp("simulate " + mc() +
                         " --controller constant:throttle=1 --start position=-0.5,velocity=0 --steps 25 --csv '" +
                         csv.string() + "'");
  ASSERT_EQ(r.status, 0) << r.output;
  const auto l = lines(mdp::read_file(csv));
  ASSERT_EQ(l.size(), 26u);
  EXPECT_EQ(l[0], "step,time_s,position,velocity,throttle,reward,r_step");
  // Each row: the state at the start of the step, the action, the reward it produced.
  double x = -0.5, v = 0.0;
  for (int t = 0; t < 25; ++t) {
    const auto f = fields(l[static_cast<std::size_t>(t) + 1]);
    ASSERT_EQ(f.size(), 7u);
    EXPECT_EQ(f[0], t);
    EXPECT_EQ(f[1], t);  // dt = 1 s
    EXPECT_DOUBLE_EQ(f[2], x) << t;
    EXPECT_DOUBLE_EQ(f[3], v) << t;
    EXPECT_EQ(f[4], 1.0);
    EXPECT_EQ(f[5], -1.0);
    EXPECT_EQ(f[6], -1.0);
    v = std::min(0.07, std::max(-0.07, v + 0.001 - 0.0025 * std::cos(3 * x)));
    x = std::min(0.5, std::max(-1.2, x + v));
    if (x == -1.2) v = 0;
  }
  EXPECT_NE(r.output.find("return"), std::string::npos);  // the episode's figures on stderr
}

TEST(Simulate, ScenarioStartAndStdout) {
  const auto r = run_mdp("simulate " + mc() + " --controller coast --scenario 3 --steps 2");
  ASSERT_EQ(r.status, 0) << r.output;
  const auto l = lines(r.output);
  ASSERT_EQ(l.size(), 3u);
  EXPECT_EQ(fields(l[1])[3], 0.0);  // scenario start states have zero velocity
}

TEST(Simulate, BadControllerAndStartAreErrors) {
  auto r = run_mdp("simulate " + mc() + " --controller constant:throttle=0.5");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("not in the action set (throttle in {-1, 0, 1})"), std::string::npos) << r.output;
  r = run_mdp("simulate " + mc() + " --controller coast --start position=-0.5");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("no value for 'velocity'"), std::string::npos) << r.output;
  r = run_mdp("simulate " + mc() + " --controller coast --start position=nan,velocity=0");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("position is nan (not finite)"), std::string::npos) << r.output;
  r = run_mdp("simulate " + mc() + " --controller coast --start position=3,velocity=0");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("position = 3 is outside [-1.2, 0.5]"), std::string::npos) << r.output;
  r = run_mdp("simulate " + mc() + " --controller coast --scenario 50");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("--scenario 50: the test set has 50 scenarios"), std::string::npos) << r.output;
  r = run_mdp("simulate " + mc() + " --controller coast --scenario -1");
  EXPECT_NE(r.status, 0);
  r = run_mdp("simulate " + mc() + " --controller coast --steps -3");
  EXPECT_NE(r.status, 0);
}
